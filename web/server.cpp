// cpp-httplib around Api: one catch-all route per method, so the routing (and its 404/405)
// stays in the API's table; the event stream pumped chunk by chunk; httplib's own refusals
// (413 over the payload limit, malformed requests) given the API's error body. Connections wait
// for their requests in the ConnectionGate, not on workers: httplib parses and answers each
// complete request on a worker, and the connection goes back to the gate between requests.
#include "web/server.hpp"  // first: Eigen must precede httplib.h, whose <resolv.h> defines `_res`

#include <arpa/inet.h>
#include <httplib.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "web/api.hpp"
#include "web/connection_gate.hpp"

namespace shoal {

// The gate refuses a line httplib would refuse, with the reason; so both must agree.
static_assert(limits::kMaxLineBytes == CPPHTTPLIB_REQUEST_URI_MAX_LENGTH &&
                  limits::kMaxLineBytes == CPPHTTPLIB_HEADER_MAX_LENGTH,
              "web/limits.hpp's kMaxLineBytes must be cpp-httplib's line limits");

namespace {

// Event streams and frame long polls beyond this, together, would leave too few workers for
// the requests answered at once, so they are refused (503).
int max_holds(int threads) {
    return std::max(1, threads - limits::kWorkersKeptFromStreams);
}

bool wait_for(int fd, short events, std::chrono::milliseconds timeout) {
    pollfd p{fd, events, 0};
    for (;;) {
        const int n = poll(&p, 1, static_cast<int>(timeout.count()));
        if (n < 0 && errno == EINTR) continue;
        return n > 0 && (p.revents & events) != 0;
    }
}

std::string address_of(const sockaddr_storage& a, int& port) {
    char text[INET6_ADDRSTRLEN] = "";
    if (a.ss_family == AF_INET) {
        const auto& v4 = reinterpret_cast<const sockaddr_in&>(a);
        inet_ntop(AF_INET, &v4.sin_addr, text, sizeof text);
        port = ntohs(v4.sin_port);
    } else if (a.ss_family == AF_INET6) {
        const auto& v6 = reinterpret_cast<const sockaddr_in6&>(a);
        inet_ntop(AF_INET6, &v6.sin6_addr, text, sizeof text);
        port = ntohs(v6.sin6_port);
    }
    return text;
}

// A connection as httplib reads it: the request the gate buffered, then nothing (the gate saw
// the whole request, so reading past it means httplib and the gate disagree: the connection is
// closed after this answer). Writes go to the socket, each wait bounded by kWriteTimeout.
class GatedStream final : public httplib::Stream {
  public:
    GatedStream(int fd, std::string buffered) : fd_(fd), buffered_(std::move(buffered)) {}

    bool is_readable() const override { return at_ < buffered_.size(); }
    bool is_writable() const override { return wait_for(fd_, POLLOUT, limits::kWriteTimeout); }
    ssize_t read(char* ptr, size_t size) override {
        if (at_ >= buffered_.size()) {
            overread_ = true;
            return -1;
        }
        const std::size_t n = std::min(size, buffered_.size() - at_);
        std::memcpy(ptr, buffered_.data() + at_, n);
        at_ += n;
        return static_cast<ssize_t>(n);
    }
    ssize_t write(const char* ptr, size_t size) override {
        std::size_t done = 0;
        while (done < size) {
            const ssize_t n = ::send(fd_, ptr + done, size - done, MSG_NOSIGNAL);
            if (n > 0) {
                done += static_cast<std::size_t>(n);
            } else if (n < 0 && errno == EINTR) {
                continue;
            } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK) &&
                       wait_for(fd_, POLLOUT, limits::kWriteTimeout)) {
                continue;
            } else {
                return -1;
            }
        }
        return static_cast<ssize_t>(done);
    }
    void get_remote_ip_and_port(std::string& ip, int& port) const override {
        sockaddr_storage a{};
        socklen_t len = sizeof a;
        if (getpeername(fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0) ip = address_of(a, port);
    }
    void get_local_ip_and_port(std::string& ip, int& port) const override {
        sockaddr_storage a{};
        socklen_t len = sizeof a;
        if (getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0) ip = address_of(a, port);
    }
    socket_t socket() const override { return fd_; }

    bool overread() const { return overread_; }
    std::string leftover() const { return buffered_.substr(std::min(at_, buffered_.size())); }

  private:
    int fd_;
    std::string buffered_;
    std::size_t at_ = 0;
    bool overread_ = false;
};

// httplib's accept loop hands each new socket to the gate instead of a worker (the task queue
// runs that hand-over inline); workers run process_request on complete requests only.
class GatedServer final : public httplib::Server {
  public:
    explicit GatedServer(int threads)
        : gate_([this](ReadyConnection c) {
              workers_.enqueue([this, c = std::move(c)]() mutable { answer(std::move(c)); });
          }),
          workers_(static_cast<std::size_t>(threads)) {
        new_task_queue = [] { return new InlineQueue; };
    }
    ~GatedServer() override { shut(); }

