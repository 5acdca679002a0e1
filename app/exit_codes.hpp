// The command line's exit codes (README, "Exit codes"): distinct, so that a script can tell a
// refused mission from a diverged run or a recording that replays differently.
#pragma once

namespace shoal {

inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;           // anything else: I/O, a refused file, a bad option
inline constexpr int kExitInvalidMission = 2;  // the message names the JSON path and the reason
inline constexpr int kExitDiverged = 3;        // the report names the time, vehicle and quantity
inline constexpr int kExitDiffers = 4;         // a replayed recording differs (its first sample)
inline constexpr int kExitImageDiffers = 5;    // snapshot --compare: beyond the tolerance (the
                                               // panels named, a diff image written)

// --threads, for run and serve alike.
inline constexpr const char* kThreadsHelp =
    "worker threads for the simulation's parallel stages (results do not depend on it)";

}  // namespace shoal
