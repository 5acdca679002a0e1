// WIDTHxHEIGHT options of the console commands (--size of snapshot, console and serve).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

namespace shoal {

struct Size {
    int width = 1600, height = 900;
};

// Refuses text that is not WIDTHxHEIGHT within [min, max], naming the range and what was given.
inline CLI::Validator size_validator(Size min, Size max) {
    return CLI::Validator(
        [min, max](const std::string& text) {
            int w = 0, h = 0;
            char tail = 0;
            const bool ok = std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &tail) == 2 &&
                            w >= min.width && h >= min.height && w <= max.width && h <= max.height;
            return ok ? std::string()
                      : "must be WIDTHxHEIGHT between " + std::to_string(min.width) + "x" +
                            std::to_string(min.height) + " and " + std::to_string(max.width) + "x" +
                            std::to_string(max.height) + ", got " + text;
        },
        "WxH");
}

// Text that size_validator accepted.
inline Size parse_size(const std::string& text) {
    Size s;
    std::sscanf(text.c_str(), "%dx%d", &s.width, &s.height);
    return s;
}

}  // namespace shoal
