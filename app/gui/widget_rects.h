// The window-pixel rectangles of the panels and of their widgets as last drawn, for
// --dump-state (docs/USER_GUIDE.md, The GUI): a test's clicks find widgets by name, and the
// layout test checks that no label, value or button is cut at the window sizes it tries.
#pragma once

#include <array>
#include <map>
#include <string>

namespace tendril::app {

struct PanelRect {
  std::array<float, 4> rect{};     // the window (x0, y0, x1, y1)
  std::array<float, 4> visible{};  // where its content is drawn (inside padding and scrollbar)
  bool scrolls = false;            // content taller than the window: a scrollbar reaches it
};

class WidgetRects {
 public:
  // The last ImGui item as `name`, in the current window (between its Begin and End).
  void Item(const std::string& name);
  // The current window as panel `name`; its later items name it as their panel.
  void Panel(const std::string& name);

  const std::map<std::string, std::array<float, 4>>& items() const { return items_; }
  const std::map<std::string, std::string>& item_panels() const { return item_panels_; }
  const std::map<std::string, PanelRect>& panels() const { return panels_; }

 private:
  std::map<std::string, std::array<float, 4>> items_;
  std::map<std::string, std::string> item_panels_;
  std::map<std::string, PanelRect> panels_;
  std::string panel_;
};

}  // namespace tendril::app
