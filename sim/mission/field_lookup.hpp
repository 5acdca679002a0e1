// A plain section's field found by its JSON path ("fxtdo.k1", "time.end"): its declaration
// (name, unit, range, doc: sim/mission/mission_fields.hpp) and the member it names, so that an
// editor (the console's gains panel) lists a field by path and takes its range from the one
// declaration instead of writing it again.
#pragma once

#include <optional>
#include <string_view>
#include <type_traits>

#include "sim/mission/mission_fields.hpp"

namespace shoal {

// M is Mission or const Mission; the members are as const as M.
template <class M>
struct FieldRefOf {
    template <class T>
    using Member = std::conditional_t<std::is_const_v<M>, const T, T>;
    FieldInfo info;
    Member<double>* number = nullptr;                   // a number field
    Member<std::optional<double>>* optional = nullptr;  // a number or null
    Member<bool>* flag = nullptr;                       // a boolean
};
using FieldRef = FieldRefOf<Mission>;
using ConstFieldRef = FieldRefOf<const Mission>;

// The field at `path` in `m`'s plain sections; nullopt when no plain section declares it.
std::optional<FieldRef> find_field(Mission& m, std::string_view path);
std::optional<ConstFieldRef> find_field(const Mission& m, std::string_view path);

}  // namespace shoal
