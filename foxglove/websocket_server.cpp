#include "foxglove/websocket_server.hpp"

#define ASIO_STANDALONE
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace shoal {

namespace {
using Endpoint = websocketpp::server<websocketpp::config::asio>;
}

struct WebSocketServer::Impl {
    Endpoint endpoint;
    std::string subprotocol;
    WebSocketHandlers handlers;
    std::thread thread;
    mutable std::mutex mutex;
    std::map<std::uint64_t, websocketpp::connection_hdl> connections;
    std::map<websocketpp::connection_hdl, std::uint64_t,
             std::owner_less<websocketpp::connection_hdl>>
        ids;
    std::uint64_t next = 0;
    int port = 0;

    Endpoint::connection_ptr find(std::uint64_t id) {
        websocketpp::connection_hdl hdl;
        {
            const std::lock_guard<std::mutex> lock(mutex);
            const auto it = connections.find(id);
            if (it == connections.end()) return nullptr;
            hdl = it->second;
        }
        websocketpp::lib::error_code ec;
        auto con = endpoint.get_con_from_hdl(hdl, ec);
        return ec ? nullptr : con;
    }

    bool send(std::uint64_t id, const std::string& data, websocketpp::frame::opcode::value op) {
        const auto con = find(id);
        if (!con) return false;
        const auto ec = con->send(data, op);
        return !ec;
    }
};

WebSocketServer::WebSocketServer(const std::string& host, int port, std::string subprotocol,
                                 WebSocketHandlers handlers)
    : impl_(std::make_unique<Impl>()) {
    Impl& s = *impl_;
    s.subprotocol = std::move(subprotocol);
    s.handlers = std::move(handlers);
    s.endpoint.clear_access_channels(websocketpp::log::alevel::all);
    s.endpoint.clear_error_channels(websocketpp::log::elevel::all);
    s.endpoint.init_asio();
    s.endpoint.set_reuse_addr(true);
    // A client that does not speak the subprotocol is refused in the handshake.
    s.endpoint.set_validate_handler([&s](websocketpp::connection_hdl hdl) {
        const auto con = s.endpoint.get_con_from_hdl(hdl);
        for (const std::string& offered : con->get_requested_subprotocols()) {
            if (offered == s.subprotocol) {
                con->select_subprotocol(offered);
                return true;
            }
        }
        return false;
    });
    s.endpoint.set_open_handler([&s](websocketpp::connection_hdl hdl) {
        std::uint64_t id;
        {
            const std::lock_guard<std::mutex> lock(s.mutex);
            id = ++s.next;
            s.connections[id] = hdl;
            s.ids[hdl] = id;
        }
        if (s.handlers.open) s.handlers.open(id);
    });
    const auto gone = [&s](websocketpp::connection_hdl hdl) {
        std::uint64_t id = 0;
        {
            const std::lock_guard<std::mutex> lock(s.mutex);
            const auto it = s.ids.find(hdl);
            if (it == s.ids.end()) return;
            id = it->second;
            s.ids.erase(it);
            s.connections.erase(id);
        }
        if (s.handlers.close) s.handlers.close(id);
    };
    s.endpoint.set_close_handler(gone);
    s.endpoint.set_fail_handler(gone);
    s.endpoint.set_message_handler([&s](websocketpp::connection_hdl hdl, Endpoint::message_ptr m) {
        if (m->get_opcode() != websocketpp::frame::opcode::text) return;  // no client publishing
        std::uint64_t id = 0;
        {
            const std::lock_guard<std::mutex> lock(s.mutex);
            const auto it = s.ids.find(hdl);
            if (it == s.ids.end()) return;
            id = it->second;
        }
        if (s.handlers.text) s.handlers.text(id, m->get_payload());
    });
    websocketpp::lib::error_code ec;
    asio::error_code address_error;
    const auto address = asio::ip::make_address(host, address_error);
    if (address_error)
        throw std::runtime_error("--foxglove: cannot listen on '" + host + "': not an address");
    s.endpoint.listen(asio::ip::tcp::endpoint(address, static_cast<unsigned short>(port)), ec);
    if (ec) {
        throw std::runtime_error("--foxglove: cannot listen on " + host + ":" +
                                 std::to_string(port) + ": " + ec.message());
    }
    s.endpoint.start_accept(ec);
    if (ec) throw std::runtime_error("--foxglove: cannot accept connections: " + ec.message());
    asio::error_code local_error;
    s.port = s.endpoint.get_local_endpoint(local_error).port();
    s.thread = std::thread([&s] { s.endpoint.run(); });
}

WebSocketServer::~WebSocketServer() {
    Impl& s = *impl_;
    websocketpp::lib::error_code ec;
    s.endpoint.stop_listening(ec);
    std::map<std::uint64_t, websocketpp::connection_hdl> open;
    {
        const std::lock_guard<std::mutex> lock(s.mutex);
        open = s.connections;
    }
    for (const auto& [id, hdl] : open) {
        s.endpoint.close(hdl, websocketpp::close::status::going_away, "server stopping", ec);
    }
    s.endpoint.stop();
    if (s.thread.joinable()) s.thread.join();
}

int WebSocketServer::port() const {
    return impl_->port;
}

bool WebSocketServer::send_text(std::uint64_t connection, const std::string& text) {
    return impl_->send(connection, text, websocketpp::frame::opcode::text);
}

bool WebSocketServer::send_binary(std::uint64_t connection, const std::string& bytes) {
    return impl_->send(connection, bytes, websocketpp::frame::opcode::binary);
}

std::size_t WebSocketServer::buffered(std::uint64_t connection) const {
    const auto con = impl_->find(connection);
    return con ? con->get_buffered_amount() : 0;
}

}  // namespace shoal
