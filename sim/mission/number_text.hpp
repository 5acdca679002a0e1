// Numbers as text for messages and CSV: the shortest form that reads back to the same double
// (std::to_chars), so a refusal quotes exactly the value that was refused ("got
// 0.30000000000000004") and a CSV round-trips bit for bit. One definition for the runner, the API
// and the mission loader.
#pragma once

#include <string>

namespace shoal {

std::string format_number(double x);
// Appends format_number(x) without a temporary (the CSV writers' inner loop).
void append_number(std::string& out, double x);
// Ten significant digits and "inf" ("positive and at most 1e+06"): for the docs and the range
// descriptions, where the shortest exact form would be noise.
std::string short_number_text(double x);

}  // namespace shoal
