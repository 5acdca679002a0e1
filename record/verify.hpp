// `shoal replay FILE --verify`: re-simulates a recording from its first mission, applying its
// recorded mission changes (live edits, replaced missions, resets) at their recorded steps
// through a Runner, the same code the live session ran, and compares the state hash at every
// recorded sample. Identical hashes mean the recording reproduces bit for bit.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "record/recording.hpp"
#include "sim/live/runner.hpp"

namespace shoal {

struct HashMismatch {
    std::size_t sample = 0;  // index in the recording
    double t = 0;
    long step = 0;
    std::uint64_t recorded = 0;
    std::optional<std::uint64_t> replayed;  // none: the re-simulation never reached that sample
};

struct VerifyResult {
    std::size_t samples = 0;  // compared
    std::size_t changes = 0;  // mission changes applied after the start
    std::optional<HashMismatch> mismatch;
    std::string problem;  // a change the re-simulation refused, when one was
    bool ok() const { return !mismatch && problem.empty(); }
};

// `progress(fraction)` is called now and then. Throws what Runner throws for a recorded mission
// that is no longer valid (MissionError).
VerifyResult verify_recording(const Recording& rec,
                              const std::function<void(double)>& progress = {});

}  // namespace shoal
