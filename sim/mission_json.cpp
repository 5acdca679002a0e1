// Mission <-> JSON: strict reading (every refusal names its JSON path), canonical writing,
// whole-mission validation and the article's theorem conditions as warnings.
#include "sim/mission_json.hpp"

#include "sim/expression.hpp"
#include "sim/number_text.hpp"


#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <utility>

namespace shoal {

namespace {

using nlohmann::json;

// The path given to errors about the document as a whole (not one of its keys).
constexpr const char* kRootPath = "(file)";

[[noreturn]] void refuse(const std::string& path, const std::string& reason) {
    throw MissionError(path, reason);
}

std::string child_path(const std::string& parent, std::string_view key) {
    return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string index_path(const std::string& parent, std::size_t i) {
    return parent + "[" + std::to_string(i) + "]";
}

std::string describe(const json& v) {
    switch (v.type()) {
        case json::value_t::null:
            return "null";
        case json::value_t::boolean:
            return "a boolean";
        case json::value_t::string:
            return "a string";
        case json::value_t::number_integer:
        case json::value_t::number_unsigned:
        case json::value_t::number_float:
            return "a number";
        case json::value_t::object:
            return "an object";
        case json::value_t::array:
            return "an array";
        default:
            return "a binary value";
    }
}

// ---- enumerations: one table serves reading and writing -------------------------------

template <class E>
struct Named {
    E value;
    std::string_view name;
};

constexpr std::array<Named<DelaySpec::Model>, 3> kDelayModels{{
    {DelaySpec::Model::constant, "constant"},
    {DelaySpec::Model::expression, "expression"},
    {DelaySpec::Model::acoustic, "acoustic"},
}};
constexpr std::array<Named<Compensation>, 2> kCompensations{{
    {Compensation::none, "none"},
    {Compensation::predict, "predict"},
}};
constexpr std::array<Named<DisturbanceFrame>, 3> kFrames{{
    {DisturbanceFrame::body_acceleration, "body-acceleration"},
    {DisturbanceFrame::body_force, "body-force"},
    {DisturbanceFrame::earth_acceleration, "earth-acceleration"},
}};
constexpr std::array<Named<InitialEstimate>, 2> kInitialEstimates{{
    {InitialEstimate::zero, "zero"},
    {InitialEstimate::leader_plan, "leader-plan"},
}};
constexpr std::array<Named<Coupling>, 2> kCouplings{{
    {Coupling::paper, "paper"},
    {Coupling::local, "local"},
}};
constexpr std::array<Named<Holds>, 2> kHolds{{
    {Holds::control, "control"},
    {Holds::broadcast, "broadcast"},
}};
constexpr std::array<Named<TriggerMode>, 2> kTriggerModes{{
    {TriggerMode::event, "event"},
    {TriggerMode::time, "time"},
}};
constexpr std::array<Named<DisturbanceObserver>, 3> kDisturbanceObservers{{
    {DisturbanceObserver::fxtdo, "fxtdo"},
    {DisturbanceObserver::linear_do, "do"},
    {DisturbanceObserver::eso, "eso"},
}};
constexpr std::array<Named<ControlLaw>, 3> kControlLaws{{
    {ControlLaw::et_fxsmc, "et-fxsmc"},
    {ControlLaw::fsmc, "fsmc"},
    {ControlLaw::fxetc, "fxetc"},
}};
constexpr std::array<std::string_view, 2> kPresets{"formation-literature", "remus100"};

template <class E, std::size_t N>
std::string name_of(const std::array<Named<E>, N>& table, E value) {
    for (const auto& entry : table) {
        if (entry.value == value) return std::string(entry.name);
    }
    return "";  // every enumerator is in its table; unreachable for valid values
}

template <class Range>
std::string quoted_list(const Range& names) {
    std::string out;
    for (const auto& name : names) {
        if (!out.empty()) out += ", ";
        out += "\"" + std::string(name) + "\"";
    }
    return out;
}

// DOF keys of disturbance.dofs, in the order of Mission::disturbance.dofs.
constexpr std::array<std::string_view, 5> kDofNames{"u", "v", "w", "q", "r"};

// ---- reading scalars ----------------------------------------------------------------------

double read_number(const json& v, const std::string& path) {
    if (!v.is_number()) refuse(path, "expected a number, got " + describe(v));
    const double x = v.get<double>();
    if (!std::isfinite(x)) refuse(path, "expected a finite number, got " + format_number(x));
    return x;
}

// JSON integers, and floats such as 3.0 that hold a whole number exactly.
int read_int(const json& v, const std::string& path) {
    if (!v.is_number()) refuse(path, "expected an integer, got " + describe(v));
    constexpr auto lowest = std::numeric_limits<int>::min();
    constexpr auto highest = std::numeric_limits<int>::max();
    if (v.is_number_unsigned()) {
        const auto x = v.get<std::uint64_t>();
        if (x > static_cast<std::uint64_t>(highest)) {
            refuse(path, "integer out of range, got " + std::to_string(x));
        }
        return static_cast<int>(x);
    }
    if (v.is_number_integer()) {
        const auto x = v.get<std::int64_t>();
        if (x < lowest || x > highest)
            refuse(path, "integer out of range, got " + std::to_string(x));
        return static_cast<int>(x);
    }
    const double x = v.get<double>();
    if (!std::isfinite(x) || x != std::floor(x) || x < lowest || x > highest) {
        refuse(path, "expected an integer, got " + format_number(x));
    }
    return static_cast<int>(x);
}

unsigned long long read_seed(const json& v, const std::string& path) {
    if (v.is_number_unsigned()) return v.get<std::uint64_t>();
    if (v.is_number_integer()) {
        const auto x = v.get<std::int64_t>();
        if (x < 0) refuse(path, "expected a non-negative integer, got " + std::to_string(x));
        return static_cast<unsigned long long>(x);
    }
    if (v.is_number_float()) {
        const double x = v.get<double>();
        // 2^64 is exactly representable; below it every whole double converts exactly.
        if (std::isfinite(x) && x >= 0 && x == std::floor(x) && x < 18446744073709551616.0) {
            return static_cast<unsigned long long>(x);
        }
        refuse(path, "expected a non-negative integer, got " + format_number(x));
    }
    refuse(path, "expected a non-negative integer, got " + describe(v));
}

bool read_bool(const json& v, const std::string& path) {
    if (!v.is_boolean()) refuse(path, "expected a boolean (true or false), got " + describe(v));
    return v.get<bool>();
}

std::string read_string(const json& v, const std::string& path) {
    if (!v.is_string()) refuse(path, "expected a string, got " + describe(v));
    return v.get<std::string>();
}

template <class E, std::size_t N>
E read_choice(const json& v, const std::string& path, const std::array<Named<E>, N>& table) {
    std::array<std::string_view, N> names;
    for (std::size_t i = 0; i < N; ++i) names[i] = table[i].name;
    if (!v.is_string()) {
        refuse(path, "expected one of " + quoted_list(names) + ", got " + describe(v));
    }
    const auto text = v.get<std::string>();
    for (const auto& entry : table) {
        if (entry.name == text) return entry.value;
    }
    refuse(path, "expected one of " + quoted_list(names) + ", got \"" + text + "\"");
}

const json& read_array(const json& v, const std::string& path) {
    if (!v.is_array()) refuse(path, "expected an array, got " + describe(v));
    return v;
}

Vec5Array read_vec5(const json& v, const std::string& path) {
    if (!v.is_array()) refuse(path, "expected an array of 5 numbers, got " + describe(v));
    if (v.size() != 5) {
        refuse(path,
               "expected an array of 5 numbers, got " + std::to_string(v.size()) + " elements");
    }
    Vec5Array out{};
    for (std::size_t k = 0; k < 5; ++k) out[k] = read_number(v[k], index_path(path, k));
    return out;
}

std::vector<double> read_numbers(const json& v, const std::string& path) {
    read_array(v, path);
    std::vector<double> out;
    out.reserve(v.size());
    for (std::size_t k = 0; k < v.size(); ++k)
        out.push_back(read_number(v[k], index_path(path, k)));
    return out;
}

// One JSON object of the mission: refuses keys it does not know and reads those present,
// leaving the target untouched when a key is absent (the Mission defaults then hold).
class Fields {
  public:
    Fields(const json& j, std::string path, std::initializer_list<std::string_view> keys)
        : j_(j), path_(std::move(path)) {
        if (!j_.is_object()) {
            refuse(path_.empty() ? kRootPath : path_, "expected an object, got " + describe(j_));
        }
        for (const auto& item : j_.items()) {
            bool known = false;
            for (const auto key : keys) known = known || key == item.key();
            if (!known) {
                std::string expected;
                for (const auto key : keys) {
                    if (!expected.empty()) expected += ", ";
                    expected += key;
                }
                refuse(child_path(path_, item.key()), "unknown key; expected one of " + expected);
            }
        }
    }

    const json* find(std::string_view key) const {
        const auto it = j_.find(key);
        return it == j_.end() ? nullptr : &*it;
    }
    std::string path(std::string_view key) const { return child_path(path_, key); }

    void number(std::string_view key, double& out) const {
        if (const json* v = find(key)) out = read_number(*v, path(key));
    }
    void optional_number(std::string_view key, std::optional<double>& out) const {
        if (const json* v = find(key)) {
            out = v->is_null() ? std::nullopt : std::optional(read_number(*v, path(key)));
        }
    }
    void boolean(std::string_view key, bool& out) const {
        if (const json* v = find(key)) out = read_bool(*v, path(key));
    }
    void string(std::string_view key, std::string& out) const {
        if (const json* v = find(key)) out = read_string(*v, path(key));
    }
    void vec5(std::string_view key, Vec5Array& out) const {
        if (const json* v = find(key)) out = read_vec5(*v, path(key));
    }
    template <class E, std::size_t N>
    void choice(std::string_view key, E& out, const std::array<Named<E>, N>& table) const {
        if (const json* v = find(key)) out = read_choice(*v, path(key), table);
    }

  private:
    const json& j_;
    std::string path_;
};

// ---- reading sections ---------------------------------------------------------------------

void read_delay(const json& j, const std::string& path, DelaySpec& d) {
    const Fields f(j, path, {"model", "value", "expression", "sound_speed", "processing"});
    f.choice("model", d.model, kDelayModels);
    f.number("value", d.value);
    f.string("expression", d.expression);
    f.number("sound_speed", d.sound_speed);
    f.number("processing", d.processing);
}

void read_vehicles(const json& j, const std::string& path, VehiclesSpec& v) {
    const Fields f(j, path, {"preset", "parameters", "variation", "thrust_limit", "followers"});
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
    if (const json* list = f.find("followers")) {
        const std::string list_path = f.path("followers");
        read_array(*list, list_path);
        v.followers.clear();
        v.followers.reserve(list->size());
        for (std::size_t i = 0; i < list->size(); ++i) {
            FollowerSpec spec;
            const Fields ff((*list)[i], index_path(list_path, i), {"name", "eta", "nu", "offset"});
            ff.string("name", spec.name);
            ff.vec5("eta", spec.eta);
            ff.vec5("nu", spec.nu);
            ff.vec5("offset", spec.offset);
            v.followers.push_back(std::move(spec));
        }
    }
}

void read_topology(const json& j, const std::string& path, TopologySpec& t) {
    const Fields f(j, path, {"adjacency", "leader"});
    if (const json* rows = f.find("adjacency")) {
        const std::string rows_path = f.path("adjacency");
        read_array(*rows, rows_path);
        t.adjacency.clear();
        t.adjacency.reserve(rows->size());
        for (std::size_t i = 0; i < rows->size(); ++i) {
            t.adjacency.push_back(read_numbers((*rows)[i], index_path(rows_path, i)));
        }
    }
    if (const json* leader = f.find("leader")) t.leader = read_numbers(*leader, f.path("leader"));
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

// ---- writing ------------------------------------------------------------------------------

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
    vehicles["followers"] = Json::array();
    for (const auto& f : m.vehicles.followers) {
        Json follower;
        follower["name"] = f.name;
        follower["eta"] = f.eta;
        follower["nu"] = f.nu;
        follower["offset"] = f.offset;
        vehicles["followers"].push_back(std::move(follower));
    }

    j["leader"]["radius"] = m.leader.radius;
    j["leader"]["omega"] = m.leader.omega;
    j["leader"]["climb"] = m.leader.climb;

    j["topology"]["adjacency"] = Json::array();
    for (const auto& row : m.topology.adjacency) j["topology"]["adjacency"].push_back(Json(row));
    j["topology"]["leader"] = Json(m.topology.leader);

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

// ---- validation ---------------------------------------------------------------------------

void require_finite(double x, const std::string& path) {
    if (!std::isfinite(x)) refuse(path, "must be a finite number, got " + format_number(x));
}

void require_positive(double x, const std::string& path) {
    if (!std::isfinite(x) || x <= 0) refuse(path, "must be positive, got " + format_number(x));
}

void require_non_negative(double x, const std::string& path) {
    if (!std::isfinite(x) || x < 0) refuse(path, "must be non-negative, got " + format_number(x));
}


// The simulator's own expression type, with failures turned into refusals at `path`.
TimeExpression compile_expression(const std::string& text, const std::string& path) {
    try {
        return TimeExpression(text);
    } catch (const std::invalid_argument& e) {
        refuse(path, e.what());
    }
}

double evaluate_expression(const TimeExpression& e, double t, const std::string& path) {
    try {
        return e(t);
    } catch (const std::runtime_error& err) {
        refuse(path, "cannot evaluate at t = " + format_number(t) + " s: " + err.what());
    }
}

// Only the chosen model's fields are range-checked: the others are inert, and refusing a
// stale value there would block switching models.
void validate_delay(const DelaySpec& d, const std::string& path, const Mission& m) {
    require_finite(d.value, child_path(path, "value"));
    require_finite(d.sound_speed, child_path(path, "sound_speed"));
    require_finite(d.processing, child_path(path, "processing"));
    switch (d.model) {
        case DelaySpec::Model::constant:
            if (d.value < 0) {
                refuse(child_path(path, "value"),
                       "a delay cannot be negative, got " + format_number(d.value));
            }
            break;
        case DelaySpec::Model::acoustic:
            require_positive(d.sound_speed, child_path(path, "sound_speed"));
            if (d.processing < 0) {
                refuse(child_path(path, "processing"),
                       "a processing delay cannot be negative, got " + format_number(d.processing));
            }
            break;
        case DelaySpec::Model::expression: {
            const std::string expr_path = child_path(path, "expression");
            const TimeExpression delay = compile_expression(d.expression, expr_path);
            // The channel evaluates the delay at send times, which are sample times.
            const double period = m.sampling.period;
            const auto samples = static_cast<long long>(std::floor(m.time.end / period + 1e-9));
            for (long long k = 0; k <= samples; ++k) {
                const double t = static_cast<double>(k) * period;
                const double value = evaluate_expression(delay, t, expr_path);
                if (!std::isfinite(value) || value < 0) {
                    refuse(expr_path, "evaluates to " + format_number(value) +
                                          " at t = " + format_number(t) +
                                          " s; a delay must be finite and non-negative");
                }
            }
            break;
        }
    }
}

void validate_time(const Mission& m) {
    require_positive(m.time.step, "time.step");
    require_positive(m.time.end, "time.end");
    require_positive(m.sampling.period, "sampling.period");
    const double ratio = m.sampling.period / m.time.step;
    const double whole = std::round(ratio);
    if (whole < 1 || std::abs(ratio - whole) > 1e-9 * ratio) {
        refuse("sampling.period", "must be a whole multiple of time.step (" +
                                      format_number(m.time.step) +
                                      " s); period / step = " + format_number(ratio));
    }
}

void validate_vehicles(const Mission& m) {
    const VehiclesSpec& v = m.vehicles;
    bool known_preset = false;
    for (const auto preset : kPresets) known_preset = known_preset || preset == v.preset;
    if (!known_preset) {
        refuse("vehicles.preset",
               "expected one of " + quoted_list(kPresets) + ", got \"" + v.preset + "\"");
    }
    if (v.parameters) {
        for (std::size_t k = 0; k < 5; ++k) {
            require_positive(v.parameters->mass[k], index_path("vehicles.parameters.mass", k));
            require_positive(v.parameters->damping[k],
                             index_path("vehicles.parameters.damping", k));
        }
        require_non_negative(v.parameters->restoring, "vehicles.parameters.restoring");
    }
    if (!std::isfinite(v.variation) || v.variation < 0 || v.variation > 0.5) {
        refuse("vehicles.variation", "must be in [0, 0.5], got " + format_number(v.variation));
    }
    if (v.thrust_limit) {
        for (std::size_t k = 0; k < 5; ++k) {
            require_positive((*v.thrust_limit)[k], index_path("vehicles.thrust_limit", k));
        }
    }

    const std::size_t n = v.followers.size();
    if (n == 0) refuse("vehicles.followers", "at least one follower is needed");
    if (n > static_cast<std::size_t>(kMaxFollowers)) {
        refuse("vehicles.followers", "at most " + std::to_string(kMaxFollowers) +
                                         " followers are supported, got " + std::to_string(n));
    }
    // Checked here, before the n x n topology, because it depends on the fleet size alone.
    if (m.controller.coupling == Coupling::paper &&
        n > static_cast<std::size_t>(kMaxDenseFollowers)) {
        refuse("controller.coupling", "the dense (L+R)^-1 of \"paper\" coupling is limited to " +
                                          std::to_string(kMaxDenseFollowers) + " followers, got " +
                                          std::to_string(n) + "; use \"local\"");
    }

    std::unordered_map<std::string, std::size_t> first_with_name;
    for (std::size_t i = 0; i < n; ++i) {
        const FollowerSpec& f = v.followers[i];
        const std::string path = index_path("vehicles.followers", i);
        if (f.name.empty()) refuse(path + ".name", "a follower needs a non-empty name");
        if (const auto [it, inserted] = first_with_name.emplace(f.name, i); !inserted) {
            refuse(path + ".name", "\"" + f.name + "\" is already the name of " +
                                       index_path("vehicles.followers", it->second));
        }
        for (std::size_t k = 0; k < 5; ++k) {
            require_finite(f.eta[k], index_path(path + ".eta", k));
            require_finite(f.nu[k], index_path(path + ".nu", k));
            require_finite(f.offset[k], index_path(path + ".offset", k));
        }
        if (std::abs(f.eta[3]) >= 1.4) {
            refuse(path + ".eta[3]",
                   "initial pitch must satisfy |theta| < 1.4 rad (J is singular "
                   "at pi/2), got " +
                       format_number(f.eta[3]));
        }
    }
}

void validate_leader(const LeaderSpec& l) {
    require_finite(l.radius, "leader.radius");
    require_finite(l.omega, "leader.omega");
    require_finite(l.climb, "leader.climb");
    // theta0 = -atan(c / (R w)): needs R w != 0 and the same pitch margin as the followers.
    if (l.radius * l.omega == 0) {
        refuse(l.radius == 0 ? "leader.radius" : "leader.omega",
               "the leader's pitch -atan(c / (R w)) needs R w != 0");
    }
    const double pitch = std::atan(l.climb / (l.radius * l.omega));
    if (std::abs(pitch) >= 1.4) {
        refuse("leader.climb", "the leader's pitch atan(c / (R w)) = " + format_number(pitch) +
                                   " rad is too steep; |theta| < 1.4 rad is needed");
    }
}

void validate_topology(const Mission& m) {
    const TopologySpec& t = m.topology;
    const auto& followers = m.vehicles.followers;
    const std::size_t n = followers.size();
    if (t.adjacency.size() != n) {
        refuse("topology.adjacency", "expected " + std::to_string(n) +
                                         " rows (one per follower), got " +
                                         std::to_string(t.adjacency.size()));
    }
    for (std::size_t i = 0; i < n; ++i) {
        const std::string row_path = index_path("topology.adjacency", i);
        if (t.adjacency[i].size() != n) {
            refuse(row_path, "expected " + std::to_string(n) + " entries (one per follower), got " +
                                 std::to_string(t.adjacency[i].size()));
        }
        for (std::size_t j = 0; j < n; ++j) {
            const double a = t.adjacency[i][j];
            const std::string path = index_path(row_path, j);
            if (!std::isfinite(a) || a < 0) {
                refuse(path, "a weight must be finite and non-negative, got " + format_number(a));
            }
            if (i == j && a != 0) {
                refuse(path, "a follower does not receive from itself: a_ii must be 0, got " +
                                 format_number(a));
            }
        }
    }
    if (t.leader.size() != n) {
        refuse("topology.leader", "expected " + std::to_string(n) +
                                      " entries (one per follower), got " +
                                      std::to_string(t.leader.size()));
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(t.leader[i]) || t.leader[i] < 0) {
            refuse(index_path("topology.leader", i),
                   "a weight must be finite and non-negative, got " + format_number(t.leader[i]));
        }
    }

    // Reachability from the leader (then L + R is non-singular): information flows j -> i
    // when a_ij > 0. The receiver lists are built row by row to keep the O(n^2) scan
    // cache-friendly.
    std::vector<std::vector<std::size_t>> receivers(n);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < n; ++j) {
            if (t.adjacency[i][j] > 0) receivers[j].push_back(i);
        }
    }
    std::vector<bool> reached(n, false);
    std::vector<std::size_t> frontier;
    for (std::size_t i = 0; i < n; ++i) {
        if (t.leader[i] > 0) {
            reached[i] = true;
            frontier.push_back(i);
        }
    }
    while (!frontier.empty()) {
        const std::size_t j = frontier.back();
        frontier.pop_back();
        for (const std::size_t i : receivers[j]) {
            if (!reached[i]) {
                reached[i] = true;
                frontier.push_back(i);
            }
        }
    }
    std::vector<std::string> unreachable;
    for (std::size_t i = 0; i < n; ++i) {
        if (!reached[i]) unreachable.push_back(followers[i].name);
    }
    if (!unreachable.empty()) {
        // A huge fleet would make the message unreadable; the first names locate the problem.
        constexpr std::size_t kListed = 20;
        std::string names;
        for (std::size_t k = 0; k < std::min(kListed, unreachable.size()); ++k) {
            if (k > 0) names += ", ";
            names += unreachable[k];
        }
        if (unreachable.size() > kListed) {
            names += " and " + std::to_string(unreachable.size() - kListed) + " more";
        }
        refuse("topology", unreachable.size() == 1
                               ? "follower " + names + " is not reachable from the leader"
                               : "followers " + names + " are not reachable from the leader");
    }
}

void require_probability(double p, const std::string& path) {
    if (!std::isfinite(p) || p < 0 || p > 1) {
        refuse(path, "a loss probability must be in [0, 1], got " + format_number(p));
    }
}

void validate_channel(const Mission& m) {
    const ChannelSpec& c = m.channel;
    const int n = static_cast<int>(m.vehicles.followers.size());
    validate_delay(c.delay, "channel.delay", m);
    require_probability(c.loss, "channel.loss");
    std::map<std::pair<int, int>, std::size_t> seen;
    for (std::size_t k = 0; k < c.links.size(); ++k) {
        const LinkSpec& link = c.links[k];
        const std::string path = index_path("channel.links", k);
        if (link.to < 1 || link.to > n) {
            refuse(path + ".to", "must be a follower number 1.." + std::to_string(n) + ", got " +
                                     std::to_string(link.to));
        }
        if (link.from < 0 || link.from > n) {
            refuse(path + ".from", "must be 0 (the leader) or a follower number 1.." +
                                       std::to_string(n) + ", got " + std::to_string(link.from));
        }
        const double weight = link.from == 0 ? m.topology.leader[link.to - 1]
                                             : m.topology.adjacency[link.to - 1][link.from - 1];
        if (weight <= 0) {
            const std::string sender =
                link.from == 0 ? "the leader" : "follower " + std::to_string(link.from);
            refuse(path, "no such link in the topology: follower " + std::to_string(link.to) +
                             " does not receive from " + sender);
        }
        if (const auto [it, inserted] = seen.emplace(std::pair(link.to, link.from), k); !inserted) {
            refuse(path, "duplicate override: " + index_path("channel.links", it->second) +
                             " already sets the link to " + std::to_string(link.to) + " from " +
                             std::to_string(link.from));
        }
        if (link.delay) validate_delay(*link.delay, path + ".delay", m);
        if (link.loss) require_probability(*link.loss, path + ".loss");
    }
    require_non_negative(c.measurement_noise_variance, "channel.measurement_noise_variance");
}

void validate_disturbance(const DisturbanceSpec& d) {
    for (std::size_t k = 0; k < kDofNames.size(); ++k) {
        const std::string list_path = "disturbance.dofs." + std::string(kDofNames[k]);
        double previous = -std::numeric_limits<double>::infinity();
        for (std::size_t s = 0; s < d.dofs[k].size(); ++s) {
            const DisturbanceSegment& segment = d.dofs[k][s];
            const std::string path = index_path(list_path, s);
            // +infinity is "forever" (null in JSON); NaN and -infinity mean nothing here.
            if (std::isnan(segment.until) ||
                segment.until == -std::numeric_limits<double>::infinity()) {
                refuse(path + ".until",
                       "must be a number or null (forever), got " + format_number(segment.until));
            }
            if (s > 0 && !(segment.until > previous)) {
                refuse(path + ".until", "segments must end in strictly increasing order: " +
                                            format_number(segment.until) + " does not follow " +
                                            format_number(previous));
            }
            previous = segment.until;
            compile_expression(segment.expression, path + ".expression");  // parsing is the check
        }
    }
    require_non_negative(d.noise_std, "disturbance.noise_std");
}

void validate_gains(const Mission& m) {
    const std::pair<double, const char*> positive[] = {
        {m.fxtdo.k1, "fxtdo.k1"},
        {m.fxtdo.k2, "fxtdo.k2"},
        {m.fxtdo.k3, "fxtdo.k3"},
        {m.fxtso.k4, "fxtso.k4"},
        {m.fxtso.k5, "fxtso.k5"},
        {m.fxtso.k6, "fxtso.k6"},
        {m.fxtso.k7, "fxtso.k7"},
        {m.controller.rho1, "controller.rho1"},
        {m.controller.rho2, "controller.rho2"},
        {m.controller.rho3, "controller.rho3"},
        {m.controller.rho4, "controller.rho4"},
        {m.controller.beta1, "controller.beta1"},
        {m.controller.beta2, "controller.beta2"},
        {m.controller.beta3, "controller.beta3"},
        {m.controller.beta4, "controller.beta4"},
        {m.controller.b1, "controller.b1"},
        {m.controller.b2, "controller.b2"},
        {m.controller.b3, "controller.b3"},
        {m.controller.b4, "controller.b4"},
        {m.controller.kappa1, "controller.kappa1"},
        {m.controller.kappa2, "controller.kappa2"},
        {m.controller.kappa3, "controller.kappa3"},
        {m.controller.chi, "controller.chi"},
        {m.bounds.omega, "bounds.omega"},
        {m.metrics.window_end, "metrics.window_end"},
        {m.metrics.steady_window, "metrics.steady_window"},
        {m.metrics.disturbance_tolerance, "metrics.disturbance_tolerance"},
        {m.metrics.leader_position_tolerance, "metrics.leader_position_tolerance"},
        {m.metrics.leader_velocity_tolerance, "metrics.leader_velocity_tolerance"},
        {m.metrics.formation_position_tolerance, "metrics.formation_position_tolerance"},
        {m.metrics.formation_angle_tolerance, "metrics.formation_angle_tolerance"},
    };
    for (const auto& [value, path] : positive) require_positive(value, path);

    require_non_negative(m.fxtdo.input_filter_tau, "fxtdo.input_filter_tau");
    const double alpha = m.observers.alpha;
    if (!std::isfinite(alpha) || alpha <= 0 || alpha >= 1) {
        refuse("observers.alpha", "must be in (0, 1), got " + format_number(alpha));
    }
    const double beta = m.observers.beta;
    if (!std::isfinite(beta) || beta <= 1) {
        refuse("observers.beta", "must be greater than 1, got " + format_number(beta));
    }
    if (m.controller.power_cap) require_positive(*m.controller.power_cap, "controller.power_cap");
    require_non_negative(m.controller.linear_zone, "controller.linear_zone");
    if (m.controller.accel_limit) {
        require_positive(*m.controller.accel_limit, "controller.accel_limit");
    }
    const double gamma = m.consensus.neighbour_weight;
    if (!std::isfinite(gamma) || gamma <= 0 || gamma > 1) {
        refuse("consensus.neighbour_weight", "must be in (0, 1], got " + format_number(gamma));
    }
    require_non_negative(m.trigger.kappa4, "trigger.kappa4");
    require_non_negative(m.trigger.kappa5, "trigger.kappa5");
    require_non_negative(m.trigger.static_threshold, "trigger.static_threshold");
    // Explicit Euler on a first/second-order linear observer is stable while h * bandwidth < 1.
    for (const auto& [bandwidth, path] : {std::pair{m.linear_do.bandwidth, "do.bandwidth"},
                                          std::pair{m.eso.bandwidth, "eso.bandwidth"}}) {
        require_positive(bandwidth, path);
        if (bandwidth * m.time.step >= 1.0) {
            refuse(path, "bandwidth x time.step must stay below 1 for a stable explicit step, got " +
                             format_number(bandwidth * m.time.step));
        }
    }
}

// ---- theorem conditions -------------------------------------------------------------------

bool nearly_equal(double a, double b) {
    return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)});
}

