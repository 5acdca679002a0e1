// A WebSocket server for one subprotocol, on a thread of its own: Debian's websocketpp (0.8.2)
// over standalone asio, kept behind this plain interface because websocketpp does not compile
// as C++20 (its .cpp is built as C++17; CMakeLists.txt). Connections are numbered; handlers run
// on the server's thread; send_* may be called from any thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace shoal {

struct WebSocketHandlers {
    std::function<void(std::uint64_t connection)> open;
    std::function<void(std::uint64_t connection, const std::string& text)> text;
    std::function<void(std::uint64_t connection)> close;
};

class WebSocketServer {
  public:
    // Listens on host:port (0: any free port) for clients that offer `subprotocol`, and starts
    // the server's thread. Throws std::runtime_error when it cannot listen.
    WebSocketServer(const std::string& host, int port, std::string subprotocol,
                    WebSocketHandlers handlers);
    ~WebSocketServer();  // closes every connection, stops and joins the thread
    WebSocketServer(const WebSocketServer&) = delete;
    WebSocketServer& operator=(const WebSocketServer&) = delete;

    int port() const;
    // False when the connection has gone.
    bool send_text(std::uint64_t connection, const std::string& text);
    bool send_binary(std::uint64_t connection, const std::string& bytes);
    // Bytes queued for the connection and not yet written to its socket (0 when it has gone).
    std::size_t buffered(std::uint64_t connection) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace shoal
