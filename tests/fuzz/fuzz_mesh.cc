// libFuzzer: the mesh loading path (assimp behind LoadTriangleMesh) on arbitrary bytes as an
// .obj file (the format of the repository's assets). Bad input must end in ConfigError, never in
// another exception, a crash or a hang.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/base/config_error.h"
#include "core/world/obstacle_files.h"
#include "tests/fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = tendril::fuzz::WriteInput(data, size, ".obj");
  if (path.empty()) return 0;
  try {
    tendril::LoadTriangleMesh(path, 1.0);
  } catch (const tendril::ConfigError&) {
  }
  return 0;
}
