#include "tests/browser/shoal_server.hpp"

#include <httplib.h>

#include <chrono>
#include <regex>
#include <stdexcept>
#include <thread>

namespace shoal::browser {

ShoalServer::ShoalServer(ServeOptions options) : directory_("shoal-serve") {
    ChildOptions child;
    // From the source tree, so that the console shows the path as "missions/paper.json" wherever
    // the tree is checked out: the golden screenshot has it.
    child.working_directory = SHOAL_SOURCE_DIR;
    child.argv = {SHOAL_BINARY, "serve", "missions/paper.json", "--port", "0"};
    if (!options.replay.empty())
        child.argv = {SHOAL_BINARY, "replay", options.replay, "--port", "0"};
    if (options.console == "headless")
        child.argv.push_back("--headless");
    else
        child.argv.insert(child.argv.end(), {"--console", options.console});
    if (options.paused && options.replay.empty()) child.argv.push_back("--paused");
    if (!options.record.empty()) child.argv.insert(child.argv.end(), {"--record", options.record});
    if (!options.token.empty()) child.argv.insert(child.argv.end(), {"--token", options.token});
    child.stdout_path = directory_.path() / "stdout";
    child.stderr_path = directory_.path() / "stderr";
    process_ = std::make_unique<ChildProcess>(child);

    const std::regex listening(R"(listening on (http://([^:/\s]+):(\d+)))");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    for (;;) {
        std::smatch match;
        const std::string out = read_text_file(child.stdout_path);
        if (std::regex_search(out, match, listening)) {
            url_ = match[1], host_ = match[2], port_ = std::stoi(match[3]);
            return;
        }
        if (!process_->running()) {
            throw std::runtime_error("shoal serve exited before listening:\n" + log());
        }
        if (std::chrono::steady_clock::now() > deadline) {
            throw std::runtime_error("shoal serve printed no 'listening on' line in 30 s:\n" + out +
                                     log());
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
}

ShoalServer::~ShoalServer() {
    process_->terminate(std::chrono::seconds(5));
}

std::unique_ptr<httplib::Client> ShoalServer::client(const std::string& token) const {
    auto c = std::make_unique<httplib::Client>(host_, port_);
    c->set_connection_timeout(2, 0);
    c->set_read_timeout(5, 0);  // the frame route long-polls for about a second
    if (!token.empty()) c->set_bearer_token_auth(token);
    return c;
}

void ShoalServer::kill() {
    process_->kill();
}

bool ShoalServer::running() const {
    return process_->running();
}

std::string ShoalServer::log() const {
    return read_text_file(directory_.path() / "stderr");
}

}  // namespace shoal::browser
