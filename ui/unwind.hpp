// Recovery of ImGui's stacks after an exception left a panel half drawn: windows, child windows,
// tables, tab bars, trees, groups, IDs and pushed styles the panel opened are closed again, so
// that the frame can go on (ImGui 1.86's ErrorCheckEndWindowRecover ends every tab bar of the
// context, including the one the panel sits in, so it is not used here).
#pragma once

#include <imgui.h>
#include <imgui_internal.h>

namespace shoal {

// Where the current ImGui frame stands, to unwind back to.
struct DrawMark {
    int windows = 0;
    ImGuiTable* table = nullptr;
    int tab_bars = 0;
    int tree_depth = 0;
    int ids = 0;
    int item_widths = 0, text_wraps = 0;
    ImGuiStackSizes stacks;
};

DrawMark mark_draw();
// Closes whatever was opened since `mark` (in the same frame, on the same window).
void unwind_draw(const DrawMark& mark);

}  // namespace shoal
