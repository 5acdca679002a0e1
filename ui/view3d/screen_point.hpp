// A projected point (camera.hpp) as ImGui draws it.
#pragma once

#include <imgui.h>

#include "ui/view3d/camera.hpp"

namespace shoal::view3d {

inline ImVec2 to_imvec(const ScreenPoint& p) {
    return ImVec2(static_cast<float>(p.x), static_cast<float>(p.y));
}

}  // namespace shoal::view3d
