// Runs the `tendril` binary under test as a user would, for the CLI test suites.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace tendril::cli_testing {

struct Result {
  int code;         // exit code
  std::string out;  // stdout with stderr folded in
};

// `env_prefix` goes before the binary (e.g. "env -u DISPLAY ").
inline Result RunTendril(const std::string& args, const std::string& env_prefix = "") {
  const std::string cmd = env_prefix + TENDRIL_BINARY + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  if (!p) return {-1, "popen failed: " + cmd};
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

}  // namespace tendril::cli_testing
