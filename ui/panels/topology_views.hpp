// The topology panel's two views that hold any fleet: the list of links (filter, add, change a
// weight, remove; clipped and sortable) and the adjacency heat map (zoom, pan, a click toggles a
// link). Both edit through a SetLink the panel gives them, which validates and sends the edit.
#pragma once

#include <imgui.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/mission/mission.hpp"
#include "ui/console.hpp"
#include "ui/edit.hpp"
#include "ui/graph_edges.hpp"

namespace shoal {

// Sets link (to, from) to `weight` (0 removes it); from = -1 is the leader.
using SetLink = std::function<void(int to, int from, double weight)>;

// "AUV3", "3" (1-based) or, when `leader_ok`, "L"/"leader" (-1); nullopt when the text names none.
std::optional<int> find_follower(const Mission& mission, const std::string& text, bool leader_ok);
std::string sender_name(const Mission& mission, int from);

class LinkList {
  public:
    void draw(const Mission& mission, const std::vector<GraphEdge>& edges,
              const ConsoleState& state, const SetLink& set_link, float height);

  private:
    void add_row(const Mission& mission, const SetLink& set_link);
    void filter(const Mission& mission, const std::vector<GraphEdge>& edges,
                const ConsoleState& state);

    std::string add_to_, add_from_, add_error_, filter_;
    double add_weight_ = 1.0;
    bool selected_only_ = false;
    std::vector<int> shown_;  // indices into the edges, filtered and sorted
    int sort_column_ = 0;
    bool descending_ = false;
    FieldDrafts drafts_;
};

class HeatMap {
  public:
    void draw(const Mission& mission, const std::vector<GraphEdge>& edges,
              const ConsoleState& state, const SetLink& set_link, ImVec2 size);

  private:
    float cell_ = 0.0f;    // pixels per cell; 0 until fitted
    ImVec2 corner_{0, 0};  // the cell (column, row) at the map's top-left
    ImVec2 press_{0, 0};
};

}  // namespace shoal
