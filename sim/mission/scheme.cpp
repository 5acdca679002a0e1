// The article's values of docs/scenario.md section 9's switches (its "literal" column). The
// practical column is Mission's own defaults (sim/mission/mission.hpp).
#include "sim/mission/scheme.hpp"

namespace shoal {

std::optional<Scheme> scheme_from_name(std::string_view name) {
    if (name == "practical") return Scheme::practical;
    if (name == "literal") return Scheme::literal;
    return std::nullopt;
}

void apply_literal_scheme(Mission& m) {
    m.trigger.holds = Holds::control;
    m.controller.coupling = Coupling::paper;
    m.channel.compensation = Compensation::none;
    m.controller.power_cap.reset();
    m.observers.initial_estimate = InitialEstimate::zero;
    m.fxtdo.k3 = 13.0;
    m.consensus.neighbour_weight = 1.0;
    m.fxtdo.input_filter_tau = 0.0;
    m.sampling.average = false;
}

}  // namespace shoal
