// The GUI's Interface window (docs/INTERFACE.md): what the network interface of `tendril gui
// --listen` is doing, from its status: address, clients seen, commands per second, the age of
// the last command, the twist watchdog's state and the last errors.
#pragma once

#include "app/gui/widget_rects.h"
#include "app/interface/interface_server.h"

namespace tendril::app {

// Draws the window at the bottom left of a `width` x `height` frame (first use; it can be
// moved), naming it and its lines in `rects` (panel "interface", items "interface-*") for
// --dump-state. Call between the ImGui frame's begin and end.
void DrawInterfaceWindow(const InterfaceStatus& status, int width, int height, WidgetRects* rects);

}  // namespace tendril::app
