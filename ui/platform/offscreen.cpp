#include "ui/platform/offscreen.hpp"

#include <GL/osmesa.h>
#include <backends/imgui_impl_opengl3.h>
#include <dlfcn.h>
#include <imgui.h>

#include <exception>
#include <stdexcept>
#include <string>

#include "ui/console.hpp"
#include "ui/platform/gl.hpp"
#include "ui/theme.hpp"
#include "ui/unwind.hpp"

namespace shoal {

namespace {

// The few OSMesa entry points, resolved once from the library opened at run time; the
// declarations of <GL/osmesa.h> give their types and are never linked.
struct OsMesa {
    decltype(&OSMesaCreateContextAttribs) create = nullptr;
    decltype(&OSMesaMakeCurrent) make_current = nullptr;
    decltype(&OSMesaDestroyContext) destroy = nullptr;
    decltype(&OSMesaGetProcAddress) get_proc = nullptr;
};

template <class F>
void resolve(void* library, const char* name, F& out) {
    out = reinterpret_cast<F>(dlsym(library, name));
    if (!out) throw std::runtime_error(std::string("libOSMesa.so.8 has no ") + name);
}

const OsMesa& osmesa() {
    static const OsMesa api = [] {
        // Kept open for the life of the process: llvmpipe's threads outlive any one context.
        void* library = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_LOCAL);
        if (!library) {
            throw std::runtime_error(
                std::string("off-screen rendering needs libOSMesa.so.8 (Debian: libosmesa6): ") +
                dlerror());
        }
        OsMesa a;
        resolve(library, "OSMesaCreateContextAttribs", a.create);
        resolve(library, "OSMesaMakeCurrent", a.make_current);
        resolve(library, "OSMesaDestroyContext", a.destroy);
        resolve(library, "OSMesaGetProcAddress", a.get_proc);
        return a;
    }();
    return api;
}

gl::Proc osmesa_proc(const char* name) {
    return reinterpret_cast<gl::Proc>(osmesa().get_proc(name));
}

}  // namespace

OffscreenRenderer::OffscreenRenderer(int width, int height) : width_(width), height_(height) {
    if (width < 1 || height < 1)
        throw std::invalid_argument("an off-screen image needs a positive size");
    buffer_.resize(static_cast<std::size_t>(width) * height * 4);
    const OsMesa& api = osmesa();
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              0,
                              OSMESA_STENCIL_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              3,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              3,
                              0};
    osmesa_ = api.create(attributes, nullptr);
    if (!osmesa_) throw std::runtime_error("OSMesa refused an OpenGL 3.3 core context");
    make_current();
    if (!gl::load(&osmesa_proc)) {
        api.destroy(static_cast<OSMesaContext>(osmesa_));
        throw std::runtime_error("OSMesa's OpenGL lacks functions the ImGui backend needs");
    }
    ImGuiContext* previous = ImGui::GetCurrentContext();
    imgui_ = ImGui::CreateContext();
    ImGui::SetCurrentContext(imgui_);
    configure_imgui();
    ImGuiIO& io = ImGui::GetIO();
    io.BackendPlatformName = "shoal_offscreen";
    // No platform backend: keys are their own ImGuiKey_ index, so tests press
    // io.KeysDown[ImGuiKey_Enter].
    for (int k = 0; k < ImGuiKey_COUNT; ++k) io.KeyMap[k] = k;
    ImGui_ImplOpenGL3_Init(kGlslVersion);
    if (previous) ImGui::SetCurrentContext(previous);
}

OffscreenRenderer::~OffscreenRenderer() {
    make_current();
    ImGui::SetCurrentContext(imgui_);
    ImGui_ImplOpenGL3_Shutdown();
    ImGui::DestroyContext(imgui_);
    osmesa().destroy(static_cast<OSMesaContext>(osmesa_));
}

void OffscreenRenderer::make_current() const {
    if (!osmesa().make_current(static_cast<OSMesaContext>(osmesa_),
                               const_cast<unsigned char*>(buffer_.data()), GL_UNSIGNED_BYTE, width_,
                               height_)) {
        throw std::runtime_error("OSMesa could not bind its context");
    }
}

void OffscreenRenderer::frame(const std::function<void()>& draw) {
    make_current();
    ImGui::SetCurrentContext(imgui_);
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(static_cast<float>(width_), static_cast<float>(height_));
    io.DeltaTime =
        1.0f / 60.0f;  // fixed, so that a snapshot does not depend on how fast it was drawn
    ImGui_ImplOpenGL3_NewFrame();
    ImGui::NewFrame();
    const DrawMark mark = mark_draw();
    std::exception_ptr failure;
    try {
        draw();
    } catch (...) {
        // Closes what the throw left open, so that the frame ends and the context takes the
        // next; the caller hears of it (the web console counts it, a test fails on it).
        unwind_draw(mark);
        failure = std::current_exception();
    }
    ImGui::Render();
    const ImVec4 clear = clear_colour();
    gl::begin_frame(width_, height_, clear.x, clear.y, clear.z);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (failure) std::rethrow_exception(failure);
}

void OffscreenRenderer::frame(Console& console) {
    frame([&] { console.frame(); });
}

void OffscreenRenderer::resize(int width, int height) {
    if (width < 1 || height < 1)
        throw std::invalid_argument("an off-screen image needs a positive size");
    width_ = width;
    height_ = height;
    buffer_.assign(static_cast<std::size_t>(width) * height * 4,
                   0);  // bound by the next make_current
}

Image OffscreenRenderer::read() const {
    Image image;
    read_into(image);
    return image;
}

void OffscreenRenderer::read_into(Image& image) const {
    make_current();
    image.width = width_;
    image.height = height_;
    image.rgba.resize(static_cast<std::size_t>(width_) * height_ * 4);
    gl::read_rgba(width_, height_, image.rgba.data());
}

Image render_offscreen(Console& console, int width, int height, int frames) {
    OffscreenRenderer renderer(width, height);
    for (int k = 0; k < frames; ++k) renderer.frame(console);
    return renderer.read();
}

}  // namespace shoal
