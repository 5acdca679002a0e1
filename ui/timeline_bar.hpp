// The timeline bar of a recording played back (sim/live/timeline.hpp): play or pause, the speed, a
// step back or forward by one sample, and a slider over the whole recording to drag to any time,
// with the mission revisions (live edits, replaced missions, resets) marked on it. Drawn by the
// console along the bottom of its display when it has a timeline.
#pragma once

#include "sim/live/runner.hpp"
#include "sim/live/timeline.hpp"
#include "ui/commands.hpp"
#include "ui/layout.hpp"

namespace shoal {

inline constexpr float kTimelineHeight = 46.0f;

// The speeds offered, as real-time factors of the playback.
inline constexpr double kPlaybackSpeeds[] = {0.25, 0.5, 1, 2, 5, 10, 20, 50, 100};

void draw_timeline_bar(Timeline& timeline, const Snapshot& snapshot, Commands& commands,
                       const Rect& rect);

}  // namespace shoal
