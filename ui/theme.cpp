#include "ui/theme.hpp"

#include <filesystem>

#include "ui/selection.hpp"

namespace shoal {

namespace {

constexpr const char* kFontPath =
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";  // fonts-dejavu-core
constexpr float kFontSize = 14.0f;

// Latin-1, Greek (theta, psi, lambda, kappa, ...), punctuation (the double bar of norms),
// subscripts, arrows, math operators (infinity, <=), geometric shapes (play), dingbats (ticks).
constexpr ImWchar kGlyphRanges[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x2000, 0x206F,
                                    0x2070, 0x209F, 0x2190, 0x21FF, 0x2200, 0x22FF,
                                    0x25A0, 0x25FF, 0x2700, 0x27BF, 0};

constexpr ImU32 kFollowers[] = {
    IM_COL32(76, 155, 232, 255),  IM_COL32(242, 142, 43, 255),  IM_COL32(89, 195, 106, 255),
    IM_COL32(225, 87, 89, 255),   IM_COL32(176, 122, 225, 255), IM_COL32(237, 201, 72, 255),
    IM_COL32(255, 157, 167, 255), IM_COL32(118, 183, 178, 255), IM_COL32(156, 117, 95, 255),
    IM_COL32(186, 176, 172, 255),
};

}  // namespace

void configure_imgui() {
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.LogFilename = nullptr;
    std::error_code error;
    if (std::filesystem::exists(kFontPath, error)) {
        ImFontConfig config;
        config.OversampleH = 2;
        config.OversampleV = 1;
        io.Fonts->AddFontFromFileTTF(kFontPath, kFontSize, &config, kGlyphRanges);
    } else {
        io.Fonts->AddFontDefault();
    }

    ImGui::StyleColorsDark();
    ImGuiStyle& style = ImGui::GetStyle();
    style.WindowRounding = 0.0f;
    style.FrameRounding = 2.0f;
    style.WindowPadding = ImVec2(6, 5);
    style.FramePadding = ImVec2(5, 2);
    style.ItemSpacing = ImVec2(6, 3);
    style.ItemInnerSpacing = ImVec2(4, 3);
    style.CellPadding = ImVec2(3, 1);
    style.IndentSpacing = 12.0f;
    style.ScrollbarSize = 11.0f;
    style.WindowBorderSize = 1.0f;
    ImVec4* c = style.Colors;
    // The tiled windows draw no background of their own: the frame is cleared to this colour
    // instead, which costs a software rasteriser a memset rather than shading every pixel.
    c[ImGuiCol_WindowBg] = clear_colour();
    c[ImGuiCol_ChildBg] = ImVec4(0, 0, 0, 0);
    c[ImGuiCol_TitleBg] = ImVec4(0.11f, 0.19f, 0.30f, 1.0f);
    c[ImGuiCol_TitleBgActive] = ImVec4(0.11f, 0.19f, 0.30f, 1.0f);
    c[ImGuiCol_TitleBgCollapsed] = ImVec4(0.11f, 0.19f, 0.30f, 1.0f);
    c[ImGuiCol_Border] = ImVec4(0.22f, 0.27f, 0.33f, 1.0f);
}

ImVec4 clear_colour() {
    return ImVec4(0.075f, 0.090f, 0.110f, 1.0f);
}

ImU32 follower_colour(int follower) {
    const int k = static_cast<int>(std::size(kFollowers));
    return kFollowers[((follower % k) + k) % k];
}

ImU32 follower_colour(int follower, int followers, int place_in_selection) {
    if (followers <= kFewFollowers || place_in_selection < 0) return follower_colour(follower);
    return follower_colour(place_in_selection);
}

ImU32 fleet_colour() {
    return IM_COL32(150, 178, 210, 255);
}

ImU32 leader_colour() {
    return IM_COL32(240, 240, 240, 255);
}
ImU32 planned_path_colour(int alpha) {
    return IM_COL32(110, 190, 255, alpha);
}
ImU32 slot_colour() {
    return IM_COL32(200, 200, 200, 150);
}
ImU32 link_colour() {
    return IM_COL32(120, 135, 150, 110);
}
ImU32 flash_colour() {
    return IM_COL32(255, 236, 120, 255);
}
ImU32 error_colour() {
    return IM_COL32(255, 96, 96, 255);
}
ImU32 ok_colour() {
    return IM_COL32(110, 210, 120, 255);
}
ImU32 muted_colour() {
    return IM_COL32(140, 150, 160, 255);
}
ImVec4 as_vec4(ImU32 colour) {
    return ImGui::ColorConvertU32ToFloat4(colour);
}

ImU32 with_alpha(ImU32 colour, int alpha) {
    return (colour & ~IM_COL32_A_MASK) | (static_cast<ImU32>(alpha) << IM_COL32_A_SHIFT);
}

}  // namespace shoal