    // After httplib's stop(): no new connections; the gate closes the waiting ones, then the
    // workers finish what they hold.
    void shut() {
        const std::lock_guard<std::mutex> lock(shut_mutex_);
        if (shut_) return;
        shut_ = true;
        gate_.stop();
        workers_.shutdown();
    }
    std::size_t waiting_connections() const { return gate_.held(); }
    // httplib listens with a backlog of 5, which drops connections (and costs clients a 1 s SYN
    // retry) whenever more arrive at once; listen() again on Linux just widens it.
    void widen_backlog() { ::listen(svr_sock_, SOMAXCONN); }

  private:
    struct InlineQueue final : httplib::TaskQueue {
        void enqueue(std::function<void()> fn) override { fn(); }
        void shutdown() override {}
    };

    bool process_and_close_socket(socket_t sock) override {
        gate_.add(sock);
        return true;
    }

    void answer(ReadyConnection c) {
        GatedStream stream(c.fd, std::move(c.buffered));
        bool closed = false;
        const bool ok = process_request(stream, false, closed, [&](httplib::Request& req) {
            stream.get_remote_ip_and_port(req.remote_addr, req.remote_port);
        });
        if (!ok || closed || stream.overread()) {
            shutdown(c.fd, SHUT_RDWR);
            close(c.fd);
            return;
        }
        gate_.add(c.fd, stream.leftover(), true);
    }

    ConnectionGate gate_;
    httplib::ThreadPool workers_;
    std::mutex shut_mutex_;
    bool shut_ = false;
};

std::string transport_error_type(int status) {
    switch (status) {
        case 400:
            return "bad_request";
        case 413:
            return "payload_too_large";
        case 414:
            return "uri_too_long";
        default:
            return "http_error";
    }
}

}  // namespace

struct HttpServer::Impl {
    Impl(RunSource& runner, ServerOptions o)
        : options(std::move(o)),
          holds(max_holds(options.threads)),
          api(runner, api_options(options, holds, stopping)) {}

    static ApiOptions api_options(const ServerOptions& o, WorkerHolds& holds,
                                  const std::atomic<bool>& stopping) {
        ApiOptions a{o.token, o.console, o.allow_hosts, o.read_only, &holds, &stopping};
        a.compare = o.compare;
        // The address it listens on is a name clients use, unless it is a wildcard (a page
        // could reach 0.0.0.0 as a name for this machine).
        if (o.host != "0.0.0.0" && o.host != "::") a.allowed_hosts.push_back(o.host);
        return a;
    }

    void serve(const httplib::Request& req, std::string body, httplib::Response& res);

    ServerOptions options;
    WorkerHolds holds;  // before api, which shares it
    Api api;
    GatedServer server{std::max(2, options.threads)};
    int port = -1;
    std::atomic<bool> stopping{false};
    std::atomic<bool> finished{false};  // listen_after_bind returned
    std::thread thread;
    std::mutex stop_mutex;
};

void HttpServer::Impl::serve(const httplib::Request& req, std::string body,
                             httplib::Response& res) {
    ApiRequest request;
    request.method = req.method;
    request.path = req.path;
    for (const auto& [key, value] : req.params)
        request.query.emplace(key, value);  // first value wins
    for (const auto& [key, value] : req.headers) request.headers.emplace(key, value);
    request.body = std::move(body);
    ApiResponse r = api.handle(request);

    if (r.stream && req.method == "HEAD") r.stream.reset();
    // A stream holds its worker until it ends: it takes a hold for as long as httplib keeps its
    // content provider, from the budget the frame long polls share.
    WorkerHolds::Hold hold;
    if (r.stream && !(hold = holds.try_take())) {
        r = error_response(
            503, "too_many_streams",
            holds.full() + "; close a stream or a console page, or retry in a moment");
        r.headers["Retry-After"] = "1";
    }
    res.status = r.status;
    for (const auto& [key, value] : r.headers) res.set_header(key, value);
    if (!r.stream) {
        if (!r.body.empty() || !r.content_type.empty()) res.set_content(r.body, r.content_type);
        return;
    }
    res.set_chunked_content_provider(
        r.content_type, [this, stream = r.stream, hold](std::size_t, httplib::DataSink& sink) {
            const std::string chunk = stream->next(stopping);
            if (chunk.empty()) {
                sink.done();
                return true;
            }
            return sink.write(chunk.data(), chunk.size());  // false: the client left
        });
}

