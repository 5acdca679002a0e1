#include "sim/report/metrics.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "sim/mission/mission_json.hpp"

namespace shoal {

const std::array<const char*, kQuantities> kQuantityNames = {
    "disturbance", "leader_position", "leader_velocity", "formation_position", "formation_angle"};

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// A figure the run does not define (fewer than two events, no samples in the window).
constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();
}  // namespace

MetricsAccumulator::MetricsAccumulator(const Model& m)
    : m_(&m),
      bounds_(calc_mission_bounds(m.mission)),
      warnings_(theorem_warnings(m.mission)),
      f_(m.n),
      formation_scratch_(std::size_t(m.n)) {
    for (auto& p : f_) {
        p.last_violation.fill(-kInf);
        p.steady_sum.fill(0.0);
        p.steady_count.fill(0);
    }
}

namespace {

// Whether two missions differ in more than their followers' offsets (what a formation blend
// moves every step): the bounds and warnings depend on the rest only.
bool differs_beyond_offsets(const Mission& a, const Mission& b) {
    if (a.vehicles.followers.size() != b.vehicles.followers.size()) return true;
    Mission c = b;
    for (std::size_t i = 0; i < c.vehicles.followers.size(); ++i)
        c.vehicles.followers[i].offset = a.vehicles.followers[i].offset;
    return !(c == a);
}

}  // namespace

void MetricsAccumulator::rebind(const Model& m) {
    const bool recompute = differs_beyond_offsets(m_->mission, m.mission);
    m_ = &m;
    if (!recompute) return;
    bounds_ = calc_mission_bounds(m.mission);
    warnings_ = theorem_warnings(m.mission);
}

void MetricsAccumulator::add(const SampleRecord& r) {
    const auto& mm = m_->mission.metrics;
    const std::array<double, kQuantities> tol = {
        mm.disturbance_tolerance, mm.leader_position_tolerance, mm.leader_velocity_tolerance,
        mm.formation_position_tolerance, mm.formation_angle_tolerance};
    const bool in_window = r.t < mm.window_end;
    const bool in_steady = r.t >= m_->mission.time.end - mm.steady_window;
    for (int i = 0; i < m_->n; ++i) {
        auto& p = f_[i];
        const Vec5 formation = formation_error(*m_, r.eta, i, r.leader.p);
        std::array<double, kQuantities> q;
        q[kDisturbance] = (r.d_hat.col(i) - r.d_true.col(i)).cwiseAbs().maxCoeff();
        q[kLeaderPosition] = (r.p_hat.col(i) - r.leader.p).cwiseAbs().maxCoeff();
        q[kLeaderVelocity] = (r.v_hat.col(i) - r.leader.v).cwiseAbs().maxCoeff();
        q[kFormationPosition] = formation.head<3>().cwiseAbs().maxCoeff();
        q[kFormationAngle] = formation.tail<2>().cwiseAbs().maxCoeff();
        if (timeline_.watching()) formation_scratch_[std::size_t(i)] = q[kFormationPosition];
        for (int k = 0; k < kQuantities; ++k) {
            if (std::isnan(q[k])) continue;  // d is undefined at t = 0
            if (in_window && !(q[k] <= tol[k])) p.last_violation[k] = r.t;
            if (in_steady) {
                p.steady_sum[k] += q[k];
                ++p.steady_count[k];
            }
        }
        if (in_window) p.last_in_window = r.t;
        p.e1_z_sq += r.e1(2, i) * r.e1(2, i);
        for (int a = 0; a < 3; ++a) p.formation_sq[a] += formation(a) * formation(a);
        if (m_->current.active()) {
            const double speed = r.current.col(i).head<3>().norm();
            p.current_sum += speed;
            p.current_max = std::max(p.current_max, speed);
        }
        ++p.count;
    }
    if (timeline_.watching()) timeline_.add(r.t, formation_scratch_, tol[kFormationPosition]);
    const Separation here = closest_pair(r.eta, r.leader.p, r.t, grid_);
    if (here.distance < closest_.distance) closest_ = here;
}

std::string vehicle_name(const Mission& m, int vehicle) {
    if (vehicle == -1) return "leader";
    if (vehicle >= 0 && vehicle < static_cast<int>(m.vehicles.followers.size()))
        return m.vehicles.followers[vehicle].name;
    return "";
}

