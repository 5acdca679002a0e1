#include "web/connection_gate.hpp"

#include <fcntl.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <optional>
#include <stdexcept>

#include "web/http_message.hpp"
#include "web/limits.hpp"

namespace shoal {

namespace {

using State = RequestExtent::State;

// How long a refused connection is read (and ignored) before it is closed.
constexpr auto kLinger = std::chrono::seconds(2);

// The end of the blank line that closes a head (CRLF CRLF, or bare LF LF as httplib also
// reads), or npos.
std::size_t head_end(const std::string& b) {
    const std::size_t crlf = b.find("\r\n\r\n"), lf = b.find("\n\n");
    if (crlf == std::string::npos && lf == std::string::npos) return std::string::npos;
    if (lf == std::string::npos || (crlf != std::string::npos && crlf < lf)) return crlf + 4;
    return lf + 2;
}

// Where a chunked body starting at `at` ends (after its last chunk and trailers).
RequestExtent chunked_extent(const std::string& b, RequestExtent e, std::size_t max_body) {
    std::size_t at = e.head_end, data = 0;
    for (;;) {
        const std::size_t eol = b.find("\r\n", at);
        if (eol == std::string::npos) {
            e.state = b.size() - at > 1024 ? State::malformed : State::incomplete;
            return e;
        }
        std::string_view line(b.data() + at, eol - at);
        line = line.substr(0, line.find(';'));  // chunk extensions
        std::size_t size = 0;
        const auto [end, ec] = std::from_chars(line.data(), line.data() + line.size(), size, 16);
        if (ec != std::errc() || end != line.data() + line.size() || line.empty()) {
            e.state = State::malformed;
            return e;
        }
        if (size > max_body || (data += size) > max_body) {
            e.state = State::too_large;
            e.over = RequestExtent::Over::body;
            return e;
        }
        at = eol + 2;
        if (size == 0) {  // trailers, then a blank line
            const std::size_t blank = b.compare(at, 2, "\r\n") == 0 ? at : b.find("\r\n\r\n", at);
            if (blank == std::string::npos) return e;
            e.end = blank + (blank == at ? 2 : 4);
            e.state = State::complete;
            return e;
        }
        if (b.size() < at + size + 2) return e;
        at += size + 2;
    }
}

// A whole response with the API's error body, for what the gate refuses itself.
std::string refusal(int status, const char* reason, const std::string& type,
                    const std::string& message) {
    const ApiResponse r = error_response(status, type, message);
    return "HTTP/1.1 " + std::to_string(status) + " " + reason +
           "\r\nContent-Type: application/json\r\nConnection: close\r\nContent-Length: " +
           std::to_string(r.body.size()) + "\r\n\r\n" + r.body;
}

// The refusal of a request over one of the limits.
std::string too_large(RequestExtent::Over over) {
    using Over = RequestExtent::Over;
    const std::string line = std::to_string(limits::kMaxLineBytes);
    switch (over) {
        case Over::request_line:
            return refusal(414, "URI Too Long", "uri_too_long",
                           "the request line (method, path with its query, version) is over " +
                               line + " bytes; a long vehicles= selection can use ranges (1-50)");
        case Over::header_line:
            return refusal(431, "Request Header Fields Too Large", "headers_too_large",
                           "a header line is over " + line + " bytes");
        case Over::body:
            return refusal(413, "Payload Too Large", "payload_too_large",
                           "the body is over " + std::to_string(limits::kMaxBodyBytes) + " bytes");
        case Over::head:
        case Over::none:
            break;
    }
    return refusal(431, "Request Header Fields Too Large", "headers_too_large",
                   "the request line and headers are over " +
                       std::to_string(limits::kMaxHeadBytes) + " bytes");
}

// The Expect line goes: the gate has answered it, httplib must not answer it again.
void strip_expect(std::string& b, std::size_t head) {
    for (std::size_t at = b.find('\n') + 1; at < head;) {
        const std::size_t eol = b.find('\n', at);
        if (eol == std::string::npos || eol >= head) return;
        if (lower(std::string_view(b).substr(at, 7)) == "expect:") {
            b.erase(at, eol + 1 - at);
            return;
        }
        at = eol + 1;
    }
}

}  // namespace

RequestExtent request_extent(const std::string& b, std::size_t max_head, std::size_t max_line,
                             std::size_t max_body) {
    using Over = RequestExtent::Over;
    RequestExtent e;
    const std::size_t head = head_end(b);
    // Every line of the head so far, the one still arriving included.
    const std::size_t scanned = head == std::string::npos ? b.size() : head;
    for (std::size_t at = 0; at < scanned;) {
        const std::size_t eol = b.find('\n', at);
        const std::size_t end = eol == std::string::npos ? scanned : std::min(eol + 1, scanned);
        if (end - at > max_line) {
            e.state = State::too_large;
            e.over = at == 0 ? Over::request_line : Over::header_line;
            return e;
        }
        at = end;
    }
    if (head == std::string::npos || head > max_head) {
        const bool over = (head == std::string::npos ? b.size() : head) > max_head;
        e.state = over ? State::too_large : State::incomplete;
        if (over) e.over = Over::head;
        return e;
    }
    e.head_end = head;
    bool chunked = false;
    std::optional<std::size_t> length;
    for (std::size_t at = b.find('\n') + 1; at < head;) {
        const std::size_t eol = b.find('\n', at);
        std::string_view line(b.data() + at, eol - at);
        at = eol + 1;
        if (line.ends_with('\r')) line.remove_suffix(1);
        const std::size_t colon = line.find(':');
        if (colon == std::string_view::npos) continue;
        const std::string name = lower(trim(line.substr(0, colon)));
        const std::string_view value = trim(line.substr(colon + 1));
        if (name == "content-length") {
            const auto n = parse_number<std::size_t>(value);
            if (!n || (length && *length != *n)) {
                e.state = State::malformed;
                return e;
            }
            length = n;
        } else if (name == "transfer-encoding") {
            chunked = lower(value).find("chunked") != std::string::npos;
        } else if (name == "expect") {
            e.expects_continue = lower(value) == "100-continue";
        }
    }
    if (chunked) return chunked_extent(b, e, max_body);
    if (length && *length > max_body) {
        e.state = State::too_large;
        e.over = Over::body;
        return e;
    }
    e.end = head + length.value_or(0);
    if (b.size() >= e.end) e.state = State::complete;
    return e;
}

ConnectionGate::ConnectionGate(std::function<void(ReadyConnection)> ready)
    : ready_(std::move(ready)) {
    epoll_ = epoll_create1(EPOLL_CLOEXEC);
    wake_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    if (epoll_ < 0 || wake_ < 0) throw std::runtime_error("cannot create the connection gate");
    epoll_event ev{};
    ev.events = EPOLLIN;
    ev.data.fd = wake_;
    epoll_ctl(epoll_, EPOLL_CTL_ADD, wake_, &ev);
    thread_ = std::thread([this] { loop(); });
}

ConnectionGate::~ConnectionGate() {
    stop();
    close(epoll_);
    close(wake_);
}

void ConnectionGate::add(int fd, std::string buffered, bool returning) {
    fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
    const auto now = Clock::now();
    Pending p;
    p.since = now;
    const bool idle = returning && buffered.empty();
    p.deadline = now + (idle ? std::chrono::duration_cast<Clock::duration>(limits::kIdleTimeout)
                             : std::chrono::duration_cast<Clock::duration>(limits::kHeadTimeout));
    p.buffered = std::move(buffered);
    {
        const std::lock_guard<std::mutex> lock(inbox_mutex_);
        if (stopping_) {
            close(fd);
            return;
        }
        inbox_.emplace_back(fd, std::move(p));
        ++held_;
    }
    const std::uint64_t one = 1;
    [[maybe_unused]] const auto n = write(wake_, &one, sizeof one);
}

std::size_t ConnectionGate::held() const {
    const std::lock_guard<std::mutex> lock(inbox_mutex_);
    return held_;
}

void ConnectionGate::stop() {
    {
        const std::lock_guard<std::mutex> lock(inbox_mutex_);
        if (stopping_ && !thread_.joinable()) return;
        stopping_ = true;
    }
    const std::uint64_t one = 1;
    [[maybe_unused]] const auto n = write(wake_, &one, sizeof one);
    if (thread_.joinable()) thread_.join();
    for (auto& [fd, p] : pending_) close(fd);
    pending_.clear();
    const std::lock_guard<std::mutex> lock(inbox_mutex_);
    for (auto& [fd, p] : inbox_) close(fd);
    inbox_.clear();
    held_ = 0;
}

void ConnectionGate::accept_inbox() {
    std::vector<std::pair<int, Pending>> inbox;
    {
        const std::lock_guard<std::mutex> lock(inbox_mutex_);
        inbox.swap(inbox_);
    }
    for (auto& [fd, p] : inbox) {
        if (pending_.size() >= limits::kMaxConnections) evict_oldest();
        epoll_event ev{};
        ev.events = EPOLLIN | EPOLLRDHUP;
        ev.data.fd = fd;
        if (epoll_ctl(epoll_, EPOLL_CTL_ADD, fd, &ev) != 0) {
            close(fd);
            const std::lock_guard<std::mutex> lock(inbox_mutex_);
            --held_;
            continue;
        }
        buffered_bytes_ += p.buffered.size();
        Pending& held = pending_[fd] = std::move(p);
        check(fd, held);  // a returning connection may hold a whole pipelined request already
    }
}

void ConnectionGate::drop(int fd, const std::string& response) {
    if (!response.empty()) {
        [[maybe_unused]] const auto n =
            ::send(fd, response.data(), response.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    }
    epoll_ctl(epoll_, EPOLL_CTL_DEL, fd, nullptr);
    if (const auto it = pending_.find(fd); it != pending_.end()) {
        buffered_bytes_ -= it->second.buffered.size();
        pending_.erase(it);
        const std::lock_guard<std::mutex> lock(inbox_mutex_);
        --held_;
    }
    close(fd);
}

void ConnectionGate::linger(int fd, const std::string& response) {
    const auto it = pending_.find(fd);
    if (it == pending_.end()) return drop(fd, response);
    [[maybe_unused]] const auto n =
        ::send(fd, response.data(), response.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    shutdown(fd, SHUT_WR);
    Pending& p = it->second;
    buffered_bytes_ -= p.buffered.size();
    p.buffered.clear();
    p.buffered.shrink_to_fit();
    p.draining = true;
    p.deadline = Clock::now() + kLinger;
}

// The connection that has waited longest for its request makes room: a slow client loses its
// place before a new one is turned away.
void ConnectionGate::evict_oldest() {
    const auto oldest = std::min_element(
        pending_.begin(), pending_.end(),
        [](const auto& a, const auto& b) { return a.second.since < b.second.since; });
    if (oldest == pending_.end()) return;
    drop(oldest->first, refusal(503, "Service Unavailable", "too_many_connections",
                                "the server holds " + std::to_string(limits::kMaxConnections) +
                                    " connections; this one waited longest for its request"));
}

void ConnectionGate::check(int fd, Pending& p) {
    const RequestExtent e = request_extent(p.buffered, limits::kMaxHeadBytes, limits::kMaxLineBytes,
                                           limits::kMaxBodyBytes);
    if (e.state == State::too_large) {
        linger(fd, too_large(e.over));
        return;
    }
    if (e.state == State::malformed) {
        linger(fd, refusal(400, "Bad Request", "bad_request",
                           "the request's framing (Content-Length or chunks) cannot be read"));
        return;
    }
    if (e.state == State::incomplete) {
        if (e.head_end > 0 && !p.head_seen) {
            p.head_seen = true;
            p.deadline = Clock::now() + limits::kBodyTimeout;
        }
        if (e.head_end > 0 && e.expects_continue && !p.continued) {
            p.continued = true;
            static constexpr char kContinue[] = "HTTP/1.1 100 Continue\r\n\r\n";
            [[maybe_unused]] const auto n =
                ::send(fd, kContinue, sizeof kContinue - 1, MSG_NOSIGNAL | MSG_DONTWAIT);
        }
        return;
    }
    buffered_bytes_ -= p.buffered.size();
    ReadyConnection ready{fd, std::move(p.buffered)};
    if (e.expects_continue) strip_expect(ready.buffered, e.head_end);
    epoll_ctl(epoll_, EPOLL_CTL_DEL, fd, nullptr);
    pending_.erase(fd);
    {
        const std::lock_guard<std::mutex> lock(inbox_mutex_);
        --held_;
    }
    ready_(std::move(ready));
}

void ConnectionGate::on_readable(int fd) {
    const auto it = pending_.find(fd);
    if (it == pending_.end()) return;
    Pending& p = it->second;
    const bool was_empty = p.buffered.empty();
    char buf[64 * 1024];
    if (p.draining) {
        for (;;) {
            const ssize_t n = recv(fd, buf, sizeof buf, 0);
            if (n > 0 || (n < 0 && errno == EINTR)) continue;
            if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
            return drop(fd);  // the client has closed: done
        }
    }
    for (;;) {
        const ssize_t n = recv(fd, buf, sizeof buf, 0);
        if (n > 0) {
            p.buffered.append(buf, static_cast<std::size_t>(n));
            buffered_bytes_ += static_cast<std::size_t>(n);
            if (p.buffered.size() > limits::kMaxHeadBytes + limits::kMaxBodyBytes + 4096) break;
            continue;
        }
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
        if (n < 0 && errno == EINTR) continue;
        // Closed (or failed): a whole request that came before the close is still answered.
        if (request_extent(p.buffered, limits::kMaxHeadBytes, limits::kMaxLineBytes,
                           limits::kMaxBodyBytes)
                .state == State::complete) {
            check(fd, p);
        } else {
            drop(fd);
        }
        return;
    }
    if (was_empty && !p.buffered.empty() && !p.head_seen) {
        p.deadline = Clock::now() + limits::kHeadTimeout;  // an idle keep-alive starts a request
    }
    check(fd, p);
    while (buffered_bytes_ > limits::kMaxBufferedBytes && !pending_.empty()) evict_oldest();
}

void ConnectionGate::loop() {
    epoll_event events[64];
    for (;;) {
        auto now = Clock::now();
        auto next = now + std::chrono::seconds(1);
        for (const auto& [fd, p] : pending_) next = std::min(next, p.deadline);
        const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(next - now);
        const int n =
            epoll_wait(epoll_, events, 64, static_cast<int>(std::max<long>(0, wait.count()) + 1));
        {
            const std::lock_guard<std::mutex> lock(inbox_mutex_);
            if (stopping_) return;
        }
        for (int k = 0; k < n; ++k) {
            const int fd = events[k].data.fd;
            if (fd == wake_) {
                std::uint64_t count = 0;
                [[maybe_unused]] const auto r = read(wake_, &count, sizeof count);
                accept_inbox();
            } else {
                on_readable(fd);
            }
        }
        now = Clock::now();
        std::vector<std::pair<int, bool>> expired;  // fd, had bytes
        for (const auto& [fd, p] : pending_) {
            if (p.deadline <= now) expired.emplace_back(fd, !p.buffered.empty() && !p.draining);
        }
        for (const auto& [fd, started] : expired) {
            drop(fd, started
                         ? refusal(408, "Request Timeout", "request_timeout",
                                   "the request did not arrive in time (head " +
                                       std::to_string(limits::kHeadTimeout.count()) + " s, body " +
                                       std::to_string(limits::kBodyTimeout.count()) + " s)")
                         : std::string());
        }
    }
}

}  // namespace shoal
