#include "core/teleop/device_mapping.h"

#include <algorithm>
#include <cmath>

namespace tendril::teleop {
namespace {

double Finite(float v) {
  return std::isfinite(v) ? std::clamp(static_cast<double>(v), -1.0, 1.0) : 0;
}

}  // namespace

Vec3 GamepadAxes(const GamepadInput& pad) {
  using A = GamepadInput;
  // Triggers rest at -1: 0 released, 1 fully pulled.
  const double rt = 0.5 * (Finite(pad.axes[A::kRightTrigger]) + 1);
  const double lt = 0.5 * (Finite(pad.axes[A::kLeftTrigger]) + 1);
  const double away = std::clamp(-Finite(pad.axes[A::kRightY]) + rt - lt, -1.0, 1.0);
  return Vec3(Finite(pad.axes[A::kLeftX]), -Finite(pad.axes[A::kLeftY]), -away);
}

Vec3 JogAxes(const JogKeys& k) {
  return Vec3((k.right ? 1 : 0) - (k.left ? 1 : 0), (k.up ? 1 : 0) - (k.down ? 1 : 0),
              (k.toward ? 1 : 0) - (k.away ? 1 : 0));
}

}  // namespace tendril::teleop
