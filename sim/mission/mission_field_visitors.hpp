// What is generated from the field declarations of sim/mission/mission_fields.hpp: reading a
// section from JSON, writing it, checking its ranges, and describing it (docs table, JSON schema).
// Internal to sim/.
#pragma once

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/mission/json_fields.hpp"
#include "sim/mission/mission_fields.hpp"

namespace shoal {

// The JSON keys of a section, in declaration order.
struct KeyCollector {
    std::vector<std::string_view> keys;
    template <class T>
    void field(const FieldInfo& info, T&) {
        keys.push_back(info.name);
    }
    template <class T, class E, std::size_t N>
    void choice(const FieldInfo& info, T&, const std::array<Named<E>, N>&) {
        keys.push_back(info.name);
    }
    template <class T>
    void forever(const FieldInfo& info, T&) {
        keys.push_back(info.name);
    }
    template <class T>
    void section(const FieldInfo& info, T&) {
        keys.push_back(info.name);
    }
};

template <class S>
std::vector<std::string_view> section_keys(const S& s) {
    KeyCollector c;
    visit_fields(s, c);
    return c.keys;
}

template <class S>
void read_plain(const nlohmann::json& j, const std::string& path, S& s);

// Reads the keys present; an absent key leaves the member as it was (the defaults).
class SectionReader {
  public:
    explicit SectionReader(const Fields& f) : f_(f) {}
    void field(const FieldInfo& i, double& x) { f_.number(i.name, x); }
    void field(const FieldInfo& i, std::optional<double>& x) { f_.optional_number(i.name, x); }
    void field(const FieldInfo& i, bool& x) { f_.boolean(i.name, x); }
    void field(const FieldInfo& i, std::string& x) { f_.string(i.name, x); }
    void field(const FieldInfo& i, Vec5Array& x) { f_.vec5(i.name, x); }
    void field(const FieldInfo& i, Vec3Array& x) {
        if (const nlohmann::json* v = f_.find(i.name)) x = read_vec3(*v, f_.path(i.name));
    }
    void field(const FieldInfo& i, std::optional<Vec5Array>& x) {
        if (const nlohmann::json* v = f_.find(i.name)) {
            x = v->is_null() ? std::nullopt : std::optional(read_vec5(*v, f_.path(i.name)));
        }
    }
    void field(const FieldInfo& i, int& x) {
        if (const nlohmann::json* v = f_.find(i.name)) x = read_int(*v, f_.path(i.name));
    }
    void field(const FieldInfo& i, unsigned long long& x) {
        if (const nlohmann::json* v = f_.find(i.name)) x = read_seed(*v, f_.path(i.name));
    }
    template <class E, std::size_t N>
    void choice(const FieldInfo& i, E& x, const std::array<Named<E>, N>& names) {
        f_.choice(i.name, x, names);
    }
    void forever(const FieldInfo& i, double& x) {
        if (const nlohmann::json* v = f_.find(i.name)) {
            x = v->is_null() ? std::numeric_limits<double>::infinity()
                             : read_number(*v, f_.path(i.name));
        }
    }
    // An object is read over the section's defaults, not over the member's old value.
    template <class S>
    void section(const FieldInfo& i, std::optional<S>& x) {
        if (const nlohmann::json* v = f_.find(i.name)) {
            if (v->is_null()) {
                x.reset();
            } else {
                S s;
                read_plain(*v, f_.path(i.name), s);
                x = std::move(s);
            }
        }
    }

  private:
    const Fields& f_;
};

template <class S>
void read_section(const Fields& f, S& s) {
    SectionReader r(f);
    visit_fields(s, r);
}

// A section's object: the keys its fields declare (sim/mission/mission_fields.hpp) plus `extra`,
// the ones the caller reads itself.
template <class S>
Fields section_object(const nlohmann::json& j, const std::string& path, const S& s,
                      std::initializer_list<std::string_view> extra = {}) {
    std::vector<std::string_view> keys = section_keys(s);
    keys.insert(keys.end(), extra.begin(), extra.end());
    return Fields(j, path, keys);
}

template <class S>
void read_plain(const nlohmann::json& j, const std::string& path, S& s) {
    read_section(section_object(j, path, s), s);
}

template <class Json>
class SectionWriter {
  public:
    explicit SectionWriter(Json& j) : j_(j) {}
    template <class T>
    void field(const FieldInfo& i, const T& x) {
        j_[std::string(i.name)] = x;
    }
    template <class T>
    void field(const FieldInfo& i, const std::optional<T>& x) {
        j_[std::string(i.name)] = x ? Json(*x) : Json(nullptr);
    }
    template <class E, std::size_t N>
    void choice(const FieldInfo& i, const E& x, const std::array<Named<E>, N>& names) {
        j_[std::string(i.name)] = name_of(names, x);
    }
    void forever(const FieldInfo& i, const double& x) {
        j_[std::string(i.name)] = std::isinf(x) && x > 0 ? Json(nullptr) : Json(x);
    }
    template <class S>
    void section(const FieldInfo& i, const std::optional<S>& x) {
        Json& j = j_[std::string(i.name)];
        j = nullptr;
        if (x) {
            SectionWriter w(j);
            visit_fields(*x, w);
        }
    }

  private:
    Json& j_;
};

template <class Json, class S>
void write_section(Json& j, const S& s) {
    SectionWriter<Json> w(j);
    visit_fields(s, w);
}

// Refuses, at its path, every number outside its declared range.
class RangeChecker {
  public:
    explicit RangeChecker(std::string path) : path_(std::move(path)) {}
    void field(const FieldInfo& i, const double& x) { check(i, x, child_path(path_, i.name)); }
    void field(const FieldInfo& i, const int& x) { check(i, x, child_path(path_, i.name)); }
    void field(const FieldInfo& i, const std::optional<double>& x) {
        if (x) check(i, *x, child_path(path_, i.name));
    }
    void field(const FieldInfo& i, const Vec5Array& x) {
        for (std::size_t k = 0; k < x.size(); ++k) {
            check(i, x[k], index_path(child_path(path_, i.name), k));
        }
    }
    void field(const FieldInfo& i, const std::optional<Vec5Array>& x) {
        if (x) field(i, *x);
    }
    void field(const FieldInfo& i, const Vec3Array& x) {
        for (std::size_t k = 0; k < x.size(); ++k) {
            check(i, x[k], index_path(child_path(path_, i.name), k));
        }
    }
    void field(const FieldInfo&, const bool&) {}
    void field(const FieldInfo&, const std::string&) {}
    void field(const FieldInfo&, const unsigned long long&) {}
    template <class E, std::size_t N>
    void choice(const FieldInfo&, const E&, const std::array<Named<E>, N>&) {}

  private:
    static void check(const FieldInfo& i, double x, const std::string& path) {
        if (!std::isfinite(x)) refuse(path, "must be a finite number, got " + format_number(x));
        if (!i.range.contains(x)) {
            refuse(path,
                   "must be " + describe_range(i.range, i.unit) + ", got " + format_number(x));
        }
    }
    std::string path_;
};

template <class S>
void check_ranges(const S& s, const std::string& path) {
    RangeChecker c(path);
    visit_fields(s, c);
}

}  // namespace shoal
