// Missions written back: every field, in the order of Mission's members; each compact part
// (a generated fleet, a sparse topology) in the form it was written.
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>

#include "sim/json_fields.hpp"
#include "sim/mission_json.hpp"
#include "sim/mission_sections.hpp"

namespace shoal {

namespace {

using nlohmann::json;

template <class Json>
Json optional_number_json(const std::optional<double>& x) {
    return x ? Json(*x) : Json(nullptr);
}

template <class Json>
Json delay_json(const DelaySpec& d) {
    Json j;
    j["model"] = name_of(kDelayModels, d.model);
    j["value"] = d.value;
    j["expression"] = d.expression;
    j["sound_speed"] = d.sound_speed;
    j["processing"] = d.processing;
    return j;
}
// Built for both json (sorted keys, the declared return type) and ordered_json (the file
// keeps the order of Mission's members, which reads better).
template <class Json>
Json mission_json(const Mission& m) {
    Json j;
    j["name"] = m.name;
    j["description"] = m.description;
    j["seed"] = m.seed;
    j["time"]["step"] = m.time.step;
    j["time"]["end"] = m.time.end;
    j["sampling"]["period"] = m.sampling.period;
    j["sampling"]["average"] = m.sampling.average;

    Json& vehicles = j["vehicles"];
    vehicles["preset"] = m.vehicles.preset;
    if (m.vehicles.parameters) {
        vehicles["parameters"]["mass"] = m.vehicles.parameters->mass;
        vehicles["parameters"]["damping"] = m.vehicles.parameters->damping;
        vehicles["parameters"]["restoring"] = m.vehicles.parameters->restoring;
    } else {
        vehicles["parameters"] = nullptr;
    }
    vehicles["variation"] = m.vehicles.variation;
    vehicles["thrust_limit"] =
        m.vehicles.thrust_limit ? Json(*m.vehicles.thrust_limit) : Json(nullptr);
    if (m.vehicles.fleet) {
        vehicles["fleet"] = fleet_json<Json>(m.vehicles, m.leader);
    } else {
        vehicles["followers"] = Json::array();
        for (const auto& f : m.vehicles.followers) {
            Json follower;
            follower["name"] = f.name;
            follower["eta"] = f.eta;
            follower["nu"] = f.nu;
            follower["offset"] = f.offset;
            vehicles["followers"].push_back(std::move(follower));
        }
    }

    j["leader"]["radius"] = m.leader.radius;
    j["leader"]["omega"] = m.leader.omega;
    j["leader"]["climb"] = m.leader.climb;

    j["topology"] = topology_json<Json>(m);

    Json& channel = j["channel"];
    channel["delay"] = delay_json<Json>(m.channel.delay);
    channel["loss"] = m.channel.loss;
    channel["links"] = Json::array();
    for (const auto& link : m.channel.links) {
        Json l;
        l["to"] = link.to;
        l["from"] = link.from;
        l["delay"] = link.delay ? delay_json<Json>(*link.delay) : Json(nullptr);
        l["loss"] = optional_number_json<Json>(link.loss);
        channel["links"].push_back(std::move(l));
    }
    channel["measurement_noise_variance"] = m.channel.measurement_noise_variance;
    channel["compensation"] = name_of(kCompensations, m.channel.compensation);
    channel["compensate_event_messages"] = m.channel.compensate_event_messages;

    Json& disturbance = j["disturbance"];
    disturbance["frame"] = name_of(kFrames, m.disturbance.frame);
    for (std::size_t k = 0; k < kDofNames.size(); ++k) {
        Json segments = Json::array();
        for (const auto& s : m.disturbance.dofs[k]) {
            Json segment;
            segment["until"] = std::isinf(s.until) && s.until > 0 ? Json(nullptr) : Json(s.until);
            segment["expression"] = s.expression;
            segments.push_back(std::move(segment));
        }
        disturbance["dofs"][std::string(kDofNames[k])] = std::move(segments);
    }
    disturbance["noise_std"] = m.disturbance.noise_std;

    j["fxtdo"]["k1"] = m.fxtdo.k1;
    j["fxtdo"]["k2"] = m.fxtdo.k2;
    j["fxtdo"]["k3"] = m.fxtdo.k3;
    j["fxtdo"]["input_filter_tau"] = m.fxtdo.input_filter_tau;
    j["fxtso"]["k4"] = m.fxtso.k4;
    j["fxtso"]["k5"] = m.fxtso.k5;
    j["fxtso"]["k6"] = m.fxtso.k6;
    j["fxtso"]["k7"] = m.fxtso.k7;
    j["observers"]["alpha"] = m.observers.alpha;
    j["observers"]["beta"] = m.observers.beta;
    j["observers"]["initial_estimate"] = name_of(kInitialEstimates, m.observers.initial_estimate);
    j["observers"]["disturbance"] = name_of(kDisturbanceObservers, m.observers.disturbance);
    j["do"]["bandwidth"] = m.linear_do.bandwidth;
    j["eso"]["bandwidth"] = m.eso.bandwidth;

    const ControllerSpec& c = m.controller;
    Json& controller = j["controller"];
    controller["rho1"] = c.rho1;
    controller["rho2"] = c.rho2;
    controller["rho3"] = c.rho3;
    controller["rho4"] = c.rho4;
    controller["beta1"] = c.beta1;
    controller["beta2"] = c.beta2;
    controller["beta3"] = c.beta3;
    controller["beta4"] = c.beta4;
    controller["b1"] = c.b1;
    controller["b2"] = c.b2;
    controller["b3"] = c.b3;
    controller["b4"] = c.b4;
    controller["kappa1"] = c.kappa1;
    controller["kappa2"] = c.kappa2;
    controller["kappa3"] = c.kappa3;
    controller["chi"] = c.chi;
    controller["law"] = name_of(kControlLaws, c.law);
    controller["coupling"] = name_of(kCouplings, c.coupling);
    controller["power_cap"] = optional_number_json<Json>(c.power_cap);
    controller["linear_zone"] = c.linear_zone;
    controller["accel_limit"] = optional_number_json<Json>(c.accel_limit);

    j["consensus"]["neighbour_weight"] = m.consensus.neighbour_weight;
    j["trigger"]["mode"] = name_of(kTriggerModes, m.trigger.mode);
    j["trigger"]["static_threshold"] = m.trigger.static_threshold;
    j["trigger"]["holds"] = name_of(kHolds, m.trigger.holds);
    j["trigger"]["kappa4"] = m.trigger.kappa4;
    j["trigger"]["kappa5"] = m.trigger.kappa5;
    j["bounds"]["omega"] = m.bounds.omega;

    const MetricsSpec& mt = m.metrics;
    j["metrics"]["window_end"] = mt.window_end;
    j["metrics"]["steady_window"] = mt.steady_window;
    j["metrics"]["disturbance_tolerance"] = mt.disturbance_tolerance;
    j["metrics"]["leader_position_tolerance"] = mt.leader_position_tolerance;
    j["metrics"]["leader_velocity_tolerance"] = mt.leader_velocity_tolerance;
    j["metrics"]["formation_position_tolerance"] = mt.formation_position_tolerance;
    j["metrics"]["formation_angle_tolerance"] = mt.formation_angle_tolerance;
    return j;
}

}  // namespace

nlohmann::json mission_to_json(const Mission& m) {
    return mission_json<json>(m);
}

void save_mission_file(const Mission& m, const std::string& path) {
    // Same folder as the target so that the rename cannot cross file systems.
    const std::string temp = path + ".tmp";
    const auto fail = [&](const std::string& reason) {
        std::error_code ignored;
        std::filesystem::remove(temp, ignored);
        refuse(path, reason);
    };
    {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        if (!out) fail("cannot write " + temp + ": " + std::strerror(errno));
        out << mission_json<nlohmann::ordered_json>(m).dump(2) << '\n';
        out.flush();
        if (!out) fail("cannot write " + temp + ": " + std::strerror(errno));
        out.close();
        if (!out) fail("cannot close " + temp + ": " + std::strerror(errno));
    }
    std::error_code error;
    std::filesystem::rename(temp, path, error);
    if (error) fail("cannot replace the file: " + error.message());
}

}  // namespace shoal
