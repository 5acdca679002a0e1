// Requests that hold a worker for long (event streams, console frame long polls) share one
// budget (web/worker_holds.hpp), so that limits::kWorkersKeptFromStreams workers stay free and
// a plain GET /state is answered at once whatever mix of them is open. Over real HTTP, against
// a console that waits for its frames as the real one does.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "web/limits.hpp"
#include "web/server.hpp"

// After Eigen (through the headers above): httplib.h pulls in <resolv.h>, whose `_res` macro
// would rewrite Eigen's parameters of that name.
#include <httplib.h>

namespace shoal {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr int kWorkers = 16;  // ServerOptions::threads by default
constexpr int kHeldStreams = kWorkers - limits::kWorkersKeptFromStreams;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// Frame 7 is the newest and no other comes: a poll after 7 waits its whole wait_ms (or until
// release()), as the real console's does when the picture is still.
class StillConsole final : public ConsoleService {
  public:
    std::string unavailable_reason() const override { return ""; }
    std::shared_ptr<const ConsoleFrame> wait_frame(std::uint64_t after,
                                                   std::chrono::milliseconds timeout,
                                                   const std::string&) override {
        std::unique_lock<std::mutex> lock(mutex_);
        ++asked_;
        changed_.notify_all();
        if (after < frame_->seq) return frame_;
        if (timeout.count() == 0) return nullptr;
        most_waiting_ = std::max(most_waiting_, ++waiting_);
        changed_.wait_for(lock, timeout, [this] { return released_; });
        --waiting_;
        return nullptr;
    }
    std::uint64_t push_input(const json&) override { return 0; }
    json widgets() const override { return json::object(); }
    json status() const override { return {{"available", true}}; }

    // Until `n` polls have reached the console, for 10 s at most; false when they did not.
    bool wait_asked(int n) {
        std::unique_lock<std::mutex> lock(mutex_);
        return changed_.wait_for(lock, std::chrono::seconds(10), [&] { return asked_ >= n; });
    }
    // Ends every wait, now and later (so that the server can stop at once).
    void release() {
        const std::lock_guard<std::mutex> lock(mutex_);
        released_ = true;
        changed_.notify_all();
    }
    int most_waiting() const {
        const std::lock_guard<std::mutex> lock(mutex_);
        return most_waiting_;
    }

  private:
    mutable std::mutex mutex_;
    std::condition_variable changed_;
    int asked_ = 0, waiting_ = 0, most_waiting_ = 0;
    bool released_ = false;
    std::shared_ptr<const ConsoleFrame> frame_ = std::make_shared<const ConsoleFrame>(
        ConsoleFrame{7, 3, 640, 480, std::make_shared<const std::string>("\xff\xd8 jpeg", 7)});
};

class LongPolls : public ::testing::Test {
  protected:
    LongPolls()
        : runner_(load_mission_file(std::string(SHOAL_SOURCE_DIR) + "/missions/paper.json"),
                  RunnerOptions{}),
          server_(runner_, options()) {}
    ~LongPolls() override { finish(); }
    ServerOptions options() {
        ServerOptions o;
        o.port = 0;
        o.console = &console_;
        return o;
    }
    httplib::Client client() {
        httplib::Client c("127.0.0.1", server_.bound_port());
        c.set_connection_timeout(5, 0);
        c.set_read_timeout(10, 0);  // above the polls' 5 s, so a starved answer is still timed
        return c;
    }

