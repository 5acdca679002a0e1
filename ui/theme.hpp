// The console's look: font, ImGui style and the colours every panel shares (one colour per
// follower everywhere: view, plots, raster, tables).
#pragma once

#include <imgui.h>

namespace shoal {

// GLSL version for the OpenGL3 backend: both platforms ask for a 3.3 core context.
inline constexpr const char* kGlslVersion = "#version 330 core";

// Sets fonts (DejaVu Sans with Greek, arrows and math symbols when the system has it, ImGui's
// built-in font otherwise), the style, and no imgui.ini (the layout is fixed, nothing to keep).
void configure_imgui();  // on the current ImGui context

ImVec4 clear_colour();                // also the tiled windows' background (they draw none)
ImU32 follower_colour(int follower);  // 0-based, cycles through ten
// A follower's colour where it is drawn alone: its own in a fleet of kFewFollowers or fewer,
// else its place in the selection's (so that eight picked out of thousands never share one).
ImU32 follower_colour(int follower, int followers, int place_in_selection);
ImU32 fleet_colour();  // the fleet band, and a large fleet's unselected vehicles
ImU32 leader_colour();
ImU32 slot_colour();  // target slots p0 + o_i
// The leader's planned path, ahead of it and behind (its flown trail is leader_colour()).
ImU32 planned_path_colour(int alpha);
ImU32 link_colour();
ImU32 flash_colour();  // a link while an event message crosses it
ImU32 error_colour();
ImU32 ok_colour();
ImU32 muted_colour();  // secondary text, grid lines
ImVec4 as_vec4(ImU32 colour);
ImU32 with_alpha(ImU32 colour, int alpha);  // the colour with its alpha replaced (0-255)

// A fleet this small is drawn whole in the top and the 3-D views (every slot, trail, label and
// link); a larger one shows vehicles as triangles only where they are at least this many pixels
// apart, points elsewhere.
inline constexpr int kFleetDrawnWhole = 64;

}  // namespace shoal
