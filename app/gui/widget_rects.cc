#include "app/gui/widget_rects.h"

#include <imgui.h>
#include <imgui_internal.h>

namespace tendril::app {

void WidgetRects::Item(const std::string& name) {
  const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
  items_[name] = {lo.x, lo.y, hi.x, hi.y};
  item_panels_[name] = panel_;
}

void WidgetRects::Panel(const std::string& name) {
  panel_ = name;
  const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  PanelRect& p = panels_[name];
  p.rect = {pos.x, pos.y, pos.x + size.x, pos.y + size.y};
  // What ImGui clips the window's content to: anything beyond it is cut.
  const ImRect clip = ImGui::GetCurrentWindow()->InnerClipRect;
  p.visible = {clip.Min.x, clip.Min.y, clip.Max.x, clip.Max.y};
  p.scrolls = ImGui::GetScrollMaxY() > 0;
}

}  // namespace tendril::app
