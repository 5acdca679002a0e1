// Which d^ and which d a sample logs, and what the FxTDO settling time is computed from
// (docs/scenario.md section 6: "on a sample, the metrics are logged before that sample's control
// update; the 'true' disturbance against which d^ is compared is p'' - U, with the control that
// was held over the previous step"). The FxTDO figure of the practical mission is hypersensitive
// to a one-step misalignment (the estimate is the input filter's low-pass of d, so the error is
// that filter's tracking error and every jump of d at a message arrival), so the pairing is pinned
// here: a change that logs d^ before the observer has seen d, d over the next step, or interval
// means instead of point samples, fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "sim/engine/world.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/report/metrics.hpp"
#include "tests/support/missions.hpp"

namespace shoal {
namespace {

// At every sample t_m: d is (v(t_m) - v(t_m - h)) / h minus the command applied over
// [t_m - h, t_m), the logged U is that command, and d^ has already processed that same step.
TEST(MetricAlignment, SampleLogsTheLastStepsDisturbanceAndTheEstimateThatHasSeenIt) {
    const Mission mi = paper_until(30.0);
    ASSERT_TRUE(mi.sampling.average);  // the practical mission: the case that was in question
    ASSERT_GT(mi.fxtdo.input_filter_tau, 0.0);
    const auto model = make_model(mi);
    WorldState s = make_world(*model);
    const double h = model->h;
    const double g = 1.0 - std::exp(-h / mi.fxtdo.input_filter_tau);
    Mat5X v_prev, U_prev, d_hat_prev;
    long samples = 0;
    while (s.status == RunStatus::running) {
        step(*model, s);
        const Eigen::Map<const Mat5X> d_hat(s.d_hat.data(), 5, model->n);
        if (s.sampled && s.step > 1) {
            const SampleRecord& r = s.sample;
            ++samples;
            const Mat5X d = (r.v - v_prev) / h - U_prev;
            EXPECT_LT((r.d_true - d).cwiseAbs().maxCoeff(), 1e-9) << "t = " << r.t;
            EXPECT_EQ((r.U_applied - U_prev).cwiseAbs().maxCoeff(), 0.0) << "t = " << r.t;
            EXPECT_EQ((r.d_hat - d_hat).cwiseAbs().maxCoeff(), 0.0) << "t = " << r.t;
            // With k3 > sup|d| the FxTDO stays on its sliding set, where its estimate is the
            // input filter's first-order low-pass of d, one step at a time: d^(t_m) has taken in
            // the d logged beside it (and not the next step's, nor only the previous one's).
            const Mat5X lowpass = d_hat_prev + g * (r.d_true - d_hat_prev);
            EXPECT_LT((r.d_hat - lowpass).cwiseAbs().maxCoeff(), 1e-8) << "t = " << r.t;
        }
        v_prev = s.work.v_true;
        U_prev = s.U_applied;
        d_hat_prev = d_hat;
    }
    EXPECT_EQ(samples, 59);  // t = 0.5 ... 29.5 s: the run ends at 30 s before a step there
}

// The FxTDO settling time is the sample after the last *point sample* of |d^ - d|inf above the
// tolerance (no interval means, also under sampling.average), per follower.
TEST(MetricAlignment, FxtdoSettlingIsFromPointSamplesOfTheLoggedErrors) {
    const Mission mi = paper_until(40.0);
    const auto model = make_model(mi);
    WorldState s = make_world(*model);
    MetricsAccumulator acc(*model);
    const double tol = mi.metrics.disturbance_tolerance;
    std::vector<double> last(std::size_t(model->n), -1.0);
    while (s.status == RunStatus::running) {
        step(*model, s);
        if (!s.sampled) continue;
        const SampleRecord& r = s.sample;
        acc.add(r);
        for (int i = 0; i < model->n; ++i) {
            const double e = (r.d_hat.col(i) - r.d_true.col(i)).cwiseAbs().maxCoeff();
            if (!std::isnan(e) && !(e <= tol)) last[std::size_t(i)] = r.t;
        }
    }
    const RunMetrics m = acc.finish(s);
    ASSERT_EQ(m.status, RunStatus::finished);
    double worst = 0.0;
    for (int i = 0; i < model->n; ++i) {
        const double expected = last[std::size_t(i)] < 0 ? 0.0 : last[std::size_t(i)] + model->T;
        EXPECT_DOUBLE_EQ(m.followers[std::size_t(i)].settling[kDisturbance], expected)
            << m.followers[std::size_t(i)].name;
        worst = std::max(worst, expected);
    }
    EXPECT_DOUBLE_EQ(m.settling[kDisturbance], worst);
}

}  // namespace
}  // namespace shoal
