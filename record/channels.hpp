// What a shoal recording holds, defined once: its topics, their JSON Schemas and the encoders
// and decoders of their messages (docs/recordings.md is written from this file).
//   /shoal/mission   shoal.MissionRevision    the mission at start and at every accepted change
//   /shoal/sample    shoal.Sample             every sample of every vehicle, with the state hash
//   /shoal/divergence shoal.Divergence        the divergence, if the run diverged
//   /shoal/messages  shoal.Messages           every message sent and delivered (--record-messages)
//   /shoal/log       foxglove.Log             trigger events, edits, divergence, recorder notes
//   /shoal/tf        foxglove.FrameTransforms ned, leader, each vehicle and each formation slot
//   /shoal/scene     foxglove.SceneUpdate     vehicles, slots and links in 3-D
// Message log times are nanoseconds of "session time": the simulated time plus the length of
// the segments before a reset, so that they never go back (MCAP readers play in log-time order).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "record/json_out.hpp"
#include "sim/engine/world.hpp"
#include "sim/live/run_observer.hpp"

namespace shoal::recording {

inline constexpr std::string_view kMissionTopic = "/shoal/mission";
inline constexpr std::string_view kSampleTopic = "/shoal/sample";
inline constexpr std::string_view kDivergenceTopic = "/shoal/divergence";
inline constexpr std::string_view kMessagesTopic = "/shoal/messages";
inline constexpr std::string_view kLogTopic = "/shoal/log";
inline constexpr std::string_view kTransformsTopic = "/shoal/tf";
inline constexpr std::string_view kSceneTopic = "/shoal/scene";
inline constexpr std::string_view kProfile = "";  // no ROS profile: plain JSON
inline constexpr std::string_view kFormatVersion = "1";

// One per-follower 5-vector of a sample: its JSON name, what it is, where SampleRecord keeps it.
struct SampleField {
    const char* name;
    const char* description;
    Mat5X SampleRecord::*member;
};
extern const std::array<SampleField, 11> kSampleFields;

// A channel's place in a recording: topic, schema name and JSON Schema text.
struct ChannelSpec {
    std::string_view topic;
    std::string schema_name;
    std::string schema;  // JSON Schema (draft 2020-12 keywords), as Foxglove reads it
};
// Every channel, in the order they are registered in a file; /shoal/messages only when asked.
std::vector<ChannelSpec> channel_specs(bool messages);

std::uint64_t to_log_time(double session_seconds);  // ns, rounded
std::string_view change_name(MissionChange c);
MissionChange parse_change(std::string_view name);  // throws std::invalid_argument

// ---- encoders (the recorder's writer thread) ----
void encode_mission(JsonOut& out, MissionChange change, const Mission& mission,
                    std::uint64_t revision, double t, long step);
// `step` is the world's step after the sampling step, where `hash` (state_hash) was taken.
void encode_sample(JsonOut& out, const std::vector<std::string>& names, const SampleRecord& r,
                   long step, std::uint64_t hash, RunStatus status);
void encode_divergence(JsonOut& out, const std::string& description, const Divergence& d, long step,
                       const std::vector<std::string>& names);
void encode_log(JsonOut& out, double t_session, int level, std::string_view name,
                std::string_view message);
// What the 3-D channels draw, taken from the Model (so it follows every live edit).
struct Layout {
    std::vector<std::string> names;
    Mat5X offsets;                           // formation slots relative to the leader
    std::vector<std::pair<int, int>> links;  // (from, to); from == -1: the leader
};
Layout make_layout(const Model& m);
void encode_transforms(JsonOut& out, double t_session, const Layout& layout, const SampleRecord& r);
void encode_scene_entities(JsonOut& out, double t_session,
                           const Layout& layout);  // vehicles, slots
void encode_scene_links(JsonOut& out, double t_session, const Layout& layout,
                        const SampleRecord& r);

// The log line of a sample's trigger events, "trigger event: AUV1, AUV3" (the first 20 named,
// then how many more); empty when none fired.
std::string trigger_events_line(const std::vector<std::string>& names,
                                const std::vector<char>& event);

// foxglove.Log levels.
inline constexpr int kDebug = 1, kInfo = 2, kWarning = 3, kError = 4;

// ---- decoders (replay and verify); throw std::invalid_argument naming the field ----
struct MissionRevision {
    MissionChange change = MissionChange::start;
    std::uint64_t revision = 0;
    double t = 0;
    long step = 0;  // the step the change went in before
    std::uint64_t log_time = 0;
    Mission mission;
};
MissionRevision decode_mission(std::string_view json);

struct Sample {
    long step = 0;
    std::uint64_t hash = 0;
    std::uint64_t log_time = 0;
    RunStatus status = RunStatus::running;
    SampleRecord record;
    std::vector<std::string> names;  // the followers', in the order of the record's columns
};
Sample decode_sample(std::string_view json);

std::string hash_text(std::uint64_t h);  // 16 hex digits, as recorded (JSON numbers stop at 2^53)

}  // namespace shoal::recording
