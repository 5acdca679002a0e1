// The recording's channels as readers see them: a JSON Schema per channel (the shoal.* ones
// from the fields written by record/channels.cpp, Foxglove's well-known ones with the fields we
// fill, from github.com/foxglove/schemas), and the list of channels a recording opens.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "record/channels.hpp"

namespace shoal::recording {

using nlohmann::json;

namespace {
json vec5(const char* description) {
    return {{"type", "array"},
            {"items", {{"type", {"number", "null"}}}},
            {"minItems", 5},
            {"maxItems", 5},
            {"description", description}};
}
json number(const char* description) {
    return {{"type", "number"}, {"description", description}};
}
json integer(const char* description) {
    return {{"type", "integer"}, {"description", description}};
}
json text(const char* description) {
    return {{"type", "string"}, {"description", description}};
}
json object(const char* title, const char* description, json properties) {
    return {{"title", title},
            {"description", description},
            {"type", "object"},
            {"properties", std::move(properties)}};
}

// Foxglove's building blocks (github.com/foxglove/schemas, jsonschema/), the fields we write.
json fg_time(const char* description) {
    return {{"type", "object"},
            {"title", "time"},
            {"description", description},
            {"properties",
             {{"sec", {{"type", "integer"}, {"minimum", 0}}},
              {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}}};
}
json fg_vector3(const char* description) {
    return object("foxglove.Vector3", description,
                  {{"x", number("x")}, {"y", number("y")}, {"z", number("z")}});
}
json fg_quaternion(const char* description) {
    return object("foxglove.Quaternion", description,
                  {{"x", number("x")}, {"y", number("y")}, {"z", number("z")}, {"w", number("w")}});
}
json fg_pose(const char* description) {
    return object(
        "foxglove.Pose", description,
        {{"position", fg_vector3("position")}, {"orientation", fg_quaternion("orientation")}});
}
json fg_color(const char* description) {
    return object("foxglove.Color", description,
                  {{"r", number("red, 0-1")},
                   {"g", number("green, 0-1")},
                   {"b", number("blue, 0-1")},
                   {"a", number("alpha, 0-1")}});
}
json fg_array(json items, const char* description) {
    return {{"type", "array"}, {"items", std::move(items)}, {"description", description}};
}

std::string sample_schema() {
    json follower = {
        {"name", text("follower name")},
        {"event", {{"type", "boolean"}, {"description", "its trigger fired at this sample"}}}};
    for (const auto& f : kSampleFields) follower[f.name] = vec5(f.description);
    json s = object(
        "shoal.Sample",
        "One sample of every vehicle (docs/scenario.md section 6), before its control update",
        {{"t", number("simulated time of the sample, s")},
         {"step",
          integer("integration steps taken after this sample's step; where hash was taken")},
         {"hash", text("state_hash of the whole world after this step, 16 hex digits")},
         {"status", text("running, finished or diverged")},
         {"leader", object("shoal.Leader", "the leader's reference",
                           {{"p", vec5("pose p0")},
                            {"v", vec5("velocity p0'")},
                            {"U", vec5("acceleration p0''")}})},
         {"followers",
          fg_array(object("shoal.FollowerSample", "one follower", follower), "in mission order")}});
    return s.dump();
}

std::string mission_schema() {
    return object("shoal.MissionRevision", "The mission the world runs under from this step on",
                  {{"change",
                    {{"type", "string"},
                     {"enum", {"start", "edit", "replace", "reset"}},
                     {"description",
                      "start; edit (live, world kept); replace or reset (world starts over)"}}},
                   {"revision", integer("mission revision from now on")},
                   {"t", number("simulated time at which it took effect, s")},
                   {"step", integer("the integration step it went in before")},
                   {"mission",
                    {{"type", "object"},
                     {"description", "the whole mission, as a mission file (docs/missions.md)"}}}})
        .dump();
}

std::string divergence_schema() {
    return object("shoal.Divergence", "Why the run stopped",
                  {{"t", number("simulated time, s")},
                   {"step", integer("integration step")},
                   {"follower", text("the vehicle")},
                   {"quantity", text("e.g. theta, U, p_hat")},
                   {"value", {{"type", {"number", "null"}}, {"description", "its value"}}},
                   {"description", text("as the report says it")}})
        .dump();
}

std::string messages_schema() {
    json entry = object(
        "shoal.LinkMessage", "one message on one link",
        {{"kind",
          {{"type", "string"},
           {"enum", {"leader", "state", "event"}},
           {"description",
            "1: leader (p0, v0); 2: estimates (p_hat, v_hat); 3: event (delta, eps, g)"}}},
         {"from", text("sender (leader or follower name)")},
         {"to", text("receiver")},
         {"t_send", number("send time, s")},
         {"t_stamp", number("time its content refers to, s")},
         {"arrival_step", integer("integration step at which it arrives")},
         {"payload", fg_array({{"type", {"number", "null"}}}, "10 or 15 numbers, as sent")}});
    return object("shoal.Messages", "Messages sent and delivered during one integration step",
                  {{"t", number("simulated time at the start of the step, s")},
                   {"step", integer("integration step")},
                   {"sent", fg_array(entry, "messages that left")},
                   {"delivered", fg_array(entry, "messages that became their receiver's newest")}})
        .dump();
}

std::string log_schema() {
    json levels = json::array();
    const char* names[] = {"UNKNOWN", "DEBUG", "INFO", "WARNING", "ERROR", "FATAL"};
    for (int k = 0; k < 6; ++k) levels.push_back({{"title", names[k]}, {"const", k}});
    return object(
               "foxglove.Log", "A log message",
               {{"timestamp", fg_time("Timestamp of log message")},
                {"level",
                 {{"title", "foxglove.LogLevel"}, {"description", "Log level"}, {"oneOf", levels}}},
                {"message", text("Log message")},
                {"name", text("Process or node name")},
                {"file", text("Filename")},
                {"line",
                 {{"type", "integer"},
                  {"minimum", 0},
                  {"description", "Line number in the file"}}}})
        .dump();
}

std::string transforms_schema() {
    json tf =
        object("foxglove.FrameTransform", "A transform between two reference frames in 3D space",
               {{"timestamp", fg_time("Timestamp of transform")},
                {"parent_frame_id", text("Name of the parent frame")},
                {"child_frame_id", text("Name of the child frame")},
                {"translation", fg_vector3("Translation component of the transform")},
                {"rotation", fg_quaternion("Rotation component of the transform")}});
    return object("foxglove.FrameTransforms", "An array of FrameTransform messages",
                  {{"transforms", fg_array(tf, "Array of transforms")}})
        .dump();
}

std::string scene_schema() {
    json arrow = object("foxglove.ArrowPrimitive", "A primitive representing an arrow",
                        {{"pose", fg_pose("tail and direction")},
                         {"shaft_length", number("Length of the arrow shaft")},
                         {"shaft_diameter", number("Diameter of the arrow shaft")},
                         {"head_length", number("Length of the arrow head")},
                         {"head_diameter", number("Diameter of the arrow head")},
                         {"color", fg_color("Color")}});
    json sphere =
        object("foxglove.SpherePrimitive", "A primitive representing a sphere or ellipsoid",
               {{"pose", fg_pose("centre")},
                {"size", fg_vector3("diameters")},
                {"color", fg_color("Color")}});
    json line = object(
        "foxglove.LinePrimitive", "A primitive representing a series of points connected by lines",
        {{"type",
          {{"title", "foxglove.LineType"},
           {"oneOf",
            {{{"title", "LINE_STRIP"}, {"const", 0}},
             {{"title", "LINE_LOOP"}, {"const", 1}},
             {{"title", "LINE_LIST"}, {"const", 2}}}}}},
         {"pose", fg_pose("origin of the points")},
         {"thickness", number("Line thickness")},
         {"scale_invariant", {{"type", "boolean"}, {"description", "thickness in pixels"}}},
         {"points", fg_array(object("foxglove.Point3", "A point",
                                    {{"x", number("x")}, {"y", number("y")}, {"z", number("z")}}),
                             "Points")},
         {"color", fg_color("Solid color")}});
    json label =
        object("foxglove.TextPrimitive", "A primitive representing a text label",
               {{"pose", fg_pose("where")},
                {"billboard", {{"type", "boolean"}, {"description", "face the camera"}}},
                {"font_size", number("Font size")},
                {"scale_invariant", {{"type", "boolean"}, {"description", "font size in pixels"}}},
                {"color", fg_color("Color")},
                {"text", text("Text")}});
    json entity = object(
        "foxglove.SceneEntity", "A visual element in a 3D scene",
        {{"timestamp", fg_time("Timestamp of the entity")},
         {"frame_id", text("Frame of reference")},
         {"id", text("Identifier for the entity")},
         {"lifetime",
          {{"type", "object"},
           {"title", "duration"},
           {"properties", {{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}}}}}}},
         {"frame_locked", {{"type", "boolean"}, {"description", "follow its frame"}}},
         {"arrows", fg_array(arrow, "Arrow primitives")},
         {"spheres", fg_array(sphere, "Sphere primitives")},
         {"lines", fg_array(line, "Line primitives")},
         {"texts", fg_array(label, "Text primitives")}});
    return object("foxglove.SceneUpdate", "An update to the entities displayed in a 3D scene",
                  {{"deletions", fg_array(object("foxglove.SceneEntityDeletion", "remove entities",
                                                 {{"timestamp", fg_time("Timestamp")},
                                                  {"type",
                                                   {{"oneOf",
                                                     {{{"title", "MATCHING_ID"}, {"const", 0}},
                                                      {{"title", "ALL"}, {"const", 1}}}}}},
                                                  {"id", text("id")}}),
                                          "Scene entities to delete")},
                   {"entities", fg_array(entity, "Scene entities to add or replace")}})
        .dump();
}

}  // namespace

std::vector<ChannelSpec> channel_specs(bool messages) {
    std::vector<ChannelSpec> v = {
        {kMissionTopic, "shoal.MissionRevision", mission_schema()},
        {kSampleTopic, "shoal.Sample", sample_schema()},
        {kDivergenceTopic, "shoal.Divergence", divergence_schema()},
        {kLogTopic, "foxglove.Log", log_schema()},
        {kTransformsTopic, "foxglove.FrameTransforms", transforms_schema()},
        {kSceneTopic, "foxglove.SceneUpdate", scene_schema()},
    };
    if (messages) v.push_back({kMessagesTopic, "shoal.Messages", messages_schema()});
    return v;
}

}  // namespace shoal::recording
