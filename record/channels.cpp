#include "record/channels.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "sim/mission/mission_json.hpp"

namespace shoal::recording {

using nlohmann::json;

const std::array<SampleField, 11> kSampleFields = {{
    {"eta", "true pose [x, y, z, theta, psi] (m, rad; NED)", &SampleRecord::eta},
    {"v", "true velocity eta' in earth axes (m/s, rad/s)", &SampleRecord::v},
    {"p_hat", "FxTSO estimate of the leader's pose (eq. 12)", &SampleRecord::p_hat},
    {"v_hat", "FxTSO estimate of the leader's velocity (eq. 12)", &SampleRecord::v_hat},
    {"d", "true lumped disturbance d = p'' - U over the last step", &SampleRecord::d_true},
    {"d_hat", "FxTDO estimate of the lumped disturbance (eq. 9)", &SampleRecord::d_hat},
    // Named U_held in every recording since the first: the name stays, so old files read.
    {"U_held", "acceleration command applied over the last step (the U of d)",
     &SampleRecord::U_applied},
    {"U_event", "acceleration command at the follower's last event", &SampleRecord::U_event},
    {"e1", "position consensus error (eq. 17)", &SampleRecord::e1},
    {"e2", "velocity consensus error (eq. 17)", &SampleRecord::e2},
    {"s", "sliding surface (eq. 28)", &SampleRecord::s},
}};

namespace {

void timestamp(JsonOut& out, double t_session) {
    const std::uint64_t ns = to_log_time(t_session);
    out.begin_object().key("sec").integer(static_cast<std::int64_t>(ns / 1'000'000'000u));
    out.key("nsec").integer(static_cast<std::int64_t>(ns % 1'000'000'000u)).end_object();
}

void vec(JsonOut& out, const double* x, int n) {
    out.begin_array();
    for (int k = 0; k < n; ++k) out.number(x[k]);
    out.end_array();
}

void point(JsonOut& out, double x, double y, double z) {
    out.begin_object().key("x").fixed(x, 3).key("y").fixed(y, 3).key("z").fixed(z, 3).end_object();
}

// Roll is 0 (docs/scenario.md section 1): the body frame is yaw psi then pitch theta, in NED.
void attitude(JsonOut& out, double theta, double psi) {
    const double ct = std::cos(theta / 2), st = std::sin(theta / 2), cp = std::cos(psi / 2),
                 sp = std::sin(psi / 2);
    out.begin_object()
        .key("x")
        .fixed(-sp * st, 6)
        .key("y")
        .fixed(cp * st, 6)
        .key("z")
        .fixed(sp * ct, 6);
    out.key("w").fixed(cp * ct, 6).end_object();
}

void transform(JsonOut& out, double t_session, const char* parent, const std::string& child,
               double x, double y, double z, double theta, double psi) {
    out.begin_object().key("timestamp");
    timestamp(out, t_session);
    out.key("parent_frame_id")
        .string(parent)
        .key("child_frame_id")
        .string(child)
        .key("translation");
    point(out, x, y, z);
    out.key("rotation");
    attitude(out, theta, psi);
    out.end_object();
}

void color(JsonOut& out, double r, double g, double b, double a) {
    out.begin_object()
        .key("r")
        .fixed(r, 3)
        .key("g")
        .fixed(g, 3)
        .key("b")
        .fixed(b, 3)
        .key("a")
        .fixed(a, 3)
        .end_object();
}

void identity_pose(JsonOut& out) {
    out.begin_object().key("position");
    point(out, 0, 0, 0);
    out.key("orientation")
        .begin_object()
        .key("x")
        .integer(0)
        .key("y")
        .integer(0)
        .key("z")
        .integer(0);
    out.key("w").integer(1).end_object().end_object();
}

// A distinct hue per follower (golden-angle steps), the leader white.
void follower_color(JsonOut& out, int i, double alpha) {
    const double h = std::fmod(0.61803398875 * i, 1.0) * 6.0;
    const double x = 1.0 - std::fabs(std::fmod(h, 2.0) - 1.0);
    double r = 0, g = 0, b = 0;
    switch (static_cast<int>(h)) {
        case 0:
            r = 1, g = x;
            break;
        case 1:
            r = x, g = 1;
            break;
        case 2:
            g = 1, b = x;
            break;
        case 3:
            g = x, b = 1;
            break;
        case 4:
            r = x, b = 1;
            break;
        default:
            r = 1, b = x;
            break;
    }
    color(out, 0.3 + 0.7 * r, 0.3 + 0.7 * g, 0.3 + 0.7 * b, alpha);
}

void entity_head(JsonOut& out, double t_session, const std::string& frame, const std::string& id) {
    out.begin_object().key("timestamp");
    timestamp(out, t_session);
    out.key("frame_id").string(frame).key("id").string(id).key("frame_locked").boolean(true);
}

void vehicle_entity(JsonOut& out, double t_session, const std::string& name, int index) {
    entity_head(out, t_session, name, name);
    out.key("arrows").begin_array().begin_object().key("pose");
    identity_pose(out);
    out.key("shaft_length")
        .number(3)
        .key("shaft_diameter")
        .number(1)
        .key("head_length")
        .number(1.5);
    out.key("head_diameter").number(2).key("color");
    if (index < 0) {
        color(out, 1, 1, 1, 1);
    } else {
        follower_color(out, index, 1);
    }
    out.end_object().end_array();
    out.key("texts").begin_array().begin_object().key("pose");
    identity_pose(out);
    out.key("billboard")
        .boolean(true)
        .key("font_size")
        .number(14)
        .key("scale_invariant")
        .boolean(true);
    out.key("color");
    color(out, 1, 1, 1, 1);
    out.key("text").string(name).end_object().end_array();
    out.end_object();
}

}  // namespace

std::uint64_t to_log_time(double session_seconds) {
    return session_seconds <= 0 ? 0
                                : static_cast<std::uint64_t>(std::llround(session_seconds * 1e9));
}

std::string_view change_name(MissionChange c) {
    switch (c) {
        case MissionChange::start:
            return "start";
        case MissionChange::edit:
            return "edit";
        case MissionChange::replace:
            return "replace";
        case MissionChange::reset:
            return "reset";
    }
    return "start";
}

MissionChange parse_change(std::string_view name) {
    for (const auto c : {MissionChange::start, MissionChange::edit, MissionChange::replace,
                         MissionChange::reset}) {
        if (change_name(c) == name) return c;
    }
    throw std::invalid_argument("change: unknown mission change '" + std::string(name) + "'");
}

std::string hash_text(std::uint64_t h) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

Layout make_layout(const Model& m) {
    Layout l;
    for (const auto& f : m.mission.vehicles.followers) l.names.push_back(f.name);
    l.offsets = m.offsets;
    for (std::size_t k = 0; k < m.leader_links.size(); ++k)
        l.links.emplace_back(m.leader_links.from[k], m.leader_links.to[k]);
    for (std::size_t k = 0; k < m.state_links.size(); ++k)
        l.links.emplace_back(m.state_links.from[k], m.state_links.to[k]);
    return l;
}

void encode_mission(JsonOut& out, MissionChange change, const Mission& mission,
                    std::uint64_t revision, double t, long step) {
    out.begin_object()
        .key("change")
        .string(change_name(change))
        .key("revision")
        .integer(static_cast<std::int64_t>(revision));
    out.key("t").number(t).key("step").integer(step).key("mission").value(
        mission_to_json(mission).dump());
    out.end_object();
}

void encode_sample(JsonOut& out, const std::vector<std::string>& names, const SampleRecord& r,
                   long step, std::uint64_t hash, RunStatus status) {
    out.begin_object().key("t").number(r.t).key("step").integer(step).key("hash").string(
        hash_text(hash));
    out.key("status").string(status == RunStatus::running    ? "running"
                             : status == RunStatus::finished ? "finished"
                                                             : "diverged");
    out.key("leader").begin_object().key("p");
    vec(out, r.leader.p.data(), 5);
    out.key("v");
    vec(out, r.leader.v.data(), 5);
    out.key("U");
    vec(out, r.leader.U.data(), 5);
    out.end_object();
    out.key("followers").begin_array();
    for (std::size_t i = 0; i < names.size(); ++i) {
        out.begin_object().key("name").string(names[i]).key("event").boolean(r.event[i] != 0);
        for (const auto& f : kSampleFields) {
            out.key(f.name);
            vec(out, (r.*f.member).col(static_cast<Eigen::Index>(i)).data(), 5);
        }
        out.end_object();
    }
    out.end_array().end_object();
}

void encode_divergence(JsonOut& out, const std::string& description, const Divergence& d, long step,
                       const std::vector<std::string>& names) {
    const std::string who =
        d.vehicle >= 0 && d.vehicle < static_cast<int>(names.size()) ? names[d.vehicle] : "";
    out.begin_object()
        .key("t")
        .number(d.time)
        .key("step")
        .integer(step)
        .key("follower")
        .string(who);
    out.key("quantity")
        .string(d.quantity)
        .key("value")
        .number(d.value)
        .key("description")
        .string(description);
    out.end_object();
}

void encode_log(JsonOut& out, double t_session, int level, std::string_view name,
                std::string_view message) {
    out.begin_object().key("timestamp");
    timestamp(out, t_session);
    out.key("level").integer(level).key("message").string(message).key("name").string(name);
    out.key("file").string("").key("line").integer(0).end_object();
}

void encode_transforms(JsonOut& out, double t_session, const Layout& layout,
                       const SampleRecord& r) {
    out.begin_object().key("transforms").begin_array();
    // NED under Foxglove's z-up world: a half turn about x (north stays x, down becomes -z).
    out.begin_object().key("timestamp");
    timestamp(out, t_session);
    out.key("parent_frame_id")
        .string("world")
        .key("child_frame_id")
        .string("ned")
        .key("translation");
    point(out, 0, 0, 0);
    out.key("rotation").begin_object().key("x").integer(1).key("y").integer(0).key("z").integer(0);
    out.key("w").integer(0).end_object().end_object();
    const Vec5& p0 = r.leader.p;
    transform(out, t_session, "ned", "leader", p0[0], p0[1], p0[2], p0[3], p0[4]);
    for (std::size_t i = 0; i < layout.names.size(); ++i) {
        const auto c = static_cast<Eigen::Index>(i);
        transform(out, t_session, "ned", layout.names[i], r.eta(0, c), r.eta(1, c), r.eta(2, c),
                  r.eta(3, c), r.eta(4, c));
        const Vec5 slot = p0 + layout.offsets.col(c);
        transform(out, t_session, "ned", "slot_" + layout.names[i], slot[0], slot[1], slot[2], 0,
                  0);
    }
    out.end_array().end_object();
}

void encode_scene_entities(JsonOut& out, double t_session, const Layout& layout) {
    out.begin_object().key("deletions").begin_array().begin_object().key("timestamp");
    timestamp(out, t_session);
    out.key("type").integer(1).key("id").string("").end_object().end_array();  // a new layout: all
                                                                               // anew
    out.key("entities").begin_array();
    vehicle_entity(out, t_session, "leader", -1);
    for (std::size_t i = 0; i < layout.names.size(); ++i) {
        vehicle_entity(out, t_session, layout.names[i], static_cast<int>(i));
        const std::string slot = "slot_" + layout.names[i];
        entity_head(out, t_session, slot, slot);
        out.key("spheres").begin_array().begin_object().key("pose");
        identity_pose(out);
        out.key("size");
        point(out, 2, 2, 2);
        out.key("color");
        follower_color(out, static_cast<int>(i), 0.35);
        out.end_object().end_array().end_object();
    }
    out.end_array().end_object();
}

void encode_scene_links(JsonOut& out, double t_session, const Layout& layout,
                        const SampleRecord& r) {
    out.begin_object().key("entities").begin_array();
    out.begin_object().key("timestamp");
    timestamp(out, t_session);
    out.key("frame_id").string("ned").key("id").string("links").key("frame_locked").boolean(false);
    out.key("lines").begin_array().begin_object().key("type").integer(2).key("pose");
    identity_pose(out);
    out.key("thickness").number(2).key("scale_invariant").boolean(true).key("points").begin_array();
    auto at = [&](int v) {
        if (v < 0) return Vec5(r.leader.p);
        return Vec5(r.eta.col(v));
    };
    for (const auto& [from, to] : layout.links) {
        const Vec5 a = at(from), b = at(to);
        point(out, a[0], a[1], a[2]);
        point(out, b[0], b[1], b[2]);
    }
    out.end_array().key("color");
    color(out, 0.6, 0.7, 0.9, 0.6);
    out.end_object().end_array().end_object().end_array().end_object();
}

std::string trigger_events_line(const std::vector<std::string>& names,
                                const std::vector<char>& event) {
    std::string fired;
    int count = 0;
    for (std::size_t i = 0; i < event.size() && i < names.size(); ++i) {
        if (!event[i]) continue;
        if (++count <= 20) fired += (count > 1 ? ", " : "") + names[i];
    }
    if (count > 20) fired += " and " + std::to_string(count - 20) + " more";
    return count > 0 ? "trigger event: " + fired : "";
}

// ---- decoders ----

namespace {

double number_at(const json& j, const char* path) {
    if (j.is_null()) return std::nan("");
    if (!j.is_number()) throw std::invalid_argument(std::string(path) + ": not a number");
    return j.get<double>();
}

void read_vec5(const json& j, double* out, const std::string& path) {
    if (!j.is_array() || j.size() != 5) throw std::invalid_argument(path + ": not 5 numbers");
    for (int k = 0; k < 5; ++k) out[k] = number_at(j[k], path.c_str());
}

const json& field(const json& j, const char* name, const std::string& where) {
    const auto it = j.find(name);
    if (it == j.end()) throw std::invalid_argument(where + name + ": missing");
    return *it;
}

}  // namespace

MissionRevision decode_mission(std::string_view text) {
    const json j = json::parse(text);
    MissionRevision m;
    m.change = parse_change(field(j, "change", "").get<std::string>());
    m.revision = field(j, "revision", "").get<std::uint64_t>();
    m.t = field(j, "t", "").get<double>();
    m.step = field(j, "step", "").get<long>();
    try {
        m.mission = mission_from_json(field(j, "mission", ""));
    } catch (const MissionError& e) {
        throw std::invalid_argument(std::string("mission.") + e.what());
    }
    return m;
}

Sample decode_sample(std::string_view text) {
    const json j = json::parse(text);
    Sample s;
    SampleRecord& r = s.record;
    r.t = field(j, "t", "").get<double>();
    s.step = field(j, "step", "").get<long>();
    const std::string hash = field(j, "hash", "").get<std::string>();
    std::size_t used = 0;
    s.hash = std::stoull(hash, &used, 16);
    if (used != hash.size() || hash.size() != 16)
        throw std::invalid_argument("hash: not 16 hex digits");
    const std::string status = field(j, "status", "").get<std::string>();
    s.status = status == "running"    ? RunStatus::running
               : status == "finished" ? RunStatus::finished
                                      : RunStatus::diverged;
    const json& leader = field(j, "leader", "");
    read_vec5(field(leader, "p", "leader."), r.leader.p.data(), "leader.p");
    read_vec5(field(leader, "v", "leader."), r.leader.v.data(), "leader.v");
    read_vec5(field(leader, "U", "leader."), r.leader.U.data(), "leader.U");
    const json& followers = field(j, "followers", "");
    const auto n = static_cast<Eigen::Index>(followers.size());
    for (const auto& f : kSampleFields) (r.*f.member).resize(5, n);
    r.event.assign(static_cast<std::size_t>(n), 0);
    s.names.resize(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) {
        const json& fj = followers[static_cast<std::size_t>(i)];
        const std::string where = "followers[" + std::to_string(i) + "].";
        const json& name = field(fj, "name", where);
        if (!name.is_string()) throw std::invalid_argument(where + "name: not a string");
        s.names[static_cast<std::size_t>(i)] = name.get<std::string>();
        r.event[static_cast<std::size_t>(i)] = field(fj, "event", where).get<bool>() ? 1 : 0;
        for (const auto& f : kSampleFields)
            read_vec5(field(fj, f.name, where), (r.*f.member).col(i).data(), where + f.name);
    }
    return s;
}

}  // namespace shoal::recording
