// The strict JSON vocabulary of mission files: paths, refusals, typed reads and range checks,
// shared by the reader, the writer and the validator (sim/mission/mission_read.cpp,
// mission_write.cpp, mission_validate.cpp). Internal to sim/.
#pragma once

#include <array>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sim/mission/mission_json.hpp"
#include "sim/mission/mission_names.hpp"
#include "sim/mission/number_text.hpp"  // format_number, for messages

namespace shoal {

// The path given to errors about the document as a whole (not one of its keys).
inline constexpr const char* kRootPath = "(file)";

[[noreturn]] void refuse(const std::string& path, const std::string& reason);
std::string child_path(const std::string& parent, std::string_view key);
std::string index_path(const std::string& parent, std::size_t i);
std::string describe(const nlohmann::json& v);  // "a number", "an object", ...

// Typed reads: each refuses at `path` what is not of its type.
double read_number(const nlohmann::json& v, const std::string& path);  // finite
int read_int(const nlohmann::json& v, const std::string& path);
unsigned long long read_seed(const nlohmann::json& v, const std::string& path);
bool read_bool(const nlohmann::json& v, const std::string& path);
std::string read_string(const nlohmann::json& v, const std::string& path);
const nlohmann::json& read_array(const nlohmann::json& v, const std::string& path);
Vec5Array read_vec5(const nlohmann::json& v, const std::string& path);
Vec3Array read_vec3(const nlohmann::json& v, const std::string& path);

template <class E, std::size_t N>
E read_choice(const nlohmann::json& v, const std::string& path,
              const std::array<Named<E>, N>& table) {
    std::array<std::string_view, N> names;
    for (std::size_t i = 0; i < N; ++i) names[i] = table[i].name;
    if (!v.is_string()) {
        refuse(path, "expected one of " + quoted_list(names) + ", got " + describe(v));
    }
    const auto text = v.get<std::string>();
    for (const auto& entry : table) {
        if (entry.name == text) return entry.value;
    }
    refuse(path, "expected one of " + quoted_list(names) + ", got \"" + text + "\"");
}

// One JSON object of the mission: refuses keys it does not know and reads those present,
// leaving the target untouched when a key is absent (the Mission defaults then hold).
class Fields {
  public:
    Fields(const nlohmann::json& j, std::string path, std::initializer_list<std::string_view> keys);
    Fields(const nlohmann::json& j, std::string path, std::span<const std::string_view> keys);

    const nlohmann::json* find(std::string_view key) const {
        const auto it = j_.find(key);
        return it == j_.end() ? nullptr : &*it;
    }
    std::string path(std::string_view key) const { return child_path(path_, key); }

    void number(std::string_view key, double& out) const {
        if (const nlohmann::json* v = find(key)) out = read_number(*v, path(key));
    }
    void optional_number(std::string_view key, std::optional<double>& out) const {
        if (const nlohmann::json* v = find(key)) {
            out = v->is_null() ? std::nullopt : std::optional(read_number(*v, path(key)));
        }
    }
    void boolean(std::string_view key, bool& out) const {
        if (const nlohmann::json* v = find(key)) out = read_bool(*v, path(key));
    }
    void string(std::string_view key, std::string& out) const {
        if (const nlohmann::json* v = find(key)) out = read_string(*v, path(key));
    }
    void vec5(std::string_view key, Vec5Array& out) const {
        if (const nlohmann::json* v = find(key)) out = read_vec5(*v, path(key));
    }
    template <class E, std::size_t N>
    void choice(std::string_view key, E& out, const std::array<Named<E>, N>& table) const {
        if (const nlohmann::json* v = find(key)) out = read_choice(*v, path(key), table);
    }

  private:
    const nlohmann::json& j_;
    std::string path_;
};

// Range checks of values already read.
void require_positive(double x, const std::string& path);
void require_probability(double p, const std::string& path);

}  // namespace shoal
