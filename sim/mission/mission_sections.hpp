// What the mission's JSON reader, writer and validator share across their files (internal to
// sim/; the public interface is sim/mission/mission_json.hpp).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/mission/mission.hpp"

namespace shoal {

// sim/mission/topology_json.cpp: the topology in the form it was written (docs/missions.md).
// Reading needs the followers: the matrix's shape and the generators' slots come from them.
void read_topology(const nlohmann::json& j, const std::string& path,
                   const std::vector<FollowerSpec>& followers, TopologySpec& t);
template <class Json>
Json topology_json(const Mission& m);

// sim/mission/fleet_json.cpp: vehicles.fleet read into v.fleet (the recipe) and v.followers
// (expanded, overrides applied); written back as the recipe plus the followers that differ from it.
void read_fleet(const nlohmann::json& j, const std::string& path, const LeaderSpec& leader,
                VehiclesSpec& v);
template <class Json>
Json fleet_json(const VehiclesSpec& v, const LeaderSpec& leader);

// sim/mission/leader_path_json.cpp: the leader's section with leader.path and its lists.
void read_leader(const nlohmann::json& j, const std::string& path, LeaderSpec& l);
template <class Json>
Json leader_json(const LeaderSpec& l);
// A mission file's leader.path.file, read beside the file into leader.path.samples (when the
// samples are not written inline). Only files are read so: a document from the API names none.
void read_path_samples_file(nlohmann::json& doc, const std::string& mission_file);
// Refuses, at its path under leader.path, a path that cannot be flown over `duration` s.
void validate_leader_path(const LeaderSpec& l, double duration);

// sim/mission/mission_validate.cpp: 1 to kMaxFollowers followers, refused at vehicles.followers.
void check_fleet_size(std::size_t n);
// A recipe's parameters, checked before it is expanded (a ring of 10^9 neighbours must be
// refused, not run).
void validate_generator(const LinkGeneratorSpec& g, int n);
void validate_leader_links(const LeaderLinksSpec& l);

// sim/mission/current_json.cpp: environment.current read (a grid file named relative to
// `folder`, the mission file's; empty: none may be read), written back, and validated.
void read_environment(const nlohmann::json& j, const std::string& path, const std::string& folder,
                      EnvironmentSpec& e);
template <class Json>
Json environment_json(const EnvironmentSpec& e);
void validate_current(const Mission& m);

}  // namespace shoal
