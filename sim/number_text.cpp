#include "sim/number_text.hpp"

#include <charconv>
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

}  // namespace shoal
