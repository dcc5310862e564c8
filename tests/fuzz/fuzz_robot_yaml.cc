// libFuzzer: the robot file loader (with its drives and tracker keys) on arbitrary text. Bad
// input must end in ConfigError ("file:line: ..."), never in another exception or a crash.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "core/base/config_error.h"
#include "core/model/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/tendril_fuzz_robot_" + std::to_string(getpid()) + ".yaml";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    tendril::LoadRobotModel(path);
  } catch (const tendril::ConfigError&) {
  }
  return 0;
}