HttpServer::HttpServer(RunSource& runner, ServerOptions options)
    : impl_(std::make_unique<Impl>(runner, std::move(options))) {
    Impl& s = *impl_;
    const ServerOptions& o = s.options;
    if (o.token.empty() && !is_loopback_host(o.host)) {
        throw std::runtime_error(
            "refusing to listen on " + o.host +
            " without a token: anyone who reaches it could edit or reset the run; give --token "
            "(or SHOAL_TOKEN), or listen on 127.0.0.1");
    }
    if (o.threads < 2) throw std::runtime_error("the server needs at least 2 worker threads");

    s.server.set_payload_max_length(kMaxBodyBytes);
    // httplib's default also sets SO_REUSEPORT, which lets a second server bind the same port and
    // silently take half the connections; SO_REUSEADDR alone still allows a quick restart.
    s.server.set_socket_options([](socket_t sock) {
        const int yes = 1;
        ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    });
    // httplib writes a response's headers and body apart: with Nagle's algorithm the body waits
    // for the client's delayed ACK, 40 ms on Linux, on every keep-alive request.
    s.server.set_tcp_nodelay(true);
    const auto handler = [&s](const httplib::Request& req, httplib::Response& res) {
        s.serve(req, req.body, res);
    };
    // Methods with a body read it themselves: httplib 0.11 answers 400 to a request with neither
    // Content-Length nor chunked encoding, which RFC 9112 (6.3) reads as an empty body (what
    // `curl -X PUT URL` sends for the body-optional routes).
    const auto with_body = [&s](const httplib::Request& req, httplib::Response& res,
                                const httplib::ContentReader& read) {
        std::string body;
        if (req.is_multipart_form_data()) {
            const ApiResponse e = error_response(
                415, "unsupported_media_type", "the body must be JSON, not a form", "Content-Type");
            res.status = e.status;
            res.set_content(e.body, e.content_type);
            return;
        }
        if (req.has_header("Content-Length") || req.has_header("Transfer-Encoding")) {
            const bool complete = read([&body](const char* data, std::size_t length) {
                body.append(data, length);
                return true;
            });
            // Unread: httplib has set the status (413 over the limit), the error handler sets the
            // body.
            if (!complete) return;
        }
        s.serve(req, std::move(body), res);
    };
    s.server.Get(".*", handler);
    s.server.Post(".*", with_body);
    s.server.Put(".*", with_body);
    s.server.Patch(".*", with_body);
    s.server.Delete(".*", handler);
    s.server.Options(".*", handler);
    s.server.set_error_handler(
        httplib::Server::HandlerWithResponse([](const httplib::Request&, httplib::Response& res) {
            // A body means the API wrote this error itself.
            if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
            const std::string type = transport_error_type(res.status);
            const std::string message =
                res.status == 413 ? "the body is over " + std::to_string(kMaxBodyBytes) + " bytes"
                                  : "the request was refused by the HTTP layer";
            const ApiResponse e = error_response(res.status, type, message);
            res.set_content(e.body, e.content_type);
            return httplib::Server::HandlerResponse::Handled;
        }));

    if (o.port == 0) {
        s.port = s.server.bind_to_any_port(o.host);
    } else if (s.server.bind_to_port(o.host, o.port)) {
        s.port = o.port;
    }
    if (s.port >= 0) s.server.widen_backlog();
    if (s.port < 0) {
        throw std::runtime_error("cannot listen on " + o.host + ":" + std::to_string(o.port) +
                                 ": " + std::strerror(errno));
    }
    s.thread = std::thread([&s] {
        s.server.listen_after_bind();
        s.finished = true;
    });
    // httplib's stop() does nothing until listening has begun, so a stop() right after
    // construction would otherwise leave the thread running forever.
    while (!s.server.is_running() && !s.finished)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

HttpServer::~HttpServer() {
    stop();
}

int HttpServer::bound_port() const {
    return impl_->port;
}

std::string HttpServer::url() const {
    const std::string& host = impl_->options.host;
    const bool v6 = host.find(':') != std::string::npos;
    return "http://" + (v6 ? "[" + host + "]" : host) + ":" + std::to_string(impl_->port);
}

void HttpServer::stop() {
    const std::lock_guard<std::mutex> lock(impl_->stop_mutex);
    impl_->stopping = true;  // event streams end at their next slice
    impl_->server.stop();
    if (impl_->thread.joinable()) impl_->thread.join();
    impl_->server.shut();
}

}  // namespace shoal
