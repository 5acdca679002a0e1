// The desktop platform: a GLFW window with an OpenGL 3.3 core context, drawing the console
// every frame with the same code the off-screen renderer uses.
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

namespace shoal {

class Console;

struct WindowOptions {
    std::string title = "shoal";
    int width = 1600, height = 900;
    long max_frames = 0;  // > 0: close after this many frames (tests, timing)
    bool vsync = true;
    const std::atomic<bool>* close =
        nullptr;  // set from any thread: the window closes (shoal serve's signals)
};

struct WindowStats {
    long frames = 0;
    double mean_ms = 0, p50_ms = 0, p95_ms = 0;  // from polling events to the buffer swap
};

// Runs until the window is closed (or max_frames). Throws NoDisplay when there is no display
// to open a window on, std::runtime_error for other failures.
WindowStats run_window(Console& console, const WindowOptions& options);

struct NoDisplay : std::runtime_error {
    using std::runtime_error::runtime_error;
};

}  // namespace shoal
