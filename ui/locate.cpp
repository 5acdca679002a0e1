#include "ui/locate.hpp"

#include <imgui.h>

namespace shoal {

namespace {
thread_local WidgetLocator* current = nullptr;
}

std::optional<Rect> WidgetLocator::find(std::string_view name) const {
    const auto it = rects_.find(name);
    if (it == rects_.end()) return std::nullopt;
    return it->second;
}

WidgetLocator::Frame::Frame(WidgetLocator& locator) : previous_(current) {
    locator.rects_.clear();
    current = &locator;
}

WidgetLocator::Frame::~Frame() {
    current = previous_;
}

void locate(std::string_view name) {
    locate(name, Rect{ImGui::GetItemRectMin(), ImGui::GetItemRectMax()});
}

void locate(std::string_view name, const Rect& rect) {
    if (current) current->rects_.insert_or_assign(std::string(name), rect);
}

}  // namespace shoal
