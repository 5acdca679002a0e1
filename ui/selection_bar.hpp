// The selection's widgets, shared by the panels that draw a large fleet: a searchable, clipped
// list of every follower to pick from, "worst", "clear", and the picked names in their colours.
#pragma once

#include <string>
#include <vector>

#include "sim/live/runner.hpp"
#include "ui/selection.hpp"

namespace shoal {

// The kMaxSelected followers farthest from their slots now (|p - p0 - o|), worst first.
std::vector<int> worst_followers(const Snapshot& snapshot, int count = kMaxSelected);

class SelectionBar {
  public:
    // One line at the cursor; `id` keeps two bars apart.
    void draw(const char* id, const Snapshot& snapshot, Selection& selection);

  private:
    std::string filter_;
};

}  // namespace shoal
