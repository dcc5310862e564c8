// Processes of the GUI end-to-end suites: the app and Xvfb spawned with their own environment,
// waits with timeouts, a free X display, and the app's state dump (--dump-state) read back.
#pragma once

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace tendril::gui_testing {

inline bool Have(const std::string& tool) {
  return std::system(("command -v " + tool + " >/dev/null 2>&1").c_str()) == 0;
}

inline bool Exists(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}

// fork + exec with extra environment; returns the child's pid.
inline pid_t Spawn(const std::vector<std::string>& argv, const std::vector<std::string>& env,
                   const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    for (const std::string& e : env) putenv(const_cast<char*>(e.c_str()));
    if (!log.empty()) {
      freopen(log.c_str(), "w", stderr);
      freopen(log.c_str(), "a", stdout);
    }
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
  return pid;
}

// Waits for `pid` up to `timeout`; returns its exit code, or -1 (killed) on timeout.
inline int WaitExit(pid_t pid, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (std::chrono::steady_clock::now() < end) {
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -2;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

inline bool WaitUntil(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return pred();
}

inline YAML::Node ReadState(const std::string& path) {
  try {
    return YAML::LoadFile(path);  // JSON is YAML
  } catch (const std::exception&) {
    return YAML::Node();
  }
}

// A free display number: no socket and no lock file; from TENDRIL_E2E_DISPLAY if set (to keep
// parallel runs of several checkouts apart). Empty when none of 70 is free.
inline std::string FreeDisplay() {
  const char* first = std::getenv("TENDRIL_E2E_DISPLAY");
  const int from = first ? std::atoi(first) : 91;
  for (int n = from; n < from + 70; ++n) {
    if (!Exists("/tmp/.X11-unix/X" + std::to_string(n)) &&
        !Exists("/tmp/.X" + std::to_string(n) + "-lock")) {
      return ":" + std::to_string(n);
    }
  }
  return "";
}

inline std::string DisplaySocket(const std::string& display) {
  return "/tmp/.X11-unix/X" + display.substr(1);
}

}  // namespace tendril::gui_testing
