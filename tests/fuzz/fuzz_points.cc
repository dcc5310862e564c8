// libFuzzer: the .xyz and ASCII .ply point readers (the first byte picks which) on arbitrary
// bytes. Bad input must end in ConfigError, never in another exception, a crash or a hang.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/base/config_error.h"
#include "core/world/obstacle_files.h"
#include "tests/fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string path =
      tendril::fuzz::WriteInput(data + 1, size - 1, (data[0] & 1) ? ".ply" : ".xyz");
  if (path.empty()) return 0;
  try {
    tendril::LoadPointFile(path, 4096);
  } catch (const tendril::ConfigError&) {
  }
  return 0;
}
