// The browser tests' own instrument, against a page of its own (a data: URL): the viewport is
// the size asked for, screenshots show what the page drew, mouse and keys reach the page as a
// person's would, page exceptions are reported, and the browser leaves no process behind.
#include <dirent.h>
#include <signal.h>

#include <cctype>
#include <cerrno>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>

#include "tests/browser/browser_test.hpp"

namespace shoal::browser {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

std::string data_url(const std::string& html) {
    static const char* hex = "0123456789ABCDEF";
    std::string url = "data:text/html;charset=utf-8,";
    for (const unsigned char c : html) {
        if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
            url += static_cast<char>(c);
        } else {
            url += '%';
            url += hex[c >> 4];
            url += hex[c & 15];
        }
    }
    return url;
}

// A red 200x100 canvas at the top-left, a text field, and a record of every trusted event.
const std::string kPage = R"(<!doctype html>
<body style="margin:0; background:#ffffff">
<canvas id="c" width="200" height="100" style="position:absolute; left:0; top:0"></canvas>
<input id="field" style="position:absolute; left:300px; top:10px; width:200px; height:30px">
<script>
  const g = document.getElementById('c').getContext('2d');
  g.fillStyle = 'rgb(255, 0, 0)';
  g.fillRect(0, 0, 200, 100);
  window.seen = [];
  for (const type of ['mousedown', 'mouseup', 'dblclick'])
    addEventListener(type, e => seen.push([type, e.clientX, e.clientY, e.detail, e.isTrusted]));
  addEventListener('keydown', e => seen.push(['keydown', e.key, e.isTrusted]));
</script>
</body>)";

// Live processes (not zombies) in process group `group`, or whose command line mentions
// `text`: Chromium's renderers and helpers share its group, but its crash handler makes a
// session of its own and is known by its database in the browser's directory.
int live_processes(pid_t group, const std::string& text) {
    int count = 0;
    DIR* proc = opendir("/proc");
    if (!proc) return -1;
    while (const dirent* entry = readdir(proc)) {
        if (!std::isdigit(static_cast<unsigned char>(entry->d_name[0]))) continue;
        const std::string dir = std::string("/proc/") + entry->d_name;
        std::ifstream stat(dir + "/stat");
        std::string line;
        if (!std::getline(stat, line)) continue;
        // pid (comm) state ppid pgrp ...; comm may hold spaces, so read after its ')'.
        std::istringstream rest(line.substr(line.rfind(')') + 1));
        std::string state;
        pid_t parent = 0, pgrp = 0;
        rest >> state >> parent >> pgrp;
        if (state == "Z") continue;
        std::ifstream cmdline_file(dir + "/cmdline");
        const std::string cmdline((std::istreambuf_iterator<char>(cmdline_file)),
                                  std::istreambuf_iterator<char>());
        if (pgrp == group || cmdline.find(text) != std::string::npos) ++count;
    }
    closedir(proc);
    return count;
}

using ChromiumClient = BrowserTest;

TEST_F(ChromiumClient, ViewportAndScreenshotAreExact) {
    Chromium browser;
    browser.navigate(data_url(kPage));
    const json viewport = browser.evaluate("[innerWidth, innerHeight, devicePixelRatio]");
    EXPECT_EQ(viewport, json({1600, 924, 1}));
    const Image shot = browser.screenshot();
    ASSERT_EQ(shot.width, 1600);
    ASSERT_EQ(shot.height, 924);
    const std::uint8_t* red = shot.pixel(100, 50);
    EXPECT_EQ(red[0], 255);
    EXPECT_EQ(red[1], 0);
    EXPECT_EQ(red[2], 0);
    const std::uint8_t* white = shot.pixel(800, 600);
    EXPECT_EQ(white[0], 255);
    EXPECT_EQ(white[1], 255);
    EXPECT_EQ(white[2], 255);
}

TEST_F(ChromiumClient, MouseAndKeysArriveAsTrustedEvents) {
    Chromium browser;
    browser.navigate(data_url(kPage));
    browser.click(20, 30);
    browser.double_click(150, 60);
    const json seen = browser.evaluate("seen");
    const json expected = {
        {"mousedown", 20, 30, 1, true},  {"mouseup", 20, 30, 1, true},
        {"mousedown", 150, 60, 1, true}, {"mouseup", 150, 60, 1, true},
        {"mousedown", 150, 60, 2, true}, {"mouseup", 150, 60, 2, true},
        {"dblclick", 150, 60, 2, true},
    };
    EXPECT_EQ(seen, expected);

    browser.click(400, 25);  // into the text field
    browser.evaluate("seen.length = 0");
    browser.type("31.5");
    browser.press_key("Enter");
    EXPECT_EQ(browser.evaluate("document.getElementById('field').value"), "31.5");
    EXPECT_EQ(browser.evaluate("seen.map(e => e[1])"), json({"3", "1", ".", "5", "Enter"}));
}

TEST_F(ChromiumClient, PageExceptionsAndTimeoutsAreReported) {
    Chromium browser;
    browser.navigate(data_url(kPage));
    try {
        browser.evaluate("no_such_name + 1");
        ADD_FAILURE() << "an expression that throws must throw CdpError";
    } catch (const CdpError& e) {
        EXPECT_NE(std::string(e.what()).find("no_such_name"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(browser.wait_until("false", 200ms));
    EXPECT_TRUE(browser.wait_until("document.readyState === 'complete'", 200ms));
    EXPECT_THROW(browser.call("No.suchMethod"), CdpError);
    // The console event comes down the pipe before the answer to the evaluation that logged it.
    browser.evaluate("console.log('hello from the page')");
    EXPECT_NE(browser.diagnostics().find("hello from the page"), std::string::npos)
        << browser.diagnostics();
}

TEST_F(ChromiumClient, LeavesNoProcessBehind) {
    pid_t pid;
    std::string directory;
    {
        Chromium browser;
        browser.navigate(data_url(kPage));
        pid = browser.pid();
        directory = browser.directory().string();
        EXPECT_GE(live_processes(pid, directory), 3)
            << "the browser, its renderer, its crash handler";
    }
    EXPECT_EQ(::kill(pid, 0), -1);
    EXPECT_EQ(errno, ESRCH);
    // The crash handler notices its browser is gone on its own, within moments.
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (live_processes(pid, directory) > 0 && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(50ms);
    }
    EXPECT_EQ(live_processes(pid, directory), 0);
}

}  // namespace
}  // namespace shoal::browser
