// Mission files read strictly: every key known, every value of its type, every refusal naming
// its JSON path; then validate_mission (sim/mission_validate.cpp).
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "sim/json_fields.hpp"
#include "sim/mission_json.hpp"
#include "sim/mission_sections.hpp"

namespace shoal {

namespace {

using nlohmann::json;

void read_delay(const json& j, const std::string& path, DelaySpec& d) {
    const Fields f(j, path, {"model", "value", "expression", "sound_speed", "processing"});
    f.choice("model", d.model, kDelayModels);
    f.number("value", d.value);
    f.string("expression", d.expression);
    f.number("sound_speed", d.sound_speed);
    f.number("processing", d.processing);
}

void read_follower(const json& j, const std::string& path, FollowerSpec& spec) {
    const Fields f(j, path, {"name", "eta", "nu", "offset"});
    f.string("name", spec.name);
    f.vec5("eta", spec.eta);
    f.vec5("nu", spec.nu);
    f.vec5("offset", spec.offset);
}

// The followers are either listed or generated (vehicles.fleet); a fleet's initial states
// default to the leader's planned start, so the leader is read first.
void read_vehicles(const json& j, const std::string& path, const LeaderSpec& leader,
                   VehiclesSpec& v) {
    const Fields f(j, path,
                   {"preset", "parameters", "variation", "thrust_limit", "fleet", "followers"});
    f.string("preset", v.preset);
    if (const json* p = f.find("parameters")) {
        if (p->is_null()) {
            v.parameters.reset();
        } else {
            VehicleParameters params;
            const Fields pf(*p, f.path("parameters"), {"mass", "damping", "restoring"});
            pf.vec5("mass", params.mass);
            pf.vec5("damping", params.damping);
            pf.number("restoring", params.restoring);
            v.parameters = params;
        }
    }
    f.number("variation", v.variation);
    if (const json* t = f.find("thrust_limit")) {
        v.thrust_limit =
            t->is_null() ? std::nullopt : std::optional(read_vec5(*t, f.path("thrust_limit")));
    }
    const json* fleet = f.find("fleet");
    if (fleet != nullptr && fleet->is_null()) fleet = nullptr;
    const json* list = f.find("followers");
    if (fleet != nullptr && list != nullptr) {
        refuse(f.path("followers"),
               "the followers are either listed (followers) or generated (fleet), not both; "
               "a generated fleet's differences go in fleet.overrides");
    }
    if (fleet != nullptr) {
        read_fleet(*fleet, f.path("fleet"), leader, v);
    } else if (list != nullptr) {
        v.fleet.reset();
        const std::string list_path = f.path("followers");
        read_array(*list, list_path);
        v.followers.clear();
        v.followers.reserve(list->size());
        for (std::size_t i = 0; i < list->size(); ++i) {
            FollowerSpec spec;
            read_follower((*list)[i], index_path(list_path, i), spec);
            v.followers.push_back(std::move(spec));
        }
    }
}
void read_channel(const json& j, const std::string& path, ChannelSpec& c) {
    const Fields f(j, path,
                   {"delay", "loss", "links", "measurement_noise_variance", "compensation",
                    "compensate_event_messages"});
    if (const json* d = f.find("delay")) read_delay(*d, f.path("delay"), c.delay);
    f.number("loss", c.loss);
    if (const json* list = f.find("links")) {
        const std::string list_path = f.path("links");
        read_array(*list, list_path);
        c.links.clear();
        for (std::size_t i = 0; i < list->size(); ++i) {
            LinkSpec link;
            const Fields lf((*list)[i], index_path(list_path, i), {"to", "from", "delay", "loss"});
            if (const json* v = lf.find("to")) link.to = read_int(*v, lf.path("to"));
            if (const json* v = lf.find("from")) link.from = read_int(*v, lf.path("from"));
            if (const json* d = lf.find("delay"); d != nullptr && !d->is_null()) {
                DelaySpec delay;
                read_delay(*d, lf.path("delay"), delay);
                link.delay = delay;
            }
            lf.optional_number("loss", link.loss);
            c.links.push_back(std::move(link));
        }
    }
    f.number("measurement_noise_variance", c.measurement_noise_variance);
    f.choice("compensation", c.compensation, kCompensations);
    f.boolean("compensate_event_messages", c.compensate_event_messages);
}

void read_disturbance(const json& j, const std::string& path, DisturbanceSpec& d) {
    const Fields f(j, path, {"frame", "dofs", "noise_std"});
    f.choice("frame", d.frame, kFrames);
    if (const json* dofs = f.find("dofs")) {
        const Fields df(*dofs, f.path("dofs"), {"u", "v", "w", "q", "r"});
        for (std::size_t k = 0; k < kDofNames.size(); ++k) {
            const json* list = df.find(kDofNames[k]);
            if (list == nullptr) continue;
            const std::string list_path = df.path(kDofNames[k]);
            read_array(*list, list_path);
            auto& segments = d.dofs[k];
            segments.clear();
            for (std::size_t s = 0; s < list->size(); ++s) {
                DisturbanceSegment segment;
                const Fields sf((*list)[s], index_path(list_path, s), {"until", "expression"});
                if (const json* until = sf.find("until")) {
                    // null is "forever": JSON has no infinity.
                    segment.until = until->is_null() ? std::numeric_limits<double>::infinity()
                                                     : read_number(*until, sf.path("until"));
                }
                sf.string("expression", segment.expression);
                segments.push_back(std::move(segment));
            }
        }
    }
    f.number("noise_std", d.noise_std);
}

}  // namespace

Mission mission_from_json(const nlohmann::json& j) {
    Mission m;
    const Fields f(j, "", {"name",       "description", "seed",      "time",    "sampling",
                           "vehicles",   "leader",      "topology",  "channel", "disturbance",
                           "fxtdo",      "fxtso",       "observers", "do",      "eso",
                           "controller", "consensus",   "trigger",   "bounds",  "metrics"});
    f.string("name", m.name);
    f.string("description", m.description);
    if (const json* seed = f.find("seed")) m.seed = read_seed(*seed, "seed");
    if (const json* v = f.find("time")) {
        const Fields s(*v, "time", {"step", "end"});
        s.number("step", m.time.step);
        s.number("end", m.time.end);
    }
    if (const json* v = f.find("sampling")) {
        const Fields s(*v, "sampling", {"period", "average"});
        s.number("period", m.sampling.period);
        s.boolean("average", m.sampling.average);
    }
    if (const json* v = f.find("leader")) {
        const Fields s(*v, "leader", {"radius", "omega", "climb"});
        s.number("radius", m.leader.radius);
        s.number("omega", m.leader.omega);
        s.number("climb", m.leader.climb);
    }
    if (const json* v = f.find("vehicles")) read_vehicles(*v, "vehicles", m.leader, m.vehicles);
    // The topology's shape depends on the fleet's size, so that is checked first.
    check_fleet_size(m.vehicles.followers.size());
    if (const json* v = f.find("topology")) {
        read_topology(*v, "topology", m.vehicles.followers, m.topology);
    }
    if (const json* v = f.find("channel")) read_channel(*v, "channel", m.channel);
    if (const json* v = f.find("disturbance")) read_disturbance(*v, "disturbance", m.disturbance);
    if (const json* v = f.find("fxtdo")) {
        const Fields s(*v, "fxtdo", {"k1", "k2", "k3", "input_filter_tau"});
        s.number("k1", m.fxtdo.k1);
        s.number("k2", m.fxtdo.k2);
        s.number("k3", m.fxtdo.k3);
        s.number("input_filter_tau", m.fxtdo.input_filter_tau);
    }
    if (const json* v = f.find("fxtso")) {
        const Fields s(*v, "fxtso", {"k4", "k5", "k6", "k7"});
        s.number("k4", m.fxtso.k4);
        s.number("k5", m.fxtso.k5);
        s.number("k6", m.fxtso.k6);
        s.number("k7", m.fxtso.k7);
    }
    if (const json* v = f.find("observers")) {
        const Fields s(*v, "observers", {"alpha", "beta", "initial_estimate", "disturbance"});
        s.choice("disturbance", m.observers.disturbance, kDisturbanceObservers);
        s.number("alpha", m.observers.alpha);
        s.number("beta", m.observers.beta);
        s.choice("initial_estimate", m.observers.initial_estimate, kInitialEstimates);
    }
    if (const json* v = f.find("controller")) {
        ControllerSpec& c = m.controller;
        const Fields s(
            *v, "controller",
            {"rho1",   "rho2", "rho3", "rho4",     "beta1",     "beta2",       "beta3",
             "beta4",  "b1",   "b2",   "b3",       "b4",        "kappa1",      "kappa2",
             "kappa3", "chi",  "law",  "coupling", "power_cap", "linear_zone", "accel_limit"});
        s.number("rho1", c.rho1);
        s.number("rho2", c.rho2);
        s.number("rho3", c.rho3);
        s.number("rho4", c.rho4);
        s.number("beta1", c.beta1);
        s.number("beta2", c.beta2);
        s.number("beta3", c.beta3);
        s.number("beta4", c.beta4);
        s.number("b1", c.b1);
        s.number("b2", c.b2);
        s.number("b3", c.b3);
        s.number("b4", c.b4);
        s.number("kappa1", c.kappa1);
        s.number("kappa2", c.kappa2);
        s.number("kappa3", c.kappa3);
        s.number("chi", c.chi);
        s.choice("coupling", c.coupling, kCouplings);
        s.choice("law", c.law, kControlLaws);
        s.optional_number("power_cap", c.power_cap);
        s.number("linear_zone", c.linear_zone);
        s.optional_number("accel_limit", c.accel_limit);
    }
    if (const json* v = f.find("consensus")) {
        const Fields s(*v, "consensus", {"neighbour_weight"});
        s.number("neighbour_weight", m.consensus.neighbour_weight);
    }
    if (const json* v = f.find("trigger")) {
        const Fields s(*v, "trigger", {"mode", "holds", "kappa4", "kappa5", "static_threshold"});
        s.choice("mode", m.trigger.mode, kTriggerModes);
        s.number("static_threshold", m.trigger.static_threshold);
        s.choice("holds", m.trigger.holds, kHolds);
        s.number("kappa4", m.trigger.kappa4);
        s.number("kappa5", m.trigger.kappa5);
    }
    if (const json* v = f.find("do")) {
        const Fields s(*v, "do", {"bandwidth"});
        s.number("bandwidth", m.linear_do.bandwidth);
    }
    if (const json* v = f.find("eso")) {
        const Fields s(*v, "eso", {"bandwidth"});
        s.number("bandwidth", m.eso.bandwidth);
    }
    if (const json* v = f.find("bounds")) {
        const Fields s(*v, "bounds", {"omega"});
        s.number("omega", m.bounds.omega);
    }
    if (const json* v = f.find("metrics")) {
        MetricsSpec& mt = m.metrics;
        const Fields s(*v, "metrics",
                       {"window_end", "steady_window", "disturbance_tolerance",
                        "leader_position_tolerance", "leader_velocity_tolerance",
                        "formation_position_tolerance", "formation_angle_tolerance"});
        s.number("window_end", mt.window_end);
        s.number("steady_window", mt.steady_window);
        s.number("disturbance_tolerance", mt.disturbance_tolerance);
        s.number("leader_position_tolerance", mt.leader_position_tolerance);
        s.number("leader_velocity_tolerance", mt.leader_velocity_tolerance);
        s.number("formation_position_tolerance", mt.formation_position_tolerance);
        s.number("formation_angle_tolerance", mt.formation_angle_tolerance);
    }
    validate_mission(m);
    return m;
}

Mission edit_follower(const Mission& base, std::size_t index, const nlohmann::json& fields) {
    Mission m = base;
    read_follower(fields, index_path("vehicles.followers", index), m.vehicles.followers.at(index));
    validate_mission(m);
    return m;
}

Mission load_mission_file(const std::string& path) {
    if (std::filesystem::is_directory(path)) refuse(path, "cannot open: it is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) refuse(path, std::string("cannot open: ") + std::strerror(errno));
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (in.bad()) refuse(path, std::string("cannot read: ") + std::strerror(errno));
    json doc;
    try {
        doc = json::parse(text);
    } catch (const json::exception& e) {
        // parse_error for syntax, out_of_range for numbers such as 1e400.
        refuse(path, std::string("not valid JSON: ") + e.what());
    }
    return mission_from_json(doc);
}

}  // namespace shoal
