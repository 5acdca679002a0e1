// A running world moved onto a changed mission between two steps: the one way live edits and
// timeline actions take effect, so that a session and a mission replaying it give the same bits.
#pragma once

#include <memory>

#include "sim/engine/model.hpp"
#include "sim/engine/world.hpp"
#include "sim/mission/mission.hpp"

namespace shoal {

// Moves a running world onto `m` between two steps: the model rebuilt for it, the state kept
// (rebind_world), a switched or retuned linear observer continued from the current estimate,
// and the status brought in line with the new end. Returns the new model.
std::unique_ptr<Model> rebind_to_mission(const Model& old, const Mission& m, int threads,
                                         WorldState& world);

}  // namespace shoal
