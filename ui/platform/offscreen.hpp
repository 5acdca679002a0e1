// Off-screen rendering through OSMesa (Mesa's software rasteriser, llvmpipe): the same ImGui
// frame a window shows, drawn into memory and read back as an image. Serves `shoal snapshot`,
// the golden-image tests and, later, the headless web console. libOSMesa is opened at run time
// (dlopen) and GL is reached through OSMesaGetProcAddress only, so this binary also holds the
// GLFW window path without linking libGL and libOSMesa together.
#pragma once

#include <functional>
#include <vector>

#include "ui/platform/image.hpp"

struct ImGuiContext;

namespace shoal {

class Console;

class OffscreenRenderer {
  public:
    // Throws std::runtime_error when libOSMesa.so.8 is missing or refuses a 3.3 core context.
    OffscreenRenderer(int width, int height);
    ~OffscreenRenderer();
    OffscreenRenderer(const OffscreenRenderer&) = delete;
    OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

    // One frame: `draw` runs between ImGui::NewFrame and ImGui::Render with this renderer's ImGui
    // context current, so a caller (a test) may set that context's input before calling.
    void frame(const std::function<void()>& draw);
    void frame(Console& console);
    Image read() const;                  // the last frame
    void read_into(Image& image) const;  // the same into `image`, reusing its buffer
    // The next frames are width x height (the web console follows its viewer's window).
    void resize(int width, int height);

    ImGuiContext* context() const { return imgui_; }
    int width() const { return width_; }
    int height() const { return height_; }

  private:
    void make_current() const;

    int width_, height_;
    std::vector<unsigned char> buffer_;  // OSMesa draws here
    void* osmesa_ = nullptr;             // OSMesaContext
    ImGuiContext* imgui_ = nullptr;
};

// Renders `frames` frames of the console at width x height and returns the last one (a first
// frame lays windows and tables out; the next shows them settled).
Image render_offscreen(Console& console, int width, int height, int frames = 2);

}  // namespace shoal
