#include "app/cli/cli_bench_teleop.h"

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "app/gui/teleop_input.h"
#include "app/worker/planner_worker.h"
#include "core/base/config_error.h"
#include "core/base/exit_codes.h"
#include "core/world/scenario.h"
#include "devices/emulator/fake_spacenavd.h"
#include "devices/input/spacemouse.h"

namespace tendril::app {
namespace {

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

}  // namespace

int TeleopLatencyBench(int events, bool json) {
  if (events < 10 || events > 100000) {
    std::cerr << "tendril bench: --teleop takes 10..100000 events, got " << events << "\n";
    return kExitUsage;
  }
  Scenario sc;
  try {
    sc = LoadScenario("a1-moving-obstacles");
  } catch (const ConfigError& e) {
    std::cerr << "tendril bench: " << e.what() << "\n";
    return kExitFault;
  }
  const char* tmp = getenv("TMPDIR");
  std::string dir = std::string(tmp && *tmp ? tmp : "/tmp") + "/tendril-teleop-XXXXXX";
  if (!mkdtemp(dir.data())) {
    std::cerr << "tendril bench: cannot make a folder under " << dir << "\n";
    return kExitFault;
  }
  const std::string socket = dir + "/spnav.sock";
  setenv("SPNAV_SOCKET", socket.c_str(), 1);
  emulator::FakeSpacenavd daemon;
  std::string error;
  PlannerWorker worker(sc, WorkerOptions());
  if (!daemon.Start(socket, &error) || !worker.Start(&error)) {
    std::cerr << "tendril bench: " << error << "\n";
    rmdir(dir.c_str());
    return kExitFault;
  }
  int result = kExitOk;
  std::vector<double> latency_ms;
  {
    TeleopInput teleop;
    teleop.SetSubmit([&worker](const Vec3& target) {
      worker.Submit([&target](WorkerCommand* c) {
        TargetMotion t;
        t.mode = TargetMode::kStatic;
        t.position = target;
        c->target = t;
        c->drag = true;
      });
    });
    // One "frame" for the frames and bound, then only device events move the target.
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (!teleop.view().spacemouse_connected && std::chrono::steady_clock::now() < until) {
      std::shared_ptr<const Snapshot> s = worker.Latest();
      teleop.Update(nullptr, false, ViewProjection(), *s, s->target);
      std::this_thread::sleep_for(std::chrono::milliseconds(16));
    }
    std::shared_ptr<const Snapshot> s = worker.Latest();
    teleop.Update(nullptr, false, ViewProjection(), *s, s->target);
    daemon.Motion({193, 0, 0}, {0, 0, 0});  // starts the motion where the target is
    std::this_thread::sleep_for(std::chrono::milliseconds(16));
    int lost = 0;
    for (int i = 0; i < events && result == kExitOk; ++i) {
      const Vec3 before = worker.Latest()->target;
      const double t_send = input::SteadyNow();
      daemon.Motion({193, 0, 0}, {0, 0, 0});
      double seen = -1;
      while (input::SteadyNow() - t_send < 0.2) {
        if (worker.Latest()->target != before) {
          seen = input::SteadyNow();
          break;
        }
        std::this_thread::sleep_for(std::chrono::microseconds(50));
      }
      if (seen < 0 && ++lost > events / 100 + 1) {
        std::cerr << "tendril bench: " << lost << " events never reached the planner\n";
        result = kExitFault;
      }
      if (seen >= 0) latency_ms.push_back(1e3 * (seen - t_send));
      std::this_thread::sleep_for(std::chrono::milliseconds(16));
    }
  }
  worker.Stop();
  daemon.Stop();
  rmdir(dir.c_str());
  if (result != kExitOk) return result;
  const double p50 = Percentile(latency_ms, 0.5), p99 = Percentile(latency_ms, 0.99);
  const double pmax = Percentile(latency_ms, 1.0);
  if (json) {
    std::printf(
        "{\"events\": %zu, \"latency_ms\": {\"p50\": %.3f, \"p99\": %.3f, \"max\": %.3f}}\n",
        latency_ms.size(), p50, p99, pmax);
  } else {
    std::printf("SpaceMouse event -> planner state with the new target, %zu events:\n",
                latency_ms.size());
    std::printf("  median %.2f ms   p99 %.2f ms   max %.2f ms\n", p50, p99, pmax);
  }
  return kExitOk;
}

}  // namespace tendril::app