bool is_odd_integer(double x) {
    const double r = std::round(x);
    return std::isfinite(x) && r > 0 && nearly_equal(x, r) && std::fmod(r, 2.0) == 1.0;
}

// Theorem 4's ratio p4/p3 = p2/(2 p1 - p2), for the rho and the beta families alike.
void check_ratio(std::vector<std::string>& out, const char* family, double p1, double p2, double p3,
                 double p4) {
    const std::string f = family;
    const double lhs = p4 / p3;
    const double denominator = 2 * p1 - p2;
    if (denominator == 0) {
        out.push_back("Theorem 4: " + f + "2/(2 " + f + "1 - " + f + "2) is undefined because 2 " +
                      f + "1 = " + f + "2 = " + format_number(p2));
        return;
    }
    const double rhs = p2 / denominator;
    if (!nearly_equal(lhs, rhs)) {
        out.push_back("Theorem 4: " + f + "4/" + f + "3 = " + format_number(lhs) + " != " + f +
                      "2/(2 " + f + "1 - " + f + "2) = " + format_number(rhs));
    }
}

}  // namespace

Mission mission_from_json(const nlohmann::json& j) {
    Mission m;
    const Fields f(j, "",
                   {"name", "description", "seed", "time", "sampling", "vehicles", "leader",
                    "topology", "channel", "disturbance", "fxtdo", "fxtso", "observers", "do", "eso",
                    "controller", "consensus", "trigger", "bounds", "metrics"});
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
    if (const json* v = f.find("vehicles")) read_vehicles(*v, "vehicles", m.vehicles);
    if (const json* v = f.find("leader")) {
        const Fields s(*v, "leader", {"radius", "omega", "climb"});
        s.number("radius", m.leader.radius);
        s.number("omega", m.leader.omega);
        s.number("climb", m.leader.climb);
    }
    if (const json* v = f.find("topology")) read_topology(*v, "topology", m.topology);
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
            {"rho1",   "rho2", "rho3",     "rho4",      "beta1",       "beta2",      "beta3",
             "beta4",  "b1",   "b2",       "b3",        "b4",          "kappa1",     "kappa2",
             "kappa3", "chi",  "law", "coupling", "power_cap", "linear_zone", "accel_limit"});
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

