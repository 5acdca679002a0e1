// The fixture of the tests that drive the console's page (test_web_console.cpp,
// test_console_input.cpp): a `shoal serve --headless` and a Chromium on its page, REST reads of
// every effect, and where a named widget is in the page's CSS px.
#pragma once

#include <httplib.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "tests/browser/browser_test.hpp"
#include "tests/browser/shoal_server.hpp"

namespace shoal::browser {

using namespace std::chrono_literals;

inline const std::string kStatus = "document.getElementById('status').textContent";

struct Point {
    double x, y;
};

class ConsolePageTest : public BrowserTest {
  protected:
    using json = nlohmann::json;
    using Clock = std::chrono::steady_clock;
    void TearDown() override {
        if (!HasFailure()) return;
        if (browser_) std::cerr << browser_->diagnostics() << "\n";
        if (server_) std::cerr << "shoal serve stderr:\n" << server_->log() << "\n";
    }

    // Starts the server, then opens its page in a fresh browser.
    void open(ServeOptions options, ChromiumOptions browser = {}) {
        server_ = std::make_unique<ShoalServer>(options);
        browser_ = std::make_unique<Chromium>(browser);
        browser_->navigate(server_->url() + "/");
    }

    std::string status() { return browser_->evaluate(kStatus).get<std::string>(); }
    long frames() {
        return browser_->evaluate("window.shoal ? window.shoal.stats.frames : -1").get<long>();
    }
    bool wait_for_frames(long count, Chromium::Milliseconds timeout = 30s) {
        return browser_->wait_until(
            "window.shoal && window.shoal.stats.frames >= " + std::to_string(count), timeout);
    }
    // The picture has settled: the page has drawn a frame, and then neither it nor the server
    // had a newer one for a whole long poll. A picture that did not change is not sent again,
    // so a paused console stops after its first frames.
    bool wait_for_still_picture() {
        if (!wait_for_frames(1)) return false;
        const auto deadline = Clock::now() + 20s;
        while (Clock::now() < deadline) {
            const json widgets = get("/api/v1/console/widgets");
            if (!widgets.is_object()) return false;
            const long drawn = frames();
            const auto newer = server_->client()->Get("/api/v1/console/frame?after=" +
                                                      widgets["frame_seq"].dump());
            if (newer && newer->status == 204 && frames() == drawn) return true;
        }
        return false;
    }
    bool wait_for_status(const std::string& prefix, Chromium::Milliseconds timeout) {
        return browser_->wait_until(kStatus + ".startsWith('" + prefix + "')", timeout);
    }

    // GET a JSON route; null (and a failure) unless it answers 200.
    json get(const std::string& path) {
        const auto response = server_->client()->Get(path);
        if (!response) {
            ADD_FAILURE() << "GET " << path << ": " << httplib::to_string(response.error());
            return nullptr;
        }
        if (response->status != 200) {
            ADD_FAILURE() << "GET " << path << ": " << response->status << " " << response->body;
            return nullptr;
        }
        return json::parse(response->body, nullptr, false);
    }

    // Polls /api/v1/state until `done` holds of it, for `timeout` at most.
    template <class Predicate>
    bool wait_for_state(Predicate done, Chromium::Milliseconds timeout) {
        const auto deadline = Clock::now() + timeout;
        for (;;) {
            const json state = get("/api/v1/state");
            if (state.is_object() && done(state)) return true;
            if (Clock::now() >= deadline) return false;
            std::this_thread::sleep_for(50ms);
        }
    }

    // The centre of the named widget in the page's CSS px, once a frame has drawn it: its rect
    // (frame px, /api/v1/console/widgets) through the canvas's place and scale in the page.
    Point widget_centre(const std::string& name) {
        const auto deadline = Clock::now() + 10s;
        json rect;
        for (;;) {
            const json widgets = get("/api/v1/console/widgets");
            if (widgets.is_object() && widgets["widgets"].contains(name)) {
                rect = widgets["widgets"][name];
                break;
            }
            if (Clock::now() >= deadline) {
                ADD_FAILURE() << name << " is not among the drawn widgets: " << widgets.dump();
                return {-1, -1};
            }
            std::this_thread::sleep_for(50ms);
        }
        const json canvas = browser_->evaluate(R"((() => {
            const c = document.getElementById('console'), r = c.getBoundingClientRect();
            return [r.left, r.top, r.width / c.width, r.height / c.height];
        })())");
        const double x = rect["x"].get<double>() + rect["w"].get<double>() / 2;
        const double y = rect["y"].get<double>() + rect["h"].get<double>() / 2;
        return {canvas[0].get<double>() + x * canvas[2].get<double>(),
                canvas[1].get<double>() + y * canvas[3].get<double>()};
    }

    void click_widget(const std::string& name) {
        const Point p = widget_centre(name);
        browser_->click(p.x, p.y);
    }

    std::unique_ptr<ShoalServer> server_;  // declared first: the browser goes before its server
    std::unique_ptr<Chromium> browser_;
};

}  // namespace shoal::browser