RunMetrics MetricsAccumulator::finish(const WorldState& s) const {
    RunMetrics r;
    r.mission = m_->mission.name;
    r.status = s.status;
    if (s.status == RunStatus::diverged) r.divergence = s.divergence.describe(*m_);
    r.t_end = s.t;
    r.sampling_period = m_->T;
    r.window_end = m_->mission.metrics.window_end;
    r.steady_from = std::max(0.0, m_->mission.time.end - m_->mission.metrics.steady_window);
    r.settling.fill(0.0);
    r.steady.fill(0.0);
    const bool reached_steady = s.status == RunStatus::finished;
    for (int i = 0; i < m_->n; ++i) {
        const auto& p = f_[i];
        FollowerMetrics fm;
        fm.name = m_->mission.vehicles.followers[i].name;
        fm.events = s.events[i];
        fm.samples = s.samples;
        fm.saving_rate = s.samples > 0 ? 1.0 - double(fm.events) / double(s.samples) : 0.0;
        fm.min_interval = fm.events >= 2 ? s.min_interval[i] : kUndefined;
        fm.mean_interval = fm.events >= 2 ? s.sum_interval[i] / double(fm.events - 1) : kUndefined;
        fm.rmse_e1_z = p.count > 0 ? std::sqrt(p.e1_z_sq / p.count) : kUndefined;
        for (int a = 0; a < 3; ++a)
            fm.rmse_formation[a] =
                p.count > 0 ? std::sqrt(p.formation_sq[a] / p.count) : kUndefined;
        for (int k = 0; k < kQuantities; ++k) {
            // Settled at the sample after the last violation, unless that was the window's last
            // sample.
            if (s.status == RunStatus::diverged || p.last_violation[k] >= p.last_in_window) {
                fm.settling[k] = kInf;
            } else if (p.last_violation[k] == -kInf) {
                fm.settling[k] = 0.0;
            } else {
                fm.settling[k] = p.last_violation[k] + m_->T;
            }
            fm.steady[k] = reached_steady && p.steady_count[k] > 0
                               ? p.steady_sum[k] / p.steady_count[k]
                               : kUndefined;
            r.settling[k] = std::max(r.settling[k], fm.settling[k]);
            r.steady[k] = std::isnan(fm.steady[k]) || std::isnan(r.steady[k])
                              ? kUndefined
                              : std::max(r.steady[k], fm.steady[k]);
        }
        const bool water = m_->current.active() && p.count > 0;
        fm.current_mean = water ? p.current_sum / double(p.count) : kUndefined;
        fm.current_max = water ? p.current_max : kUndefined;
        r.followers.push_back(fm);
    }
    r.current = m_->current.active();
    const AcousticModel& a = m_->acoustic;
    r.acoustic = a.enabled;
    for (std::size_t p = 0; p < a.pairs() && p < s.messages.link_stats.size(); ++p) {
        const LinkStats& st = s.messages.link_stats[p];
        const int from = a.pair_from[p] == m_->n ? -1 : a.pair_from[p];
        r.channel.push_back({vehicle_name(m_->mission, from),
                             vehicle_name(m_->mission, a.pair_to[p]), from, a.pair_to[p], st});
        r.channel_total.sent += st.sent;
        r.channel_total.delivered += st.delivered;
        r.channel_total.lost_range += st.lost_range;
        r.channel_total.lost_collision += st.lost_collision;
        r.channel_total.lost_random += st.lost_random;
    }
    r.bounds = bounds_;
    r.warnings = warnings_;
    r.actions = timeline_.finish(s.t);
    r.min_separation = closest_;
    r.min_separation_a = vehicle_name(m_->mission, closest_.a);
    r.min_separation_b = vehicle_name(m_->mission, closest_.b);
    return r;
}

Bounds calc_mission_bounds(const Mission& m) {
    const SparseGraph g = make_graph(m);
    BoundInputs in;
    in.fxtdo = {m.fxtdo.k1, m.fxtdo.k2, m.fxtdo.k3, m.observers.alpha, m.observers.beta};
    in.k4 = m.fxtso.k4;
    in.k5 = m.fxtso.k5;
    in.k6 = m.fxtso.k6;
    in.k7 = m.fxtso.k7;
    in.kappa1 = m.controller.kappa1;
    in.kappa2 = m.controller.kappa2;
    in.omega = m.bounds.omega;
    return calc_bounds(in, g);
}

std::string status_name(RunStatus s) {
    switch (s) {
        case RunStatus::running:
            return "running";
        case RunStatus::finished:
            return "finished";
        case RunStatus::diverged:
            return "diverged";
    }
    return "unknown";
}

