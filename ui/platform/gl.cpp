#include "ui/platform/gl.hpp"

#include <array>
#include <cstring>
#include <iterator>
#include <vector>

// Debian's imgui ships this stripped gl3w loader with its OpenGL3 backend; the backend is built
// with IMGUI_IMPL_OPENGL_LOADER_CUSTOM (ui/CMakeLists.txt), so this file owns the table and
// fills it through imgl3wInit2 with the platform's own get-proc-address.
#define IMGL3W_IMPL
#include <backends/imgui_impl_opengl3_loader.h>

namespace shoal::gl {

bool load(GetProcAddress get) {
    // Not imgl3wInit2: Debian's loader (imgui 1.86) declares the table ptr[53] but lists 54
    // functions, so its load_procs writes ptr[53], out of that array's bounds (UBSan, found by
    // fuzz/console; docs/reliability.md). The union's struct has all 54: fill it whole instead.
    std::array<GL3WglProc, std::size(proc_names)> procs{};
    static_assert(sizeof(procs) == sizeof(imgl3wProcs));
    for (std::size_t i = 0; i < procs.size(); ++i) {
        procs[i] = reinterpret_cast<GL3WGetProcAddressProc>(get)(proc_names[i]);
        if (procs[i] == nullptr) return false;
    }
    std::memcpy(&imgl3wProcs, procs.data(), sizeof procs);
    return parse_version() == GL3W_OK;
}

void begin_frame(int width, int height, float r, float g, float b) {
    glViewport(0, 0, width, height);
    glClearColor(r, g, b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
}

void read_rgba(int width, int height, unsigned char* out) {
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, out);
    // OpenGL's first row is the bottom one; images are stored top row first.
    const std::size_t stride = static_cast<std::size_t>(width) * 4;
    std::vector<unsigned char> row(stride);
    for (int y = 0; y < height / 2; ++y) {
        unsigned char* top = out + static_cast<std::size_t>(y) * stride;
        unsigned char* bottom = out + static_cast<std::size_t>(height - 1 - y) * stride;
        std::memcpy(row.data(), top, stride);
        std::memcpy(top, bottom, stride);
        std::memcpy(bottom, row.data(), stride);
    }
}

}  // namespace shoal::gl
