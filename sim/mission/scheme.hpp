// The two readings of the article (docs/scenario.md section 9). `practical` is what a Mission
// holds by default, so that a mission written from scratch converges; `literal` is sections 1-8
// as the article writes them, which diverges within its first steps. They differ in nine
// switches and nothing else.
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include "sim/mission/mission.hpp"

namespace shoal {

enum class Scheme { practical, literal };

// The nine switches by JSON path, in docs/scenario.md's order.
inline constexpr std::array<std::string_view, 9> kSchemeSwitches = {"trigger.holds",
                                                                    "controller.coupling",
                                                                    "channel.compensation",
                                                                    "controller.power_cap",
                                                                    "observers.initial_estimate",
                                                                    "fxtdo.k3",
                                                                    "consensus.neighbour_weight",
                                                                    "fxtdo.input_filter_tau",
                                                                    "sampling.average"};

// "practical" or "literal"; nullopt for any other name.
std::optional<Scheme> scheme_from_name(std::string_view name);

// Sets the nine switches to the article's values and leaves everything else as it is.
void apply_literal_scheme(Mission& m);

}  // namespace shoal
