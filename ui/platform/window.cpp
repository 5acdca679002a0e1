#include "ui/platform/window.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#define GLFW_INCLUDE_NONE  // GL comes through ui/platform/gl.hpp's table, not <GL/gl.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include "ui/console.hpp"
#include "ui/platform/gl.hpp"
#include "ui/theme.hpp"
#include "ui/unwind.hpp"

namespace shoal {

namespace {

std::string glfw_error() {
    const char* text = nullptr;
    glfwGetError(&text);
    return text ? text : "unknown GLFW error";
}

gl::Proc glfw_proc(const char* name) {
    return glfwGetProcAddress(name);
}

double percentile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
}

}  // namespace

WindowStats run_window(Console& console, const WindowOptions& options) {
    if (!glfwInit()) throw NoDisplay(glfw_error());
    // Everything made below is released on every path out, in reverse order.
    struct Cleanup {
        GLFWwindow* window = nullptr;
        ImGuiContext* imgui = nullptr;
        bool glfw_backend = false, gl_backend = false;
        ~Cleanup() {
            if (gl_backend) ImGui_ImplOpenGL3_Shutdown();
            if (glfw_backend) ImGui_ImplGlfw_Shutdown();
            if (imgui) ImGui::DestroyContext(imgui);
            if (window) glfwDestroyWindow(window);
            glfwTerminate();
        }
    } made;

    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    made.window =
        glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
    if (!made.window)
        throw std::runtime_error("cannot open a window with OpenGL 3.3 core: " + glfw_error());
    glfwMakeContextCurrent(made.window);
    glfwSwapInterval(options.vsync ? 1 : 0);
    if (!gl::load(&glfw_proc))
        throw std::runtime_error("the window's OpenGL lacks functions the ImGui backend needs");

    made.imgui = ImGui::CreateContext();
    ImGui::SetCurrentContext(made.imgui);
    configure_imgui();
    made.glfw_backend = ImGui_ImplGlfw_InitForOpenGL(made.window, true);
    made.gl_backend = ImGui_ImplOpenGL3_Init(kGlslVersion);
    if (!made.glfw_backend || !made.gl_backend)
        throw std::runtime_error("the ImGui backends did not start");

    std::vector<double> times;
    WindowStats stats;
    while (!glfwWindowShouldClose(made.window) &&
           (options.max_frames <= 0 || stats.frames < options.max_frames) &&
           !(options.close && options.close->load())) {
        const auto start = std::chrono::steady_clock::now();
        glfwPollEvents();
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        const DrawMark mark = mark_draw();
        try {
            console.frame();
        } catch (const std::exception& e) {
            // A frame that throws is closed where it stopped and shown; the window goes on.
            unwind_draw(mark);
            std::fprintf(stderr, "shoal console: a frame failed: %s\n", e.what());
        }
        ImGui::Render();
        int width = 0, height = 0;
        glfwGetFramebufferSize(made.window, &width, &height);
        const ImVec4 clear = clear_colour();
        gl::begin_frame(width, height, clear.x, clear.y, clear.z);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        glfwSwapBuffers(made.window);
        times.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count());
        ++stats.frames;
    }
    if (!times.empty()) {
        double sum = 0;
        for (const double t : times) sum += t;
        stats.mean_ms = sum / static_cast<double>(times.size());
        stats.p50_ms = percentile(times, 0.5);
        stats.p95_ms = percentile(times, 0.95);
    }
    return stats;
}

}  // namespace shoal
