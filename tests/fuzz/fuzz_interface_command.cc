// libFuzzer: the network interface's command parser (app/interface/command_parser.h) on
// arbitrary bytes. Every input ends in a parsed command or an error message, never in an
// exception or a crash, and a parsed command's numbers are finite and in range.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "app/interface/command_parser.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tendril::app::ParsedCommand c;
  std::string error;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (!tendril::app::ParseCommand(text, &c, &error)) {
    if (error.empty()) std::abort();  // every refusal says why
    return 0;
  }
  const double limits[] = {c.position.cwiseAbs().maxCoeff() - tendril::app::kMaxPositionM,
                           c.center.cwiseAbs().maxCoeff() - tendril::app::kMaxPositionM,
                           c.linear.cwiseAbs().maxCoeff() - tendril::app::kMaxSpeedMps,
                           c.velocity.cwiseAbs().maxCoeff() - tendril::app::kMaxSpeedMps};
  for (double d : limits) {
    if (!(d <= 0)) std::abort();
  }
  if (!(c.ttl > 0 && c.ttl <= tendril::app::kMaxTwistTtlS)) std::abort();
  for (const tendril::app::ParamEdit& e : c.params) {
    if (!std::isfinite(e.value)) std::abort();
  }
  return 0;
}
