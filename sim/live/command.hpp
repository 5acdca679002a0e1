// What a run is told to do (start, pause, step, reset, speed, a replaced or edited mission) and
// what it answers: accepted, or refused with its kind and reason. The runner names no routes and
// knows no status codes: the web layer maps each kind to its HTTP status, the console to its
// message colour.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>

#include "sim/mission/mission.hpp"

namespace shoal {

// The most integration steps one Step command takes (the simulation thread is busy meanwhile).
inline constexpr long kMaxStepsPerCommand = 10'000'000;
// Why the runner refused a command; the web layer maps each kind to its HTTP status, the
// console to its message colour. The runner names no routes and knows no status codes.
enum class RefusalKind {
    none,      // accepted
    invalid,   // a value out of range, or an edited mission that does not validate (`path` says
               // where)
    stale,     // the command named a mission revision that is gone
    conflict,  // the run's state forbids it (a step after the run finished or diverged)
    stopped,   // the runner is shutting down
    failed,    // it could not be carried out (a save that hit an I/O error)
};

// The result of a command: accepted, or refused with its kind and reason.
struct CommandResult {
    RefusalKind refusal = RefusalKind::none;
    std::string path;  // JSON path of the offending field, when any
    std::string message;
    std::uint64_t revision = 0;  // mission revision after the command
    bool ok() const { return refusal == RefusalKind::none; }
};

namespace command {
struct Start {};
struct Pause {};
struct Step {
    bool sample = false;  // false: one integration step; true: up to the next sample
    long count = 1;
};
struct Reset {};
struct Speed {
    double rtf = 1.0;  // 0: as fast as possible
};
struct ReplaceMission {  // new mission, world reset
    Mission mission;
    std::optional<std::uint64_t> if_revision =
        std::nullopt;  // refused as stale unless the revision is still this
};
struct EditMission {  // live edit: validated, applied between two steps, world kept
    Mission mission;
    std::optional<std::uint64_t> if_revision;  // refused as stale unless the revision is still this
};
}  // namespace command

using Command = std::variant<command::Start, command::Pause, command::Step, command::Reset,
                             command::Speed, command::ReplaceMission, command::EditMission>;

}  // namespace shoal
