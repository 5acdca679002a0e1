#include "sim/mission/field_lookup.hpp"

namespace shoal {

namespace {

// Remembers the member whose name matches; every other field is passed over.
template <class M>
struct Finder {
    std::string_view name;
    std::optional<FieldRefOf<M>> found;
    template <class T>
    void field(const FieldInfo& info, T& member) {
        if (found || info.name != name) return;
        FieldRefOf<M> r{info};
        using Plain = std::remove_const_t<T>;
        if constexpr (std::is_same_v<Plain, double>) r.number = &member;
        if constexpr (std::is_same_v<Plain, std::optional<double>>) r.optional = &member;
        if constexpr (std::is_same_v<Plain, bool>) r.flag = &member;
        found = r;
    }
    template <class T, class E, std::size_t N>
    void choice(const FieldInfo& info, T&, const std::array<Named<E>, N>&) {
        if (!found && info.name == name) found = FieldRefOf<M>{info};
    }
};

template <class M>
std::optional<FieldRefOf<M>> find_in(M& m, std::string_view path) {
    const std::size_t dot = path.find('.');
    if (dot == std::string_view::npos) return std::nullopt;
    const std::string_view section = path.substr(0, dot);
    Finder<M> finder{path.substr(dot + 1), std::nullopt};
    visit_plain_sections(m, [&](const char* key, auto& s) {
        if (section == key) visit_fields(s, finder);
    });
    return finder.found;
}

}  // namespace

std::optional<FieldRef> find_field(Mission& m, std::string_view path) {
    return find_in(m, path);
}

std::optional<ConstFieldRef> find_field(const Mission& m, std::string_view path) {
    return find_in(m, path);
}

}  // namespace shoal
