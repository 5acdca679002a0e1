#include "fuzz/request_text.hpp"

#include <cctype>

namespace shoal::fuzz {

namespace {

int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

std::string percent_decode(std::string_view s, bool plus_is_space) {
    std::string out;
    for (std::size_t k = 0; k < s.size(); ++k) {
        if (s[k] == '%' && k + 2 < s.size() && hex_digit(s[k + 1]) >= 0 &&
            hex_digit(s[k + 2]) >= 0) {
            out += static_cast<char>(hex_digit(s[k + 1]) * 16 + hex_digit(s[k + 2]));
            k += 2;
        } else {
            out += plus_is_space && s[k] == '+' ? ' ' : s[k];
        }
    }
    return out;
}

std::string_view next_line(std::string_view& rest) {
    const std::size_t end = rest.find('\n');
    std::string_view line = rest.substr(0, end);
    rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line;
}

ApiRequest parse_one(std::string_view text) {
    ApiRequest r;
    const std::string_view start = next_line(text);
    const std::size_t space = start.find(' ');
    r.method = std::string(start.substr(0, space));
    const std::string_view target = space == std::string_view::npos ? "" : start.substr(space + 1);
    const std::size_t question = target.find('?');
    r.path = percent_decode(target.substr(0, question), false);
    if (question != std::string_view::npos) {
        std::string_view query = target.substr(question + 1);
        while (!query.empty()) {
            const std::size_t amp = query.find('&');
            const std::string_view pair = query.substr(0, amp);
            query = amp == std::string_view::npos ? std::string_view() : query.substr(amp + 1);
            const std::size_t eq = pair.find('=');
            r.query[percent_decode(pair.substr(0, eq), true)] =
                eq == std::string_view::npos ? "" : percent_decode(pair.substr(eq + 1), true);
        }
    }
    while (!text.empty()) {
        const std::string_view line = next_line(text);
        if (line.empty()) break;
        const std::size_t colon = line.find(':');
        std::string_view value = colon == std::string_view::npos ? "" : line.substr(colon + 1);
        while (!value.empty() && value.front() == ' ') value.remove_prefix(1);
        r.headers[std::string(line.substr(0, colon))] = std::string(value);
    }
    r.body = std::string(text);
    return r;
}

}  // namespace

std::vector<ApiRequest> parse_request_text(std::string_view data) {
    constexpr std::string_view kSeparator = "\n----\n";
    std::vector<ApiRequest> out;
    while (out.size() < kMaxRequestsPerInput) {
        const std::size_t end = data.find(kSeparator);
        out.push_back(parse_one(data.substr(0, end)));
        if (end == std::string_view::npos) break;
        data.remove_prefix(end + kSeparator.size());
    }
    return out;
}

}  // namespace shoal::fuzz
