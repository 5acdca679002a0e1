// A run that can be moved through in time: a recording played back (record/playback.hpp). The
// console draws a timeline bar for one (ui/timeline_bar.hpp); play, pause, speed and a step
// forward go as the usual commands (command::Start, Pause, Speed, Step), and what commands
// cannot say (a jump to any time, a step back) goes here.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace shoal {

// A mission revision recorded in the file, where it took effect.
struct TimelineMark {
    double t = 0;  // session time, s
    std::uint64_t revision = 0;
    std::string label;  // "revision 2: edit at t = 31.9 s"
};

class Timeline {
  public:
    virtual ~Timeline() = default;
    // Session times, s (the simulated time plus every segment before a reset or a replaced
    // mission).
    virtual double start() const = 0;
    virtual double end() const = 0;
    virtual double cursor() const = 0;  // of the sample shown
    virtual std::size_t samples() const = 0;
    virtual std::size_t cursor_sample() const = 0;  // index of the sample shown
    // Shows the last sample at or before `session_seconds` (the first when before it).
    virtual void seek(double session_seconds) = 0;
    // Moves the cursor by `count` samples (negative: back), clamped to the recording.
    virtual void step(long count) = 0;
    virtual std::vector<TimelineMark> marks() const = 0;
};

}  // namespace shoal
