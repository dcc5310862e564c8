# The interactive window: GLFW + ImGui panels, picking and dragging, the worker's UI side.
tendril_layer(tendril_gui STATIC DEPS tendril_scene tendril_worker tendril_teleop tendril_input
              tendril_interface)
