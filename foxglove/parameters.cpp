#include "foxglove/parameters.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>

#include "sim/mission/mission_fields.hpp"

namespace shoal {

namespace {

// Visits the plain number fields of one section under `prefix`: optionals (null means "none")
// and choices are not parameters.
template <class F>
struct NumberFields {
    std::string_view prefix;
    F& each;
    void field(const FieldInfo& info, double& x) {
        each(std::string(prefix) + "." + std::string(info.name), x);
    }
    template <class T>
    void field(const FieldInfo&, T&) {}
    template <class T, class Names>
    void choice(const FieldInfo&, T&, const Names&) {}
};

template <class F>
void each_parameter(Mission& m, F each) {
    NumberFields<F> controller{"controller", each};
    visit_fields(m.controller, controller);
    NumberFields<F> trigger{"trigger", each};
    visit_fields(m.trigger, trigger);
}

}  // namespace

std::vector<LiveParameter> live_parameters(const Mission& m) {
    Mission copy = m;
    std::vector<LiveParameter> out;
    each_parameter(copy, [&](const std::string& name, double& x) { out.push_back({name, x}); });
    return out;
}

std::vector<LiveParameter> live_parameters(const Mission& m,
                                           const std::vector<std::string>& names) {
    std::vector<LiveParameter> all = live_parameters(m);
    if (names.empty()) return all;
    std::erase_if(all, [&](const LiveParameter& p) {
        return std::find(names.begin(), names.end(), p.name) == names.end();
    });
    return all;
}

Mission with_parameters(Mission m, const std::vector<LiveParameter>& set) {
    for (const LiveParameter& p : set) {
        if (!std::isfinite(p.value))
            throw ParameterError(p.name, p.name + ": the value must be a finite number");
        bool found = false;
        each_parameter(m, [&](const std::string& name, double& x) {
            if (name == p.name) x = p.value, found = true;
        });
        if (!found) {
            throw ParameterError(p.name, "'" + p.name +
                                             "' is not a live parameter (the controller's gains "
                                             "and powers, the trigger's thresholds)");
        }
    }
    return m;
}

}  // namespace shoal
