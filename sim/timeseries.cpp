#include "sim/timeseries.hpp"

#include <array>
#include <cmath>
#include <cstdio>

namespace shoal {

namespace {
constexpr std::array<const char*, 5> kAxes = {"x", "y", "z", "theta", "psi"};
// Per follower, in this order; each block has the five components.
constexpr std::array<const char*, 11> kBlocks = {"eta", "v",     "p_hat", "v_hat", "d", "d_hat",
                                                  "U",   "U_event", "e1",    "e2",    "s"};

void put(std::ostream& out, double x) {
    char buf[32];
    if (std::isnan(x)) {
        out << ",nan";
        return;
    }
    std::snprintf(buf, sizeof buf, ",%.9g", x);
    out << buf;
}
}  // namespace

void write_timeseries_header(std::ostream& out, const Model& m) {
    out << "t";
    for (const char* q : {"p0", "v0"}) {
        for (const char* a : kAxes) out << ',' << q << '_' << a;
    }
    for (const auto& f : m.mission.vehicles.followers) {
        for (const char* b : kBlocks) {
            for (const char* a : kAxes) out << ',' << f.name << '_' << b << '_' << a;
        }
        out << ',' << f.name << "_event";
    }
    out << '\n';
}

void write_timeseries_row(std::ostream& out, const SampleRecord& r) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", r.t);
    out << buf;
    for (int k = 0; k < 5; ++k) put(out, r.leader.p(k));
    for (int k = 0; k < 5; ++k) put(out, r.leader.v(k));
    const std::array<const Mat5X*, 11> blocks = {&r.eta,    &r.v,       &r.p_hat, &r.v_hat, &r.d_true, &r.d_hat,
                                                 &r.U_held, &r.U_event, &r.e1,    &r.e2,    &r.s};
    for (Eigen::Index i = 0; i < r.eta.cols(); ++i) {
        for (const Mat5X* b : blocks) {
            for (int k = 0; k < 5; ++k) put(out, (*b)(k, i));
        }
        out << ',' << int(r.event[i]);
    }
    out << '\n';
}

}  // namespace shoal
