#include "sim/mission/number_text.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <system_error>

namespace shoal {

void append_number(std::string& out, double x) {
    char buf[32];  // the longest double, -2.2250738585072014e-308, is 24 characters
    const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
    out.append(buf, ec == std::errc() ? end : buf);
}

std::string format_number(double x) {
    std::string out;
    append_number(out, x);
    return out;
}

std::string short_number_text(double x) {
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    std::ostringstream out;
    out.precision(10);
    out << x;
    return out.str();
}

}  // namespace shoal
