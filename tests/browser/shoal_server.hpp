// `shoal serve missions/paper.json --headless --port 0 [--paused] [--token T]` as the browser
// tests run it, from the source tree: a child process (SHOAL_BINARY) whose URL is read from its
// "listening on http://HOST:PORT" line, and REST clients for it.
#pragma once

#include <memory>
#include <string>

#include "tests/browser/process.hpp"

namespace httplib {
class Client;
}

namespace shoal::browser {

struct ServeOptions {
    bool paused = true;
    std::string token;                 // --token, when not empty
    std::string console = "headless";  // --headless, or --console MODE for any other
    std::string record;                // --record FILE, when not empty
    std::string replay;  // not empty: `shoal replay FILE` (a recording) instead of serve
};

class ShoalServer {
  public:
    // Throws std::runtime_error (with the server's stderr) when it does not come up in 30 s.
    explicit ShoalServer(ServeOptions options = {});
    ~ShoalServer();  // SIGTERM, SIGKILL after 5 s
    ShoalServer(const ShoalServer&) = delete;
    ShoalServer& operator=(const ShoalServer&) = delete;

    const std::string& url() const { return url_; }  // http://HOST:PORT, no trailing slash
    // A client with short timeouts; it adds `Authorization: Bearer TOKEN` when given a token.
    std::unique_ptr<httplib::Client> client(const std::string& token = "") const;
    // SIGKILL: what a crashed server looks like to the page.
    void kill();
    // Whether the server process is still alive.
    bool running() const;
    // Its stderr so far, for failure messages.
    std::string log() const;

  private:
    TemporaryDirectory directory_;
    std::unique_ptr<ChildProcess> process_;
    std::string url_, host_;
    int port_ = 0;
};

}  // namespace shoal::browser
