#include "ui/unwind.hpp"

namespace shoal {

namespace {

// What one window's scopes go back to.
struct Targets {
    int tree_depth, ids, item_widths, text_wraps;
    const ImGuiStackSizes* stacks;
};

void pop_stacks(ImGuiContext& g, const ImGuiStackSizes& to) {
    while (g.DisabledStackSize > to.SizeOfDisabledStack) ImGui::EndDisabled();
    while (g.ItemFlagsStack.Size > to.SizeOfItemFlagsStack) ImGui::PopItemFlag();
    while (g.GroupStack.Size > to.SizeOfGroupStack) ImGui::EndGroup();
    while (g.ColorStack.Size > to.SizeOfColorStack) ImGui::PopStyleColor();
    while (g.StyleVarStack.Size > to.SizeOfStyleVarStack) ImGui::PopStyleVar();
    while (g.FocusScopeStack.Size > to.SizeOfFocusScopeStack) ImGui::PopFocusScope();
    while (g.FontStack.Size > to.SizeOfFontStack) ImGui::PopFont();
}

// IDs pushed on the current window after `id` was (EndTable and EndTabBar pop their own, and
// refuse to find another on top).
void pop_ids_to(ImGuiWindow* w, ImGuiID id) {
    while (w->IDStack.Size > 1 && w->IDStack.back() != id) ImGui::PopID();
}

// The current window's scopes back to `to`. Tables and tab bars are closed only while they are
// this window's (a table with a scrolling body is a child window of its own: EndTable closes
// it), after what was pushed inside them is popped.
void close_scopes(ImGuiContext& g, const DrawMark& mark, const Targets& to) {
    for (;;) {
        ImGuiWindow* w = g.CurrentWindow;
        ImGuiTable* table = g.CurrentTable;
        if (table != nullptr && table != mark.table &&
            (table->OuterWindow == w || table->InnerWindow == w)) {
            while (w->DC.TreeDepth > 0 && w->DC.TreeDepth > to.tree_depth) ImGui::TreePop();
            pop_ids_to(w, table->ID + static_cast<ImGuiID>(table->InstanceCurrent));
            pop_stacks(g, *to.stacks);
            ImGui::EndTable();
            continue;
        }
        ImGuiTabBar* bar = g.CurrentTabBar;
        // A tab bar is this window's when its ID is on this window's ID stack (BeginTabBar pushes
        // it).
        if (bar != nullptr && g.CurrentTabBarStack.Size > mark.tab_bars &&
            w->IDStack.contains(bar->ID)) {
            pop_ids_to(w, bar->ID);
            pop_stacks(g, *to.stacks);
            ImGui::EndTabBar();
            continue;
        }
        break;
    }
    ImGuiWindow* w = g.CurrentWindow;
    while (w->DC.TreeDepth > to.tree_depth) ImGui::TreePop();
    while (w->IDStack.Size > to.ids) ImGui::PopID();
    pop_stacks(g, *to.stacks);
    while (w->DC.ItemWidthStack.Size > to.item_widths) ImGui::PopItemWidth();
    while (w->DC.TextWrapPosStack.Size > to.text_wraps) ImGui::PopTextWrapPos();
}

}  // namespace

DrawMark mark_draw() {
    ImGuiContext& g = *ImGui::GetCurrentContext();
    DrawMark m;
    m.windows = g.CurrentWindowStack.Size;
    m.table = g.CurrentTable;
    m.tab_bars = g.CurrentTabBarStack.Size;
    m.tree_depth = g.CurrentWindow->DC.TreeDepth;
    m.ids = g.CurrentWindow->IDStack.Size;
    m.item_widths = g.CurrentWindow->DC.ItemWidthStack.Size;
    m.text_wraps = g.CurrentWindow->DC.TextWrapPosStack.Size;
    m.stacks.SetToCurrentState();
    return m;
}

void unwind_draw(const DrawMark& mark) {
    ImGuiContext& g = *ImGui::GetCurrentContext();
    while (g.CurrentWindowStack.Size > mark.windows) {
        const int windows = g.CurrentWindowStack.Size;
        // Every window starts with its own ID and empty item-width and wrap stacks (ImGui::Begin).
        const Targets own{0, 1, 0, 0, &g.CurrentWindowStack.back().StackSizesOnBegin};
        close_scopes(g, mark, own);
        if (g.CurrentWindowStack.Size < windows)
            continue;  // EndTable closed a scrolling table's body
        if (g.CurrentWindow->Flags & ImGuiWindowFlags_ChildWindow) {
            ImGui::EndChild();
        } else {
            ImGui::End();  // windows, tooltips and popups alike (End pops the popup stack)
        }
    }
    close_scopes(
        g, mark,
        Targets{mark.tree_depth, mark.ids, mark.item_widths, mark.text_wraps, &mark.stacks});
}

}  // namespace shoal
