// The workers that requests may hold for long, out of the server's pool: an event stream holds
// its worker while it is open, a console frame long poll while it waits for a frame. Both take
// a hold from the one budget, of the pool's size less limits::kWorkersKeptFromStreams, so that
// those workers stay free whatever mix of streams and long polls is open and a request that is
// answered at once (GET /state) never queues behind them.
#pragma once

#include <atomic>
#include <memory>
#include <string>

namespace shoal {

class WorkerHolds {
  public:
    // A taken hold, given back when the last copy goes (copies: httplib keeps a stream's content
    // provider in a std::function, which must be copyable).
    using Hold = std::shared_ptr<void>;

    explicit WorkerHolds(int capacity) : capacity_(capacity) {}
    WorkerHolds(const WorkerHolds&) = delete;
    WorkerHolds& operator=(const WorkerHolds&) = delete;

    // A hold, or null when `capacity` are taken. The WorkerHolds must outlive every hold.
    Hold try_take() {
        // Compare and swap, not add then undo: a refused request's passing +1 must not make a
        // request that came at the same time see the budget full when it is not.
        for (int taken = taken_.load(); taken < capacity_;) {
            if (taken_.compare_exchange_weak(taken, taken + 1)) {
                return Hold(this, [](WorkerHolds* holds) { holds->taken_.fetch_sub(1); });
            }
        }
        return nullptr;
    }
    int capacity() const { return capacity_; }
    // Why a request that would hold a worker is refused, for its 503; the caller adds what the
    // client can do.
    std::string full() const {
        return "every slot for a waiting request is taken: " + std::to_string(capacity_) +
               " of the server's workers hold event streams or frame long polls and the others "
               "are kept for requests answered at once";
    }

  private:
    const int capacity_;
    std::atomic<int> taken_{0};
};

}  // namespace shoal
