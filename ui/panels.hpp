// The console's panels, one source file each under ui/panels/ (Tracy's one-file-per-panel View).
#pragma once

#include <memory>

#include "ui/console.hpp"

namespace shoal {

std::unique_ptr<Panel> make_mission_panel();       // ui/panels/mission.cpp
std::unique_ptr<Panel> make_formation_panel();     // ui/panels/formation.cpp
std::unique_ptr<Panel> make_topology_panel();      // ui/panels/topology.cpp
std::unique_ptr<Panel> make_offsets_panel();       // ui/panels/offsets.cpp
std::unique_ptr<Panel> make_delays_panel();        // ui/panels/delays.cpp
std::unique_ptr<Panel> make_disturbances_panel();  // ui/panels/disturbances.cpp
std::unique_ptr<Panel> make_gains_panel();         // ui/panels/gains.cpp
std::unique_ptr<Panel> make_plots_panel();         // ui/panels/plots.cpp
std::unique_ptr<Panel> make_metrics_panel();       // ui/panels/metrics.cpp
std::unique_ptr<Panel> make_view3d_panel();        // ui/panels/view3d.cpp

}  // namespace shoal
