// Names for widgets, so that tests (and scripted input, such as a remote click on the headless
// console) find a checkbox or a field by what it is rather than by pixel: a panel calls
// locate("topology.a[0][2]") right after drawing the widget, and the console keeps where it was
// drawn in its last frame.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "ui/layout.hpp"

namespace shoal {

class WidgetLocator {
  public:
    std::optional<Rect> find(std::string_view name) const;
    const std::map<std::string, Rect, std::less<>>& all() const { return rects_; }

    // Collects the names given while one frame of a console is drawn on this thread.
    class Frame {
      public:
        explicit Frame(WidgetLocator& locator);
        ~Frame();
        Frame(const Frame&) = delete;
        Frame& operator=(const Frame&) = delete;

      private:
        WidgetLocator* previous_;
    };

  private:
    friend void locate(std::string_view name, const Rect& rect);
    std::map<std::string, Rect, std::less<>> rects_;
};

// Names the last ImGui item drawn, or a rectangle a panel drew by hand (outside a console frame:
// does nothing).
void locate(std::string_view name);
void locate(std::string_view name, const Rect& rect);

}  // namespace shoal
