#include "web/event_stream.hpp"

#include <algorithm>
#include <thread>

#include "web/http_message.hpp"
#include "web/state_json.hpp"

namespace shoal {

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string trigger_text(const TriggerEvent& e, const Snapshot& s) {
    const bool known = e.follower >= 0 && static_cast<std::size_t>(e.follower) < s.names.size();
    const json data = {
        {"seq", e.seq},
        {"t", e.t},
        {"follower", e.follower + 1},
        {"name", known ? json(s.names[static_cast<std::size_t>(e.follower)]) : json(nullptr)}};
    return "id: " + std::to_string(e.seq) + "\nevent: trigger\ndata: " + dump(data) + "\n\n";
}

}  // namespace

EventStream::EventStream(const RunSource& runner, double rate_hz, std::uint64_t after_seq,
                         StateSelection selection)
    : runner_(runner),
      period_(std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(1.0 / rate_hz))),
      due_(Clock::now()),
      last_seq_(after_seq),
      selection_(std::move(selection)) {}

std::string EventStream::next(const std::atomic<bool>& stop) {
    // Short sleeps, so a stopping server never waits a whole period (10 s at 0.1 Hz) for a stream.
    constexpr auto kSlice = std::chrono::milliseconds(20);
    for (auto now = Clock::now(); now < due_; now = Clock::now()) {
        if (stop.load()) return {};
        std::this_thread::sleep_for(std::min<Clock::duration>(due_ - now, kSlice));
    }
    if (stop.load()) return {};
    // Keep the cadence; a client that fell a whole period behind restarts it rather than bursting.
    const auto now = Clock::now();
    due_ = now - due_ > period_ ? now + period_ : due_ + period_;

    const auto snapshot = runner_.snapshot();
    std::string out;
    for (const TriggerEvent& e : runner_.events_since(last_seq_)) {
        out += trigger_text(e, *snapshot);
        last_seq_ = e.seq;
    }
    out += "event: state\ndata: " + dump(state_json(*snapshot, selection_)) + "\n\n";
    return out;
}

}  // namespace shoal