namespace {
// JSON has no infinity or NaN, and a number is never a string (a client's column of settling
// times must stay numeric): null for an unsettled or undefined value, and beside the settling
// times a `settled` object that tells "never settled" (false) from a time (true).
nlohmann::json number_or_null(double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

nlohmann::json quantities_json(const std::array<double, kQuantities>& q) {
    nlohmann::json j = nlohmann::json::object();
    for (int k = 0; k < kQuantities; ++k) j[kQuantityNames[k]] = number_or_null(q[k]);
    return j;
}

nlohmann::json settled_json(const std::array<double, kQuantities>& settling) {
    nlohmann::json j = nlohmann::json::object();
    for (int k = 0; k < kQuantities; ++k) j[kQuantityNames[k]] = std::isfinite(settling[k]);
    return j;
}
}  // namespace

nlohmann::json link_stats_json(const LinkStats& s) {
    return {{"sent", s.sent},
            {"delivered", s.delivered},
            {"lost_range", s.lost_range},
            {"lost_collision", s.lost_collision},
            {"lost_random", s.lost_random},
            {"delivery_ratio", s.sent > 0 ? nlohmann::json(double(s.delivered) / double(s.sent))
                                          : nlohmann::json(nullptr)}};
}

nlohmann::json channel_stats_json(const RunMetrics& r) {
    nlohmann::json links = nlohmann::json::array();
    for (const auto& l : r.channel) {
        nlohmann::json j = link_stats_json(l.stats);
        j["from"] = l.from;
        j["to"] = l.to;
        links.push_back(std::move(j));
    }
    return {
        {"acoustic", r.acoustic}, {"total", link_stats_json(r.channel_total)}, {"links", links}};
}

nlohmann::json metrics_to_json(const RunMetrics& r) {
    nlohmann::json j;
    j["mission"] = r.mission;
    j["status"] = status_name(r.status);
    j["divergence"] = r.divergence.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.divergence);
    j["t_end"] = r.t_end;
    j["bounds"] = {{"T_d", r.bounds.T_d},
                   {"T_e", r.bounds.T_e},
                   {"T_s", r.bounds.T_s},
                   {"lambda2", r.bounds.lambda2},
                   {"lambda_min", r.bounds.lambda_min},
                   {"leader_weight_min", r.bounds.leader_weight_min},
                   {"n", r.bounds.n}};
    j["settling"] = quantities_json(r.settling);
    j["settled"] = settled_json(r.settling);
    j["steady"] = quantities_json(r.steady);
    j["warnings"] = r.warnings;
    if (r.min_separation.found()) {
        j["min_separation"] = {{"distance", r.min_separation.distance},
                               {"pair", {r.min_separation_a, r.min_separation_b}},
                               {"vehicles", {r.min_separation.a, r.min_separation.b}},
                               {"time", r.min_separation.time}};
    } else {
        j["min_separation"] = nullptr;  // fewer than two vehicles with finite positions
    }
    j["channel"] = r.acoustic ? channel_stats_json(r) : nlohmann::json(nullptr);
    j["followers"] = nlohmann::json::array();
    for (const auto& f : r.followers) {
        j["followers"].push_back(
            {{"name", f.name},
             {"events", f.events},
             {"samples", f.samples},
             {"saving_rate", f.saving_rate},
             {"min_interval", number_or_null(f.min_interval)},
             {"mean_interval", number_or_null(f.mean_interval)},
             {"rmse_e1_z", number_or_null(f.rmse_e1_z)},
             {"rmse_formation",
              {number_or_null(f.rmse_formation[0]), number_or_null(f.rmse_formation[1]),
               number_or_null(f.rmse_formation[2])}},
             {"settling", quantities_json(f.settling)},
             {"settled", settled_json(f.settling)},
             {"steady", quantities_json(f.steady)},
             {"current_speed",
              {{"mean", number_or_null(f.current_mean)}, {"max", number_or_null(f.current_max)}}}});
    }
    using nlohmann::json;
    j["actions"] = json::array();
    for (const auto& a : r.actions) {
        json cut = json::array();
        for (std::size_t k = 0; k < a.cut_off.size(); ++k)
            cut.push_back({{"follower", a.cut_off[k]}, {"seconds", a.cut_off_for[k]}});
        j["actions"].push_back(
            {{"index", a.index},
             {"t", a.t},
             {"action", a.action},
             {"cut_off", cut},
             {"restored", a.restored},
             {"peak_error", number_or_null(a.peak_error)},
             {"recovery", a.recovery ? json(*a.recovery) : json(nullptr)},
             {"recovered", a.watched ? json(a.recovery.has_value()) : json(nullptr)}});
    }
    return j;
}

}  // namespace shoal
