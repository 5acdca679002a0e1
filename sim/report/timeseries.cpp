#include "sim/report/timeseries.hpp"

#include <cmath>
#include <cstdio>

#include "sim/live/sample_series.hpp"

namespace shoal {

namespace {

void put(std::ostream& out, double x) {
    if (std::isnan(x)) {
        out << ",nan";
        return;
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, ",%.9g", x);
    out << buf;
}

bool in_csv(const SampleSeries& s, SeriesScope scope) {
    return s.csv != nullptr && s.scope == scope;
}

}  // namespace

// The leader's series first, then one block of every follower series per follower.
void write_timeseries_header(std::ostream& out, const Model& m) {
    out << "t";
    for (const SampleSeries& s : sample_series()) {
        if (!in_csv(s, SeriesScope::leader)) continue;
        for (int k = 0; k < s.width; ++k) out << ',' << s.csv << '_' << kAxisNames[k];
    }
    for (const auto& f : m.mission.vehicles.followers) {
        for (const SampleSeries& s : sample_series()) {
            if (!in_csv(s, SeriesScope::follower)) continue;
            if (s.width == 1) {
                out << ',' << f.name << '_' << s.csv;
                continue;
            }
            for (int k = 0; k < s.width; ++k)
                out << ',' << f.name << '_' << s.csv << '_' << kAxisNames[k];
        }
    }
    out << '\n';
}

void write_timeseries_row(std::ostream& out, const SampleRecord& r) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", r.t);
    out << buf;
    const SeriesFrame frame = sample_frame(r, nullptr);
    double values[5];
    for (const SampleSeries& s : sample_series()) {
        if (!in_csv(s, SeriesScope::leader)) continue;
        s.read(frame, 0, values);
        for (int k = 0; k < s.width; ++k) put(out, values[k]);
    }
    for (Eigen::Index i = 0; i < r.eta.cols(); ++i) {
        for (const SampleSeries& s : sample_series()) {
            if (!in_csv(s, SeriesScope::follower)) continue;
            s.read(frame, i, values);
            for (int k = 0; k < s.width; ++k) put(out, values[k]);
        }
    }
    out << '\n';
}

}  // namespace shoal
