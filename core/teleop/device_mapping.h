// How each input device's raw reading becomes a teleop sample (docs/TELEOP.md, Devices), as plain
// functions so that the mappings are tested without a device: a gamepad in GLFW's standard
// layout, held jog keys, a SpaceMouse's cap. All give deflections in the view frame's convention
// (x right, y up, z toward the viewer).
#pragma once

#include <array>

#include "core/base/types.h"

namespace tendril::teleop {

// A gamepad in the standard mapping (GLFW's gamepad API): axes in [-1, 1] with the sticks' y
// DOWN-positive as GLFW gives them and the triggers -1 when released; buttons pressed or not.
struct GamepadInput {
  enum Axis { kLeftX, kLeftY, kRightX, kRightY, kLeftTrigger, kRightTrigger, kNumAxes };
  enum Button {
    kA,
    kB,
    kX,
    kY,
    kLeftBumper,
    kRightBumper,
    kBack,
    kStart,
    kGuide,
    kLeftThumb,
    kRightThumb,
    kDpadUp,
    kDpadRight,
    kDpadDown,
    kDpadLeft,
    kNumButtons
  };
  std::array<float, kNumAxes> axes{};
  std::array<bool, kNumButtons> buttons{};
};

// Left stick: x right, y up on the screen; right stick up (or the right trigger, less the left):
// away from the viewer. The clutch is the left bumper (hold to move), Start is HOLD.
Vec3 GamepadAxes(const GamepadInput& pad);
inline bool GamepadClutch(const GamepadInput& pad) {
  return pad.buttons[GamepadInput::kLeftBumper];
}
inline bool GamepadHold(const GamepadInput& pad) { return pad.buttons[GamepadInput::kStart]; }

// Jog keys held now (J/L left/right, I/K up/down, U away from the viewer, O toward): full
// deflection along each, opposite keys cancel.
struct JogKeys {
  bool left = false, right = false, up = false, down = false, away = false, toward = false;
};
Vec3 JogAxes(const JogKeys& keys);

}  // namespace tendril::teleop
