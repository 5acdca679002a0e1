// What a run reports (docs/scenario.md section 7): events and saving rates (Table 3), RMSEs,
// settling times beside the theorem bounds, steady-state errors. Accumulated sample by sample.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "control/bounds.hpp"
#include "sim/engine/separation.hpp"
#include "sim/engine/world.hpp"
#include "sim/report/timeline_metrics.hpp"

namespace shoal {

// The five error quantities that have a tolerance, in this order everywhere.
enum Quantity {
    kDisturbance,
    kLeaderPosition,
    kLeaderVelocity,
    kFormationPosition,
    kFormationAngle,
    kQuantities
};
extern const std::array<const char*, kQuantities> kQuantityNames;

struct FollowerMetrics {
    std::string name;
    long events = 0, samples = 0;
    double saving_rate = 0;                      // 1 - events / samples
    double min_interval = 0, mean_interval = 0;  // between events, s; NaN with fewer than 2 events
    double rmse_e1_z = 0;                        // z component of e1 over the samples
    std::array<double, 3> rmse_formation{};      // true p_i - p_0 - o_i, x y z
    std::array<double, kQuantities> settling{};  // s; +inf = never settled in the window
    std::array<double, kQuantities>
        steady{};  // mean over the last steady_window s; NaN if not reached
    // The water's speed |v_c| at the follower over the samples, m/s (NaN in still water).
    double current_mean = 0, current_max = 0;
};

struct RunMetrics {
    std::string mission;
    RunStatus status = RunStatus::running;
    std::string divergence;      // describe() when diverged
    double t_end = 0;            // simulated time reached
    double sampling_period = 0;  // T
    // The windows the settling times and the steady state were taken over, s: settling in
    // [0, window_end), the steady state the mean over [steady_from, the mission's end].
    double window_end = 0, steady_from = 0;
    std::vector<FollowerMetrics> followers;
    std::array<double, kQuantities> settling{};  // worst follower
    std::array<double, kQuantities> steady{};    // worst follower
    Bounds bounds;
    std::vector<std::string> warnings;
    // The closest two vehicles came (the leader included) over the run's samples, with the pair
    // and the time (docs/scenario.md section 10). Names: the follower's, or "leader".
    Separation min_separation;
    std::string min_separation_a, min_separation_b;
    bool current = false;  // the mission has an ocean current (environment.current)
    // The acoustic modem's statistics (channel.acoustic), per directed pair that carries a link,
    // sorted by (to, from); empty without the modem. Names: the follower's, or "leader".
    struct ChannelLink {
        std::string from, to;
        int from_index = -1, to_index = 0;  // 0-based followers, -1 the leader
        LinkStats stats;
    };
    bool acoustic = false;
    std::vector<ChannelLink> channel;
    LinkStats channel_total;
    std::vector<ActionReport> actions;  // the timeline's, in the order they took effect
};

// Followers beyond which the report prints fleet summaries instead of one row per follower.
inline constexpr std::size_t kFleetReportFollowers = 20;

class MetricsAccumulator {
  public:
    explicit MetricsAccumulator(const Model& m);
    // A live edit swaps the model (same followers); the sums so far are kept. The model bound
    // so far must still be alive: the two missions are compared.
    void rebind(const Model& m);
    // Timeline actions applied[first_new..] have just taken effect (after the rebind).
    void on_actions(const std::vector<AppliedAction>& applied, std::size_t first_new) {
        timeline_.on_actions(applied, first_new, m_->mission);
    }
    void add(const SampleRecord& r);
    RunMetrics finish(const WorldState& s) const;

  private:
    const Model* m_;
    // The model's theorem bounds and warnings, made once per model: they depend on the mission
    // alone, and at 10 000 followers the Lanczos bounds take about a second, which the runner's
    // once-a-second finish() paid every time.
    Bounds bounds_;
    std::vector<std::string> warnings_;
    struct PerFollower {
        std::array<double, kQuantities> last_violation, steady_sum;
        std::array<long, kQuantities> steady_count;
        double e1_z_sq = 0;
        std::array<double, 3> formation_sq{};
        long count = 0;
        double last_in_window = -1;
        double current_sum = 0, current_max = 0;
    };
    std::vector<PerFollower> f_;
    SeparationGrid grid_;
    Separation closest_;
    TimelineMetrics timeline_;
    std::vector<double> formation_scratch_;
};

Bounds calc_mission_bounds(const Mission& m);
nlohmann::json metrics_to_json(const RunMetrics& r);
// The acoustic modem's statistics: {acoustic, total, links: [{from, to, sent, delivered,
// lost_range, lost_collision, lost_random, delivery_ratio}]} (GET /api/v1/channel/stats).
nlohmann::json channel_stats_json(const RunMetrics& r);
std::string status_name(RunStatus s);
// The readable report `shoal run` prints (sim/report/report.cpp): one row per follower, or fleet
// summaries beyond kFleetReportFollowers.
std::string format_report(const RunMetrics& r);
// A vehicle's name as reports give it: the follower's, or "leader" for -1.
std::string vehicle_name(const Mission& m, int vehicle);

}  // namespace shoal