void validate_mission(const Mission& m) {
    validate_time(m);
    validate_vehicles(m);
    validate_leader(m.leader);
    validate_topology(m);
    validate_channel(m);
    validate_disturbance(m.disturbance);
    validate_gains(m);
}

std::vector<std::string> theorem_warnings(const Mission& m) {
    std::vector<std::string> out;
    const ControllerSpec& c = m.controller;

    // Theorem 4 (and the sliding surface (29)): positive odd numbers with these orderings.
    const std::pair<double, const char*> powers[] = {
        {c.rho1, "rho1"},   {c.rho2, "rho2"},   {c.rho3, "rho3"},   {c.rho4, "rho4"},
        {c.beta1, "beta1"}, {c.beta2, "beta2"}, {c.beta3, "beta3"}, {c.beta4, "beta4"},
    };
    for (const auto& [value, name] : powers) {
        if (!is_odd_integer(value)) {
            out.push_back(std::string("Theorem 4: ") + name + " = " + format_number(value) +
                          " is not a positive odd integer");
        }
    }
    const auto order = [&](bool holds, const std::string& relation) {
        if (!holds) out.push_back("Theorem 4: " + relation + " is required");
    };
    order(c.rho2 < c.rho1,
          "rho2 = " + format_number(c.rho2) + " < rho1 = " + format_number(c.rho1));
    order(c.rho4 < c.rho3,
          "rho4 = " + format_number(c.rho4) + " < rho3 = " + format_number(c.rho3));
    order(c.beta2 > c.beta1,
          "beta2 = " + format_number(c.beta2) + " > beta1 = " + format_number(c.beta1));
    order(c.beta4 > c.beta3,
          "beta4 = " + format_number(c.beta4) + " > beta3 = " + format_number(c.beta3));
    check_ratio(out, "rho", c.rho1, c.rho2, c.rho3, c.rho4);
    check_ratio(out, "beta", c.beta1, c.beta2, c.beta3, c.beta4);

    // Article, after eq. (33): the trigger threshold must stay below the robust gain.
    const double threshold = m.trigger.kappa4 + m.trigger.kappa5;
    if (!(c.kappa3 > threshold)) {
        out.push_back("Theorem 3: kappa3 = " + format_number(c.kappa3) +
                      " must exceed kappa4 + kappa5 = " + format_number(threshold));
    }
    return out;
}

}  // namespace shoal
