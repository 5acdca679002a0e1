// Server-Sent Events for GET /events: a `state` event every 1/rate seconds and, before it, one
// `trigger` event (with `id: seq`, so a reconnecting client can send Last-Event-ID) for every
// trigger event since the previous call. The transport pumps `next` until it returns empty.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

#include "sim/live/runner.hpp"
#include "web/state_json.hpp"

namespace shoal {

class EventStream {
  public:
    EventStream(const RunSource& runner, double rate_hz, std::uint64_t after_seq,
                StateSelection selection = {});
    // Waits until the next state is due and returns the text to send; empty once `stop` is set.
    std::string next(const std::atomic<bool>& stop);

  private:
    const RunSource& runner_;
    std::chrono::steady_clock::duration period_;
    std::chrono::steady_clock::time_point due_;
    std::uint64_t last_seq_;
    StateSelection selection_;
};

}  // namespace shoal
