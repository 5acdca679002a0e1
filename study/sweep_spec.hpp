// A sweep specification (docs/sweeps.md): a base mission, axes over mission JSON paths, a
// sampler, and the points it expands to. Each point is a JSON merge patch (RFC 7386) over the
// base; its rows in runs.csv are a pure function of (spec, point), so any split over threads,
// shards or MPI ranks gives the same bytes.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/mission/mission.hpp"

namespace shoal {

// A refused spec or point; the message names the spec key, or the axis, point and JSON path.
class SweepError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

enum class AxisKind { list, linspace, logspace, range };

struct SweepAxis {
    std::string name;  // the runs.csv column
    std::string path;  // mission JSON path ("trigger.kappa4", "vehicles.followers[0].eta[2]");
                       // empty: a parameter used by the spec's "set" templates only
    AxisKind kind = AxisKind::list;
    std::vector<nlohmann::json> values;  // the grid's values, in order
    double from = 0, to = 0;  // linspace / logspace: the interval random samplers draw from
    // An initial-state scatter axis: its values are seeds, and each point starts every follower
    // at its slot p_0(0) + o_i plus a uniform draw in [-position, position] (x, y, z) and
    // [-angle, angle] (theta, psi), drawn from that seed (docs/sweeps.md).
    bool scatter = false;
    double scatter_position = 0, scatter_angle = 0;
};

enum class SamplerKind { grid, random, latin_hypercube };

struct SweepSampler {
    SamplerKind kind = SamplerKind::grid;
    long count = 0;  // random, latin-hypercube: points drawn
    std::uint64_t seed = 1;
};

struct SweepSpec {
    std::string file;  // the spec file as given
    std::string name, description;
    nlohmann::json source;        // the spec document as read
    std::string base_file;        // the base mission's path (relative to the spec's folder)
    nlohmann::json base;          // the base mission, canonical (mission_to_json)
    std::optional<double> t_end;  // overrides time.end in every point
    std::vector<SweepAxis> axes;
    std::map<std::string, nlohmann::json> set;  // path -> fixed value or "{axis}" template string
    SweepSampler sampler;
    bool record_invalid = false;  // "invalid": "record": a refused point is a row, not a refusal
    nlohmann::json report = nlohmann::json::object();  // options for scripts/sweep_report.py
};

// A sweep has at most this many points. Every point is expanded (about 1 KB: its values and its
// merge patch) and validated before the first run, so a spec of 10^7 points would hold about
// 10 GB and validate for hours before running anything; 10^5 is about 100 MB and a minute. A
// larger study is several specs.
inline constexpr long kMaxSweepPoints = 100'000;
// Parallel runs in one process (--jobs): far more than any machine's cores, few enough threads.
inline constexpr int kMaxSweepJobs = 256;

struct SweepPoint {
    long index = 0;
    std::vector<nlohmann::json> values;  // one per axis
    nlohmann::json patch;                // merge patch over SweepSpec::base
};

// Reads and checks a spec file (axes non-empty, paths present in the base mission, sampler
// settings); throws SweepError naming the key and what is wrong.
SweepSpec load_sweep_spec(const std::string& file);
SweepSpec sweep_spec_from_json(const nlohmann::json& j, const std::string& file);

// Every point of the spec, index 0..N-1 (grid: the first axis varies slowest).
std::vector<SweepPoint> expand_points(const SweepSpec& spec);

// The point's mission document (base with the patch applied).
nlohmann::json point_mission_json(const SweepSpec& spec, const SweepPoint& point);

// Builds and validates the point's mission; throws SweepError naming the point, its axis values,
// the axis whose path holds the refused field (if any) and the JSON path with the reason.
Mission point_mission(const SweepSpec& spec, const SweepPoint& point);

// "kappa4 = 0.1, kappa5 = 0.2"
std::string describe_point(const SweepSpec& spec, const SweepPoint& point);

// A value as runs.csv and the templates write it (JSON's shortest round-trip form; strings bare).
std::string value_text(const nlohmann::json& v);

// The smallest merge patch that turns `from` into `to`.
nlohmann::json merge_patch_between(const nlohmann::json& from, const nlohmann::json& to);

}  // namespace shoal
