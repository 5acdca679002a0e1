// `shoal replay FILE --verify`: re-simulates a recording from its first mission, applying its
// recorded mission changes (live edits, replaced missions, resets) at their recorded steps
// through a Runner, the same code the live session ran, and compares every recorded sample with
// the re-simulated one: its state hash, and every value the sample holds (t, status, the
// leader's p, v and U, and each follower's name, event flag and 5-vectors), bit for bit as the
// file can hold them. Identical samples mean the recording reproduces bit for bit; a file whose
// values were changed after the run (its CRCs written afresh) does not verify, even where its
// hashes were left as they were.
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

// The first recorded value of a sample that is not the re-simulated one. JSON has no spelling
// for a non-finite number (the recorder writes null, read back as NaN) and reads "-0" back as 0:
// the re-simulated value is compared as the recorder would have written it.
struct ValueMismatch {
    std::size_t sample = 0;  // index in the recording
    double t = 0;            // as recorded
    long step = 0;
    // As the file spells it: "t", "status", "followers" (their number), "leader.U[0]",
    // "followers[2].eta[1]", "followers[2].name", "followers[2].event".
    std::string quantity;
    std::string vehicle;    // "leader", the follower's name (as re-simulated), or "" (t, status)
    std::string component;  // "x", "y", "z", "theta" or "psi" for a 5-vector's entry, else ""
    std::string recorded, replayed;  // the two values as text (shortest round trip)
};

struct VerifyResult {
    std::size_t samples = 0;               // compared and identical, before the first that is not
    std::size_t changes = 0;               // mission changes applied after the start
    std::optional<HashMismatch> mismatch;  // at the first sample that differs, if it does
    std::optional<ValueMismatch> value_mismatch;  // there, if a value of it does
    std::string problem;  // a change the re-simulation refused, when one was
    bool ok() const { return !mismatch && !value_mismatch && problem.empty(); }
};

// `progress(fraction)` is called now and then. Throws what Runner throws for a recorded mission
// that is no longer valid (MissionError), and what Recording throws for a sample that cannot be
// read (mcap::FormatError, std::invalid_argument).
// `as`: re-simulate this mission instead of the recording's first, applying none of the
// recorded changes: a session saved as a mission (GET /api/v1/mission/session) holds its live
// edits in its timeline, so its run must give the session's samples bit for bit.
VerifyResult verify_recording(const Recording& rec,
                              const std::function<void(double)>& progress = {},
                              const Mission* as = nullptr);

}  // namespace shoal
