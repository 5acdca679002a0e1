// The mission: every number and switch of a run, as plain data (docs/scenario.md sections 1-9).
// A Mission never changes while the world steps; edits replace it between two steps.
// Defaults are the practical scheme (docs/scenario.md section 9), so that a mission written from
// scratch converges; sim/mission/scheme.hpp holds the article's literal values of the nine
// switches, which `"scheme": "literal"` asks for (`missions/paper-literal.json`).
#pragma once

#include <algorithm>
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "control/topology_edge.hpp"

namespace shoal {

using Vec5Array = std::array<double, 5>;

// docs/scenario.md section 8: diagonal 5-DOF model (surge, sway, heave, pitch, yaw).
struct VehicleParameters {
    Vec5Array mass{215, 265, 265, 80, 80};    // m11 m22 m33 m55 m66
    Vec5Array damping{70, 100, 100, 50, 50};  // d11 d22 d33 d55 d66
    double restoring = 69.42;                 // W_GML = rho g Vol GM_L, N m
    friend bool operator==(const VehicleParameters&, const VehicleParameters&) = default;
};

struct FollowerSpec {
    std::string name;    // shown in reports, e.g. "AUV1"
    Vec5Array eta{};     // x y z theta psi
    Vec5Array nu{};      // u v w q r (body frame)
    Vec5Array offset{};  // formation offset o_i
    friend bool operator==(const FollowerSpec&, const FollowerSpec&) = default;
};

// A generated fleet (docs/missions.md): `count` followers named name_prefix1..name_prefixN on
// the slots of a formation pattern, started scattered around their slots.
enum class FormationPattern { grid, wedge, circle, line };

// The offsets o_i in the horizontal plane (z, theta, psi offsets 0). Unrotated, the pattern
// trails the leader along -x; `orientation` turns it about the z axis.
struct FormationSpec {
    FormationPattern pattern = FormationPattern::grid;
    double spacing = 10.0;                   // m between neighbouring slots
    int columns = 0;                         // grid: slots per row; 0 = ceil(sqrt(n))
    double half_angle = 0.7853981633974483;  // wedge: each arm's angle from the axis, rad
    double orientation = 0.0;                // rad, about z
    friend bool operator==(const FormationSpec&, const FormationSpec&) = default;
};

// Seeded initial-state scatter: each follower starts at start + offset + a uniform draw.
struct ScatterSpec {
    double position = 0.0;        // m: x, y, z each in [-position, position]
    double angle = 0.0;           // rad: theta, psi each in [-angle, angle]
    unsigned long long seed = 1;  // its own stream: the mission's seed does not move the fleet
    friend bool operator==(const ScatterSpec&, const ScatterSpec&) = default;
};

struct FleetSpec {
    std::string name_prefix = "AUV";
    FormationSpec formation;
    // The state the slots are laid around at t = 0; absent: the leader's planned start p_0(0)
    // with the leader's body velocity (so the fleet starts moving with it).
    std::optional<Vec5Array> start_eta;
    std::optional<Vec5Array> start_nu;
    ScatterSpec scatter;
    friend bool operator==(const FleetSpec&, const FleetSpec&) = default;
};

struct VehiclesSpec {
    std::string preset = "formation-literature";  // or "remus100"
    std::optional<VehicleParameters> parameters;  // overrides the preset when given
    double variation = 0.10;                      // delta ~ U[-variation, variation]
    std::optional<Vec5Array> thrust_limit;        // per-DOF |tau| <= tau_max; none by default
    // How the followers were written: a generated fleet (saved as the recipe plus the followers
    // that differ from it) or, when absent, the list itself.
    std::optional<FleetSpec> fleet;
    std::vector<FollowerSpec> followers;  // expanded: what every consumer reads
    friend bool operator==(const VehiclesSpec&, const VehiclesSpec&) = default;
};

// docs/missions.md, "Leader paths": what the leader flies. `spiral` is the article's
// (leader.radius, omega, climb); the others are sampled and smoothed (docs/modelling.md).
enum class PathKind { spiral, waypoints, lawnmower, expression, samples };
// After the last waypoint: stop there, close to the first, or turn around and fly them back.
enum class PathEnd { hold, loop, reverse };

struct Waypoint {
    double x = 0, y = 0, z = 0;   // m (NED: z is depth)
    std::optional<double> speed;  // of the leg that starts here; absent: the cruise speed
    friend bool operator==(const Waypoint&, const Waypoint&) = default;
};

struct PathSample {
    double t = 0, x = 0, y = 0, z = 0;  // s, m
    friend bool operator==(const PathSample&, const PathSample&) = default;
};

// Most waypoints or samples a path may hold: saved inline, they stay within a mission file.
inline constexpr int kMaxPathPoints = 10000;

struct LeaderPathSpec {
    PathKind kind = PathKind::spiral;
    std::vector<Waypoint> waypoints;  // waypoints
    double speed = 1.0;               // waypoints, lawnmower: cruise speed, m/s
    double turn_radius = 10.0;        // m: each corner an arc of it ...
    double smoothing = 0.0;           // m: > 0: ... or an arc taking this much of either leg
    PathEnd end = PathEnd::hold;
    std::array<double, 2> origin{};  // lawnmower: the first lane's start x, y, m
    double heading = 0.0;            // rad: the first lane's direction (0: +x)
    double lane_length = 200.0;      // m
    double lane_spacing = 40.0;      // m: each lane at +90 deg of the heading from the last
    int lanes = 4;
    double depth = 10.0;                    // m (z)
    std::string x = "t", y = "0", z = "0";  // expression: muparser of t, m
    std::string file;                 // samples: CSV t,x,y,z, relative to the mission's folder
    std::vector<PathSample> samples;  // samples: read from `file` or written inline
    friend bool operator==(const LeaderPathSpec&, const LeaderPathSpec&) = default;
};

// docs/scenario.md section 1: the spiral dive, the default path.
struct LeaderSpec {
    double radius = 60.0;                           // R, m
    double omega = 0.002 * 3.14159265358979323846;  // w, rad/s
    double climb = 0.03;                            // c, m/s (z grows: diving in NED)
    LeaderPathSpec path;
    friend bool operator==(const LeaderSpec&, const LeaderSpec&) = default;
};

// How a topology was written, so that saving gives it back in the same form: `dense` is the
// n x n matrix a_ij with the leader column a_i0 (the article's five followers), `sparse` an edge
// list (docs/missions.md).
enum class TopologyForm { dense, sparse };

// Generated follower links, each both ways (docs/missions.md).
enum class LinkPattern { ring, path, grid, nearest, geometric, complete };

struct LinkGeneratorSpec {
    LinkPattern pattern = LinkPattern::ring;
    int neighbours = 2;           // ring, path: k (even, k/2 each side); grid: 4 or 8; nearest: k
    int columns = 0;              // grid: followers per row; 0 = ceil(sqrt(n)), as the formation
    double radius = 0.0;          // geometric: m, between formation slots
    double probability = 1.0;     // geometric: each pair within the radius kept with it
    unsigned long long seed = 1;  // geometric
    double weight = 1.0;          // a_ij of every generated link
    friend bool operator==(const LinkGeneratorSpec&, const LinkGeneratorSpec&) = default;
};

// Leader links by rule: the `count` followers nearest the leader's slot (offset 0), or every
// `count`-th follower (1, 1 + count, 1 + 2 count, ...).
enum class LeaderRule { nearest, every };

struct LeaderLinksSpec {
    LeaderRule rule = LeaderRule::every;
    int count = 1;
    double weight = 1.0;  // a_i0
    friend bool operator==(const LeaderLinksSpec&, const LeaderLinksSpec&) = default;
};

// The communication graph, expanded: `edges` is what every consumer reads (control/
// topology_edge.hpp: 0-based, from == kLeaderSender is the leader), sorted by (to, from), with no
// duplicates, no self loops and positive weights (validate_mission checks it).
// `generator` and `leader_links` are the sparse form's recipe: edges = what they generate, then
// the written edge list applied on top (a weight sets a link, 0 removes one).
struct TopologySpec {
    std::vector<TopologyEdge> edges;
    TopologyForm form = TopologyForm::sparse;
    std::optional<LinkGeneratorSpec> generator;
    std::optional<LeaderLinksSpec> leader_links;
    friend bool operator==(const TopologySpec&, const TopologySpec&) = default;
};

struct DelaySpec {
    enum class Model { constant, expression, acoustic };
    Model model = Model::expression;
    double value = 0.0;                            // constant, s
    std::string expression = "2 + sin(0.1*pi*t)";  // muparser, of t (send time), s
    double sound_speed = 1500.0;                   // acoustic: range / c + processing
    double processing = 0.0;
    friend bool operator==(const DelaySpec&, const DelaySpec&) = default;
};

struct LinkSpec {
    int to = 0;    // receiving follower, 1-based
    int from = 0;  // sending follower, 1-based; 0 is the leader
    std::optional<DelaySpec> delay;
    std::optional<double> loss;
    friend bool operator==(const LinkSpec&, const LinkSpec&) = default;
};

enum class Compensation { none, predict };

// The acoustic modem (docs/modelling.md, "Acoustic channel"): range, packet error, message
// duration, collisions, half duplex and TDMA on top of the acoustic delay. Off: today's channel.
enum class PacketErrorModel { none, logistic, sonar };
enum class CollisionRule { none, both, weaker };

struct AcousticSpec {
    bool enabled = false;
    std::optional<double> max_range;  // m; beyond it nothing is heard; null: no limit
    PacketErrorModel packet_error = PacketErrorModel::sonar;
    double range_50 = 1000.0;  // logistic: m where half the packets are lost
    double width = 100.0;      // logistic: m
    // sonar: SL - TL(r) - NL(f) - 10 log10(B); the WHOI Micro-Modem's figures (docs/modelling.md)
    double source_level = 185.0;  // dB re 1 uPa at 1 m
    double frequency = 25.0;      // carrier, kHz (Thorp absorption, ambient noise)
    double spreading = 1.5;       // k in TL = 10 k log10(r) + alpha(f) r
    double shipping = 0.5;        // shipping activity 0..1 (ambient noise)
    double wind = 5.0;            // wind speed, m/s (ambient noise)
    double bandwidth = 5000.0;    // Hz
    double bit_rate = 5000.0;     // bit/s (coherent BPSK)
    int packet_bits = 256;        // one packet per sender per transmission
    CollisionRule collisions = CollisionRule::both;
    bool half_duplex = true;  // a vehicle cannot receive while it transmits
    int tdma_slots = 0;       // 0: every vehicle sends at the sample; else slots per frame
    double tdma_slot = 0.2;   // s
    friend bool operator==(const AcousticSpec&, const AcousticSpec&) = default;
};

struct ChannelSpec {
    DelaySpec delay;                          // every link unless a link overrides it
    double loss = 0.0;                        // probability a message is lost
    std::vector<LinkSpec> links;              // per-link overrides
    double measurement_noise_variance = 0.0;  // Gaussian, on every measured eta and eta'
    Compensation compensation = Compensation::predict;
    bool compensate_event_messages = false;  // also propagate message 3 as delta + a eps
    std::optional<double> max_age;           // older messages are not used; none: any age
    AcousticSpec acoustic;
    friend bool operator==(const ChannelSpec&, const ChannelSpec&) = default;
};

enum class DisturbanceFrame { body_acceleration, body_force, earth_acceleration };

struct DisturbanceSegment {
    double until = std::numeric_limits<double>::infinity();  // segment covers (previous, until]
    std::string expression;                                  // muparser, of t
    friend bool operator==(const DisturbanceSegment&, const DisturbanceSegment&) = default;
};

struct DisturbanceSpec {
    DisturbanceFrame frame = DisturbanceFrame::body_acceleration;
    std::array<std::vector<DisturbanceSegment>, 5> dofs;  // u v w q r; empty = 0
    double noise_std = 0.0;                               // Gaussian added per step, per DOF
    friend bool operator==(const DisturbanceSpec&, const DisturbanceSpec&) = default;
};

// The ocean current (docs/modelling.md, "Ocean current"): the water's earth-frame (NED)
// velocity, a field of time and place. The plant moves through the water at nu_r = nu - nu_c.
enum class CurrentKind { none, uniform, profile, gradient, expression, grid };

using Vec3Array = std::array<double, 3>;  // north, east, down

// One depth of a current profile: the velocity there (linear between depths, held beyond).
struct CurrentLayer {
    double depth = 0.0;    // m, z (positive down)
    Vec3Array velocity{};  // m/s
    friend bool operator==(const CurrentLayer&, const CurrentLayer&) = default;
};

// A gridded current: velocity on every (t, x, y, z) of the axes, t slowest, z fastest; a single
// t is a steady field. Read from a CSV file (`file`) or written inline.
struct CurrentGrid {
    std::vector<double> t, x, y, z;   // strictly increasing
    std::vector<Vec3Array> velocity;  // t.size() x.size() y.size() z.size() of them
    friend bool operator==(const CurrentGrid&, const CurrentGrid&) = default;
};

struct CurrentSpec {
    CurrentKind kind = CurrentKind::none;
    Vec3Array velocity{};                 // uniform; gradient: the velocity at `origin`
    Vec3Array origin{};                   // gradient: m
    Vec3Array dv_dx{}, dv_dy{}, dv_dz{};  // gradient: the velocity's change along x, y, z, 1/s
    std::vector<CurrentLayer> profile;    // profile: by increasing depth
    std::string north = "0", east = "0", down = "0";  // expression: muparser of t, x, y, z
    std::string file;                                 // grid: a CSV file beside the mission
    CurrentGrid grid;                                 // grid: the file's field (or written inline)
    // Tidal, added to any kind: amplitude sin(2 pi t / period + phase) along the heading
    // `direction` (rad from north, horizontal).
    double tidal_amplitude = 0.0;
    double tidal_period = 44714.16;  // the M2 tide, 12.42 h
    double tidal_phase = 0.0;
    double tidal_direction = 0.0;
    friend bool operator==(const CurrentSpec&, const CurrentSpec&) = default;
};

struct EnvironmentSpec {
    CurrentSpec current;
    friend bool operator==(const EnvironmentSpec&, const EnvironmentSpec&) = default;
};

struct FxtdoSpec {
    double k1 = 0.2, k2 = 0.3, k3 = 30.0;
    double input_filter_tau = 0.05;  // s; 0 = no filter (docs/scenario.md section 9)
    friend bool operator==(const FxtdoSpec&, const FxtdoSpec&) = default;
};

struct FxtsoSpec {
    double k4 = 1.0, k5 = 1.0, k6 = 1.0, k7 = 1.0;
    friend bool operator==(const FxtsoSpec&, const FxtsoSpec&) = default;
};

enum class InitialEstimate { zero, leader_plan };

// Which observer estimates the lumped disturbance d_i (docs/baselines.md).
enum class DisturbanceObserver { fxtdo, linear_do, eso };

struct ObserversSpec {
    double alpha = 0.6, beta = 1.2;  // shared by FxTDO, FxTSO and the kappa1/kappa2 terms
    InitialEstimate initial_estimate = InitialEstimate::leader_plan;
    DisturbanceObserver disturbance = DisturbanceObserver::fxtdo;
    friend bool operator==(const ObserversSpec&, const ObserversSpec&) = default;
};

// Linear disturbance observer: d^ = z + l v, z' = -l (d^ + U)  (first order, bandwidth l).
// Default bandwidths: the smallest of 1, 2, 3, 5, 10, 20 rad/s at which the practical mission
// survives its disturbances with that observer (docs/baselines.md).
struct LinearDoSpec {
    double bandwidth = 2.0;  // l, rad/s
    friend bool operator==(const LinearDoSpec&, const LinearDoSpec&) = default;
};

// Linear extended state observer with both poles at -omega_o (Gao's bandwidth tuning).
struct EsoSpec {
    double bandwidth = 5.0;  // omega_o, rad/s
    friend bool operator==(const EsoSpec&, const EsoSpec&) = default;
};

enum class Coupling { paper, local };

// `et_fxsmc`: the article's controller; `fsmc`: its finite-time counterpart (no super-linear
// terms); `fxetc`: the fixed-time law with a static trigger threshold (docs/baselines.md).
enum class ControlLaw { et_fxsmc, fsmc, fxetc };

struct ControllerSpec {
    double rho1 = 10, rho2 = 5, rho3 = 9, rho4 = 3;
    double beta1 = 5, beta2 = 7, beta3 = 3, beta4 = 7;
    double b1 = 1, b2 = 1, b3 = 0.9, b4 = 0.9;
    double kappa1 = 0.1, kappa2 = 0.1, kappa3 = 2.0, chi = 1.0;
    ControlLaw law = ControlLaw::et_fxsmc;
    Coupling coupling = Coupling::local;
    std::optional<double> power_cap = 0.1;  // X: powers > 1 continue linearly beyond |x| > X
    double linear_zone = 0.0;               // eps: powers < 1 are linear inside |x| < eps
    std::optional<double> accel_limit;      // U_max: each component of U clamped to +-U_max
    friend bool operator==(const ControllerSpec&, const ControllerSpec&) = default;
};

struct ConsensusSpec {
    double neighbour_weight = 0.5;  // gamma in e1_i = (c_i + a_i0) delta_i - gamma sum a_ij delta_j
    friend bool operator==(const ConsensusSpec&, const ConsensusSpec&) = default;
};

enum class Holds { control, broadcast };
enum class TriggerMode { event, time };  // time: every sample is an event

struct TriggerSpec {
    TriggerMode mode = TriggerMode::event;
    Holds holds = Holds::broadcast;
    double kappa4 = 0.1, kappa5 = 0.2;
    double static_threshold =
        0.2;  // fxetc: W = |U_c - U_h| - c; default kappa5, the relative part dropped
    friend bool operator==(const TriggerSpec&, const TriggerSpec&) = default;
};

struct SamplingSpec {
    double period = 0.5;  // T, s
    bool average = true;  // integrate-and-dump over (t_m - T, t_m]
    friend bool operator==(const SamplingSpec&, const SamplingSpec&) = default;
};

struct TimeSpec {
    double step = 0.01;  // h, s
    double end = 800.0;  // run length, s
    friend bool operator==(const TimeSpec&, const TimeSpec&) = default;
};

struct BoundsSpec {
    double omega = 0.5;  // Omega in Theorem 3
    friend bool operator==(const BoundsSpec&, const BoundsSpec&) = default;
};

struct MetricsSpec {
    double window_end = 400.0;     // settling window [0, window_end)
    double steady_window = 100.0;  // steady state: mean over the last this many seconds
    double disturbance_tolerance = 0.02;
    double leader_position_tolerance = 0.1;
    double leader_velocity_tolerance = 0.02;
    double formation_position_tolerance = 0.2;
    double formation_angle_tolerance = 0.02;
    friend bool operator==(const MetricsSpec&, const MetricsSpec&) = default;
};

// A planned action of the scenario timeline (docs/missions.md, "Timeline"), applied between two
// steps once the simulated time reaches `at`. Followers are 1-based, as in channel.links; a
// link's `from` 0 is the leader. Each kind reads only its own members.
enum class ActionKind {
    link_down,       // to, from
    link_up,         // to, from
    links_down,      // followers: every link into and out of each
    links_up,        // followers
    vehicle_lost,    // followers: no messages either way, thrusters off (the plant drifts)
    vehicle_rejoin,  // followers
    formation,       // offsets (one per follower) or pattern; blended over `transition`
    channel,         // patch: {"channel": ...}, the delay model or the loss
    gust,            // dof, expression (of t), duration: added to the disturbance
    gains,           // patch: gain sections (sim/mission/mission_fields.hpp)
    topology,        // patch: {"topology": ...}, the topology replaced
    edit,            // patch: any live edit, as the mission's sections it replaced, each whole
};

struct TimelineAction {
    double at = 0.0;  // s
    ActionKind action = ActionKind::edit;
    int to = 0, from = 0;
    std::vector<int> followers;
    std::vector<Vec5Array> offsets;
    std::optional<FormationSpec> pattern;
    double transition = 0.0;  // s; 0: the new offsets at once
    int dof = 0;              // 0..4: u v w q r
    std::string expression;
    double duration = 0.0;  // s
    std::string patch;      // JSON text: the mission's sections the action changes
    friend bool operator==(const TimelineAction&, const TimelineAction&) = default;
};

// What a running timeline has done that the mission's sections do not say: the links it took
// down and the followers it lost. Set by the timeline alone (sim/mission/mission_timeline.hpp);
// never read from or written to a file. The topology keeps the declared links; the model
// leaves these out (make_graph).
struct TimelineEffects {
    std::vector<TopologyEdge> links_down;  // 0-based, sorted by (to, from); weight unused
    std::vector<int> lost;                 // 0-based, sorted
    bool empty() const { return links_down.empty() && lost.empty(); }
    // Whether the model leaves the declared link `e` out.
    bool removes(const TopologyEdge& e) const {
        if (empty()) return false;
        const auto is_lost = [&](int i) { return std::binary_search(lost.begin(), lost.end(), i); };
        if (is_lost(e.to) || (e.from != kLeaderSender && is_lost(e.from))) return true;
        return std::binary_search(links_down.begin(), links_down.end(), e, edge_before);
    }
    friend bool operator==(const TimelineEffects&, const TimelineEffects&) = default;
};

// Structures compare member by member (operator==), so that round trips compare missions rather
// than their JSON text. Doubles compare by value: a NaN never equals itself, and no valid
// mission holds one.
struct Mission {
    std::string name = "mission";
    std::string description;
    unsigned long long seed = 1;
    TimeSpec time;
    SamplingSpec sampling;
    VehiclesSpec vehicles;
    LeaderSpec leader;
    TopologySpec topology;
    ChannelSpec channel;
    DisturbanceSpec disturbance;
    EnvironmentSpec environment;
    FxtdoSpec fxtdo;
    FxtsoSpec fxtso;
    ObserversSpec observers;
    LinearDoSpec linear_do;  // JSON "do"
    EsoSpec eso;
    ControllerSpec controller;
    ConsensusSpec consensus;
    TriggerSpec trigger;
    BoundsSpec bounds;
    MetricsSpec metrics;
    std::vector<TimelineAction> timeline;  // in time order (equal times: as written)
    TimelineEffects effects;
    friend bool operator==(const Mission&, const Mission&) = default;
};

// Largest fleet a mission may hold; the dense (L+R)^-1 of `paper` coupling is capped lower.
inline constexpr int kMaxFollowers = 10000;
inline constexpr std::size_t kMaxFollowerNumberDigits = 5;  // "10000", a generated name's number
inline constexpr int kMaxDenseFollowers = 2000;
// `complete` links n (n - 1) pairs: beyond this many followers use a sparse generator.
inline constexpr int kMaxCompleteFollowers = 200;
// Links of a topology (about 100 per follower of the largest fleet), and the neighbours a
// ring, path or nearest generator may give each follower.
inline constexpr int kMaxLinks = 1000000;
// Actions of a timeline: a planned action costs nothing between its time and the next.
inline constexpr std::size_t kMaxTimelineActions = 100000;
inline constexpr int kMaxGeneratedNeighbours = 100;

// The article's scenario (docs/scenario.md sections 1-8): five followers, topology A, its
// disturbances.
Mission make_paper_literal_mission();

}  // namespace shoal
