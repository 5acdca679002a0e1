// The fuzz targets as plain functions of one input: each returns what went wrong ("" when the
// input was handled as it should be: accepted, or refused with a clear error). libFuzzer's entry
// points (fuzz/fuzz_*.cpp) abort on a non-empty answer, and tests/test_regressions.cpp replays
// every input kept in tests/regressions/<target>/ through the same functions, so a finding and
// its regression test run the very same code.
#pragma once

#include <string>
#include <string_view>

namespace shoal::fuzz {

// JSON text -> mission_from_json (validation) -> make_model -> 20 steps, plus the mission's
// canonical form surviving a save and a load.
std::string mission_input(std::string_view data);
// A JSON Merge Patch applied to the paper mission as the Runner applies a live edit (between
// two steps of a running world), then 20 more steps.
std::string patch_input(std::string_view data);
// One or more HTTP requests (fuzz/request_text.hpp) handed to Api::handle: no 5xx but 503,
// every JSON response parses.
std::string api_input(std::string_view data);
// A POST /api/v1/console/input body: parse_remote_input, then the accepted events fed into the
// console frame by frame, as the web console's render thread does.
std::string console_input(std::string_view data);
// Expression text (first line) compiled as a TimeExpression and evaluated at a few times.
std::string expression_input(std::string_view data);
// MCAP bytes opened as `shoal replay` opens a recording: the reader, its verify(), every message,
// the mission revisions and the first samples decoded.
std::string recording_input(std::string_view data);

}  // namespace shoal::fuzz
