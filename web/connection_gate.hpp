// Holds every connection until its whole request (head and body) has arrived, with the limits
// of web/limits.hpp, so that a slow or idle client costs a file descriptor and a few bytes but
// never a worker thread: workers only ever see complete requests. One thread
// waits on all of them with epoll; keep-alive connections come back here between requests.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace shoal {

// A connection with its first complete request buffered (and perhaps the start of the next).
struct ReadyConnection {
    int fd = -1;
    std::string buffered;
};

// Where a request head ends and how long its body is, from the bytes so far.
struct RequestExtent {
    enum class State { incomplete, complete, too_large, malformed } state = State::incomplete;
    // When too_large: the limit passed.
    enum class Over { none, request_line, header_line, head, body } over = Over::none;
    std::size_t head_end = 0;  // bytes of request line and headers, blank line included
    std::size_t end = 0;       // bytes of the whole request, when complete
    bool expects_continue = false;
};
// `max_line` bounds each line of the head (the request line and each header line, line end
// included), `max_head` the whole head, `max_body` the body.
RequestExtent request_extent(const std::string& bytes, std::size_t max_head, std::size_t max_line,
                             std::size_t max_body);

class ConnectionGate {
  public:
    // `ready` is called from the gate's thread for each complete request; it owns the fd then.
    explicit ConnectionGate(std::function<void(ReadyConnection)> ready);
    ~ConnectionGate();  // stop()
    ConnectionGate(const ConnectionGate&) = delete;
    ConnectionGate& operator=(const ConnectionGate&) = delete;

    // A new connection (`returning` false), or one back after an answer with the bytes it had
    // already sent; the gate owns the fd from here.
    void add(int fd, std::string buffered = {}, bool returning = false);
    // Closes every held connection and joins the thread; idempotent.
    void stop();
    std::size_t held() const;

  private:
    using Clock = std::chrono::steady_clock;
    struct Pending {
        std::string buffered;
        Clock::time_point since;     // arrival, or the end of the previous answer
        Clock::time_point deadline;  // head (or idle) deadline, then the body's
        bool head_seen = false;
        bool continued = false;  // 100 Continue sent
        bool draining = false;   // refused: its answer sent, what it still sends is discarded
    };
    void loop();
    void accept_inbox();
    void on_readable(int fd);
    // Closes `fd`, first sending `response` (a whole HTTP response) when not empty.
    void drop(int fd, const std::string& response = {});
    // Sends `response`, stops writing and reads (discarding) until the client closes or a short
    // while passes: closing with unread bytes would reset the connection and lose the answer.
    void linger(int fd, const std::string& response);
    void evict_oldest();
    void check(int fd, Pending& p);

    std::function<void(ReadyConnection)> ready_;
    int epoll_ = -1, wake_ = -1;
    std::map<int, Pending> pending_;  // gate thread only
    std::size_t buffered_bytes_ = 0;  // over pending_

    mutable std::mutex inbox_mutex_;
    std::vector<std::pair<int, Pending>> inbox_;
    std::size_t held_ = 0;  // pending_ plus inbox_, for held()
    bool stopping_ = false;
    std::thread thread_;
};

}  // namespace shoal
