// The HTTP transport around Api: cpp-httplib on a thread pool, every request handed to
// Api::handle through one catch-all route, GET /api/v1/events streamed as Server-Sent Events.
// httplib stays out of this header (it is large, and only server.cpp needs it).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sim/live/runner.hpp"
#include "web/api.hpp"
#include "web/console_service.hpp"

namespace shoal {

struct ServerOptions {
    std::string host = "127.0.0.1";
    int port = 8080;    // 0: any free port (see HttpServer::bound_port)
    std::string token;  // empty: no authentication, allowed on loopback addresses only
    // Host names answered besides loopback ones and `host` (ApiOptions::allowed_hosts).
    std::vector<std::string> allow_hosts;
    int threads =
        16;  // worker threads; each open event stream and each waiting frame request holds one
    ConsoleService* console = nullptr;  // the web console (web/console_service.hpp), if any
    std::string read_only;              // ApiOptions::read_only
    CompareSlot* compare = nullptr;     // ApiOptions::compare
};

class HttpServer {
  public:
    // Binds and starts serving before returning. Throws std::runtime_error when the address
    // cannot be bound or is not loopback and no token is set.
    HttpServer(RunSource& runner, ServerOptions options);
    ~HttpServer();  // stop()
    HttpServer(const HttpServer&) = delete;
    HttpServer& operator=(const HttpServer&) = delete;

    int bound_port() const;
    std::string url() const;  // http://HOST:PORT
    // Ends the event streams, stops accepting and joins the workers; from any thread, idempotent.
    void stop();

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace shoal
