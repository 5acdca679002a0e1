// A recording read as a run to compare with (sim/report/run_overlay.hpp): every sample's history
// row, as a live runner or a replay would have kept it, under the mission revision then in
// force (so formation_error is against the offsets of its time).
#pragma once

#include <string>

#include "sim/report/run_overlay.hpp"

namespace shoal {

// Throws OverlayRefused naming the file: not readable, not MCAP, not a shoal recording, no
// samples, too large (kMaxOverlayValues).
RunOverlay read_recording_overlay(const std::string& path, std::string name);

}  // namespace shoal
