#include "sim/live/sample_series.hpp"

#include <algorithm>
#include <array>

#include "sim/engine/world.hpp"

namespace shoal {

namespace {

using Index = Eigen::Index;

void copy5(const Vec5& x, double* out) {
    std::copy(x.data(), x.data() + 5, out);
}

// A follower's column of one frame matrix.
template <const Mat5X* SeriesFrame::*M>
void column(const SeriesFrame& f, Index i, double* out) {
    copy5((f.*M)->col(i), out);
}

// Units of the five components (x y z theta psi), or of the one: docs/scenario.md section 1's
// pose in m and rad, its rates, the accelerations of p'' = U + d, and counts.
constexpr const char* kPose = "m m m rad rad";
constexpr const char* kRate = "m/s m/s m/s rad/s rad/s";
constexpr const char* kAcceleration = "m/s^2 m/s^2 m/s^2 rad/s^2 rad/s^2";
constexpr const char* kCount = "1";

const std::array kSeries = {
    SampleSeries{"eta", "eta", "eta", true, SeriesScope::follower, 5, kPose,
                 "true pose (earth frame, absolute: a trail drawn from it stays put when an offset "
                 "is edited)",
                 column<&SeriesFrame::eta>},
    SampleSeries{"v", "v", "v", false, SeriesScope::follower, 5, kRate, "true earth-frame velocity",
                 column<&SeriesFrame::v>},
    SampleSeries{"p_hat", "p_hat", "p_hat", true, SeriesScope::follower, 5, kPose,
                 "the FxTSO's estimate of the leader's position", column<&SeriesFrame::p_hat>},
    SampleSeries{"v_hat", "v_hat", "v_hat", false, SeriesScope::follower, 5, kRate,
                 "the FxTSO's estimate of the leader's velocity", column<&SeriesFrame::v_hat>},
    SampleSeries{"d", "d", "d_true", true, SeriesScope::follower, 5, kAcceleration,
                 "the true lumped disturbance over the previous step (null until two steps)",
                 column<&SeriesFrame::d>},
    SampleSeries{"d_hat", "d_hat", "d_hat", true, SeriesScope::follower, 5, kAcceleration,
                 "the disturbance observer's estimate", column<&SeriesFrame::d_hat>},
    SampleSeries{"U", "U", "U", true, SeriesScope::follower, 5, kAcceleration,
                 "the applied (held) control input", column<&SeriesFrame::U>},
    SampleSeries{"U_event", "U_event", "U_event", true, SeriesScope::follower, 5, kAcceleration,
                 "the control input at the follower's last event", column<&SeriesFrame::U_event>},
    SampleSeries{"e1", "e1", nullptr, true, SeriesScope::follower, 5, kPose,
                 "the consensus position error", column<&SeriesFrame::e1>},
    SampleSeries{"e2", "e2", nullptr, false, SeriesScope::follower, 5, kRate,
                 "the consensus velocity error", column<&SeriesFrame::e2>},
    SampleSeries{"s", "s", nullptr, true, SeriesScope::follower, 5, kRate, "the sliding surface",
                 column<&SeriesFrame::s>},
    SampleSeries{"events", "event", nullptr, true, SeriesScope::follower, 1, kCount,
                 "1 at a sample where the follower's trigger fired",
                 [](const SeriesFrame& f, Index i, double* out) {
                     *out = (*f.fired)[static_cast<std::size_t>(i)] ? 1.0 : 0.0;
                 }},
    SampleSeries{"formation_error", nullptr, "formation_error", true, SeriesScope::follower, 5,
                 kPose, "eta - p0 - offset, against the offsets of its time",
                 [](const SeriesFrame& f, Index i, double* out) {
                     copy5(formation_error(*f.eta, *f.offsets, f.leader->p, i), out);
                 }},
    SampleSeries{
        "velocity_error", nullptr, nullptr, true, SeriesScope::follower, 5, kRate,
        "v - v0: the follower's velocity against the leader's",
        [](const SeriesFrame& f, Index i, double* out) { copy5(f.v->col(i) - f.leader->v, out); }},
    SampleSeries{"p_hat_error", nullptr, nullptr, true, SeriesScope::follower, 5, kPose,
                 "p_hat - p0: the FxTSO's position estimation error",
                 [](const SeriesFrame& f, Index i, double* out) {
                     copy5(f.p_hat->col(i) - f.leader->p, out);
                 }},
    SampleSeries{"v_hat_error", nullptr, nullptr, true, SeriesScope::follower, 5, kRate,
                 "v_hat - v0: the FxTSO's velocity estimation error",
                 [](const SeriesFrame& f, Index i, double* out) {
                     copy5(f.v_hat->col(i) - f.leader->v, out);
                 }},
    SampleSeries{"current", "current", nullptr, true, SeriesScope::follower, 5, kRate,
                 "the water's velocity at the follower (north, east, down; 0 in still water)",
                 [](const SeriesFrame& f, Index i, double* out) {
                     // A recording holds no current (its samples are replayed without one).
                     if (f.current == nullptr || i >= f.current->cols()) {
                         std::fill(out, out + 5, 0.0);
                     } else {
                         copy5(f.current->col(i), out);
                     }
                 }},
    SampleSeries{"leader", "p0", nullptr, true, SeriesScope::leader, 5, kPose,
                 "the leader's pose p0 (columns leader_x ... leader_psi)",
                 [](const SeriesFrame& f, Index, double* out) { copy5(f.leader->p, out); }},
    SampleSeries{"leader_v", "v0", nullptr, false, SeriesScope::leader, 5, kRate,
                 "the leader's velocity v0",
                 [](const SeriesFrame& f, Index, double* out) { copy5(f.leader->v, out); }},
};

}  // namespace

SeriesFrame sample_frame(const SampleRecord& r, const Mat5X* offsets) {
    SeriesFrame f;
    f.leader = &r.leader;
    f.offsets = offsets;
    f.eta = &r.eta;
    f.v = &r.v;
    f.p_hat = &r.p_hat;
    f.v_hat = &r.v_hat;
    f.d = &r.d_true;
    f.d_hat = &r.d_hat;
    f.U = &r.U_applied;
    f.U_event = &r.U_event;
    f.e1 = &r.e1;
    f.e2 = &r.e2;
    f.s = &r.s;
    f.fired = &r.event;
    f.current = &r.current;
    return f;
}

std::span<const SampleSeries> sample_series() {
    return kSeries;
}

const SampleSeries* find_series(std::string_view name) {
    for (const SampleSeries& s : kSeries) {
        if (name == s.name) return &s;
    }
    return nullptr;
}

const std::vector<std::string>& history_series_names() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> v;
        for (const SampleSeries& s : kSeries) {
            if (s.history) v.emplace_back(s.name);
        }
        return v;
    }();
    return names;
}

}  // namespace shoal
