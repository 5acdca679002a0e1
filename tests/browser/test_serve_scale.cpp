// A real `shoal serve --headless` (no browser needed) given a fleet past ImGui's 64-column table
// limit by PUT /api/v1/mission, then asked for console frames: before the console clipped its
// tables to that limit, the process aborted in BeginTableEx the moment a frame was drawn, losing
// the whole live session. It must answer every request and stay alive, with no frame and no
// panel failed.
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "bench/fleet.hpp"
#include "sim/mission/mission_json.hpp"
#include "tests/browser/shoal_server.hpp"

// After Eigen (through the headers above): httplib.h's <resolv.h> defines `_res`.
#include <httplib.h>

namespace shoal::browser {
namespace {

using nlohmann::json;

void expect_alive_with_frames(ShoalServer& server, int followers) {
    SCOPED_TRACE(std::to_string(followers) + " followers");
    auto client = server.client();
    client->set_read_timeout(60, 0);  // a first frame of a big fleet on a loaded machine
    const std::string body = mission_to_json(make_ring_fleet(followers, 10, 8.0)).dump();
    const auto put = client->Put("/api/v1/mission", body, "application/json");
    ASSERT_TRUE(put) << "no answer to PUT /mission\n" << server.log();
    ASSERT_EQ(put->status, 200) << put->body;

    std::uint64_t after = 0;
    int frames = 0;
    // Up to three frames, each newer than the last (a still picture is not sent again), in up to
    // 20 long polls of 5 s on a loaded machine.
    for (int k = 0; k < 20 && frames < 3; ++k) {
        const auto frame =
            client->Get("/api/v1/console/frame?after=" + std::to_string(after) + "&wait_ms=5000");
        ASSERT_TRUE(frame) << "the server did not answer a frame request\n" << server.log();
        if (frame->status == 204) continue;  // no newer picture yet
        ASSERT_EQ(frame->status, 200) << frame->body;
        EXPECT_EQ(frame->get_header_value("Content-Type"), "image/jpeg");
        after = std::stoull(frame->get_header_value("X-Frame-Seq"));
        ++frames;
        // The next frame differs: the run one sample further (a paused console's still picture
        // is not sent again, and a mouse move alone may change no pixel), under input.
        const auto step =
            client->Post("/api/v1/control", R"({"action":"step","unit":"sample","count":1})",
                         "application/json");
        ASSERT_TRUE(step) << server.log();
        ASSERT_EQ(step->status, 200) << step->body;
        client->Post("/api/v1/console/input",
                     R"({"events":[{"type":"mouse_move","x":)" + std::to_string(300 + 40 * k) +
                         R"(,"y":300}]})",
                     "application/json");
    }
    EXPECT_EQ(frames, 3) << "fewer frames than asked for came";
    const auto status = client->Get("/api/v1/console");
    ASSERT_TRUE(status) << server.log();
    const json s = json::parse(status->body);
    EXPECT_EQ(s.at("available"), true) << status->body;
    EXPECT_EQ(s.value("errors", -1), 0) << status->body;
    const auto state = client->Get("/api/v1/state");
    ASSERT_TRUE(state);
    EXPECT_EQ(state->status, 200);
    EXPECT_TRUE(server.running()) << server.log();
}

TEST(ServeAtScale, FleetsPastTheTableLimitKeepTheServerAlive) {
    ShoalServer server;
    for (const int n : {64, 65, 300}) expect_alive_with_frames(server, n);
}

}  // namespace
}  // namespace shoal::browser
