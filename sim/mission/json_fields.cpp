#include "sim/mission/json_fields.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include "sim/mission/limits.hpp"
#include "sim/mission/number_text.hpp"

namespace shoal {

using nlohmann::json;

[[noreturn]] void refuse(const std::string& path, const std::string& reason) {
    throw MissionError(path, reason);
}

std::string child_path(const std::string& parent, std::string_view key) {
    return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string index_path(const std::string& parent, std::size_t i) {
    return parent + "[" + std::to_string(i) + "]";
}

std::string describe(const json& v) {
    switch (v.type()) {
        case json::value_t::null:
            return "null";
        case json::value_t::boolean:
            return "a boolean";
        case json::value_t::string:
            return "a string";
        case json::value_t::number_integer:
        case json::value_t::number_unsigned:
        case json::value_t::number_float:
            return "a number";
        case json::value_t::object:
            return "an object";
        case json::value_t::array:
            return "an array";
        default:
            return "a binary value";
    }
}

double read_number(const json& v, const std::string& path) {
    if (!v.is_number()) refuse(path, "expected a number, got " + describe(v));
    const double x = v.get<double>();
    if (!std::isfinite(x)) refuse(path, "expected a finite number, got " + format_number(x));
    return x;
}

// JSON integers, and floats such as 3.0 that hold a whole number exactly.
int read_int(const json& v, const std::string& path) {
    if (!v.is_number()) refuse(path, "expected an integer, got " + describe(v));
    constexpr auto lowest = std::numeric_limits<int>::min();
    constexpr auto highest = std::numeric_limits<int>::max();
    if (v.is_number_unsigned()) {
        const auto x = v.get<std::uint64_t>();
        if (x > static_cast<std::uint64_t>(highest)) {
            refuse(path, "integer out of range, got " + std::to_string(x));
        }
        return static_cast<int>(x);
    }
    if (v.is_number_integer()) {
        const auto x = v.get<std::int64_t>();
        if (x < lowest || x > highest)
            refuse(path, "integer out of range, got " + std::to_string(x));
        return static_cast<int>(x);
    }
    const double x = v.get<double>();
    if (!std::isfinite(x) || x != std::floor(x) || x < lowest || x > highest) {
        refuse(path, "expected an integer, got " + format_number(x));
    }
    return static_cast<int>(x);
}

unsigned long long read_seed(const json& v, const std::string& path) {
    if (v.is_number_unsigned()) return v.get<std::uint64_t>();
    if (v.is_number_integer()) {
        const auto x = v.get<std::int64_t>();
        if (x < 0) refuse(path, "expected a non-negative integer, got " + std::to_string(x));
        return static_cast<unsigned long long>(x);
    }
    if (v.is_number_float()) {
        const double x = v.get<double>();
        // 2^64 is exactly representable; below it every whole double converts exactly.
        if (std::isfinite(x) && x >= 0 && x == std::floor(x) && x < 18446744073709551616.0) {
            return static_cast<unsigned long long>(x);
        }
        refuse(path, "expected a non-negative integer, got " + format_number(x));
    }
    refuse(path, "expected a non-negative integer, got " + describe(v));
}

bool read_bool(const json& v, const std::string& path) {
    if (!v.is_boolean()) refuse(path, "expected a boolean (true or false), got " + describe(v));
    return v.get<bool>();
}

std::string read_string(const json& v, const std::string& path) {
    if (!v.is_string()) refuse(path, "expected a string, got " + describe(v));
    const auto& text = v.get_ref<const std::string&>();
    if (text.size() > kMaxStringBytes)
        refuse(path, "a string is at most " + std::to_string(kMaxStringBytes) + " bytes, got " +
                         std::to_string(text.size()));
    return text;
}

const json& read_array(const json& v, const std::string& path) {
    if (!v.is_array()) refuse(path, "expected an array, got " + describe(v));
    return v;
}

namespace {
template <std::size_t N>
std::array<double, N> read_numbers(const json& v, const std::string& path) {
    const std::string expected = "expected an array of " + std::to_string(N) + " numbers, got ";
    if (!v.is_array()) refuse(path, expected + describe(v));
    if (v.size() != N) refuse(path, expected + std::to_string(v.size()) + " elements");
    std::array<double, N> out{};
    for (std::size_t k = 0; k < N; ++k) out[k] = read_number(v[k], index_path(path, k));
    return out;
}
}  // namespace

Vec5Array read_vec5(const json& v, const std::string& path) {
    return read_numbers<5>(v, path);
}

Vec3Array read_vec3(const json& v, const std::string& path) {
    return read_numbers<3>(v, path);
}

Fields::Fields(const json& j, std::string path, std::initializer_list<std::string_view> keys)
    : Fields(j, std::move(path), std::span<const std::string_view>(keys.begin(), keys.size())) {}

Fields::Fields(const json& j, std::string path, std::span<const std::string_view> keys)
    : j_(j), path_(std::move(path)) {
    if (!j_.is_object()) {
        refuse(path_.empty() ? kRootPath : path_, "expected an object, got " + describe(j_));
    }
    for (const auto& item : j_.items()) {
        bool known = false;
        for (const auto key : keys) known = known || key == item.key();
        if (!known) {
            std::string expected;
            for (const auto key : keys) {
                if (!expected.empty()) expected += ", ";
                expected += key;
            }
            refuse(child_path(path_, item.key()), "unknown key; expected one of " + expected);
        }
    }
}

void require_positive(double x, const std::string& path) {
    if (!std::isfinite(x) || x <= 0) refuse(path, "must be positive, got " + format_number(x));
}

void require_probability(double p, const std::string& path) {
    if (!std::isfinite(p) || p < 0 || p > 1) {
        refuse(path, "a loss probability must be in [0, 1], got " + format_number(p));
    }
}

}  // namespace shoal