    // Opens `count` event streams and waits until each has sent its first state.
    void open_streams(int count) {
        for (int k = 0; k < count; ++k) {
            clients_.emplace_back([this] {
                httplib::Client c = client();
                bool first = true;
                c.Get("/api/v1/events?rate=10", [&](const char*, std::size_t) {
                    if (first) ++streams_open_;
                    first = false;
                    return !done_.load();
                });
            });
        }
        const auto deadline = Clock::now() + std::chrono::seconds(10);
        while (streams_open_ < count && Clock::now() < deadline)
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        ASSERT_EQ(streams_open_.load(), count) << "streams open";
    }
    // Ends the waits and the streams, and waits for every client's answer.
    void finish() {
        console_.release();
        done_ = true;
        for (std::thread& t : clients_) t.join();
        clients_.clear();
    }
    // Sends `count` frame long polls of 5 s, each answer kept in polls_.
    void send_long_polls(int count) {
        polls_.resize(static_cast<std::size_t>(count));
        for (int k = 0; k < count; ++k) {
            clients_.emplace_back([this, k] {
                httplib::Client c = client();
                const auto r = c.Get("/api/v1/console/frame?after=7&wait_ms=5000");
                Poll& p = polls_[static_cast<std::size_t>(k)];
                p.status = r ? r->status : -1;
                if (r && r->status == 503) {
                    p.type = json::parse(r->body).at("error").at("type");
                    p.retry_after = r->get_header_value("Retry-After");
                }
            });
        }
    }
    // GET /state, answered within a second (else the test fails), timed.
    double timed_state() {
        httplib::Client c = client();
        const auto start = Clock::now();
        const auto r = c.Get("/api/v1/state");
        const double s = seconds_since(start);
        EXPECT_TRUE(r) << httplib::to_string(r.error()) << " after " << s << " s";
        if (r) {
            EXPECT_EQ(r->status, 200) << r->body;
        }
        EXPECT_LT(s, 1.0) << "GET /state waited for a worker";
        return s;
    }

    struct Poll {
        int status = 0;
        std::string type, retry_after;
    };
    StillConsole console_;  // before the server, which calls it
    Runner runner_;
    HttpServer server_;
    std::atomic<bool> done_{false};
    std::atomic<int> streams_open_{0};
    std::vector<Poll> polls_;
    std::vector<std::thread> clients_;
};

// Every hold taken by streams: the long polls do not wait (there is no newer frame, so 503
// with Retry-After), and a poll that has a newer frame to take still gets it at once.
TEST_F(LongPolls, FourteenStreamsAndTwoLongPollsLeaveAWorkerForState) {
    open_streams(kHeldStreams);
    send_long_polls(2);
    ASSERT_TRUE(console_.wait_asked(2));
    const double s = timed_state();
    std::printf("GET /state with %d event streams and 2 frame long polls: %.1f ms\n", kHeldStreams,
                s * 1e3);

    httplib::Client c = client();
    const auto start = Clock::now();
    const auto newer = c.Get("/api/v1/console/frame?after=0&wait_ms=5000");
    ASSERT_TRUE(newer);
    EXPECT_EQ(newer->status, 200) << "a newer frame is sent even with every hold taken";
    EXPECT_LT(seconds_since(start), 1.0);

    finish();
    for (const Poll& p : polls_) {
        EXPECT_EQ(p.status, 503);
        EXPECT_EQ(p.type, "too_many_long_polls");
        EXPECT_EQ(p.retry_after, "1");
    }
    EXPECT_EQ(console_.most_waiting(), 0) << "no poll waited: the streams held every slot";
}

// The polls beyond the budget answer at once; the first 14 wait, and two workers stay free.
TEST_F(LongPolls, TwentyLongPollsLeaveAWorkerForState) {
    send_long_polls(20);
    // Before the budget only 16 (the workers) could reach the console; with it, all 20 do.
    ASSERT_TRUE(console_.wait_asked(kWorkers));
    const double s = timed_state();
    std::printf("GET /state with 20 frame long polls: %.1f ms\n", s * 1e3);
    EXPECT_LE(console_.most_waiting(), kHeldStreams);

    // Every poll has had its hold or its refusal before any wait ends.
    EXPECT_TRUE(console_.wait_asked(20));
    finish();
    const auto refused = std::count_if(polls_.begin(), polls_.end(), [](const Poll& p) {
        return p.status == 503 && p.type == "too_many_long_polls";
    });
    const auto answered =
        std::count_if(polls_.begin(), polls_.end(), [](const Poll& p) { return p.status == 204; });
    EXPECT_EQ(refused, 20 - kHeldStreams);
    EXPECT_EQ(refused + answered, 20);
}

}  // namespace
}  // namespace shoal
