// The mission format described from its field declarations (sim/mission_fields.hpp): the field
// table of docs/missions.md (`shoal mission-docs` prints it; a CTest test compares it with the
// checked-in file) and the mission's JSON schema for the OpenAPI document.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace shoal {

// Markdown: one row per field, | key | default | unit | allowed | meaning |.
std::string mission_field_table();

// JSON Schema (draft 2020-12 subset as OpenAPI 3.1 takes it) of a mission document.
nlohmann::json mission_schema();

}  // namespace shoal
