// `tendril emulate prototype`: the emulated prototype on two pseudo-terminals (an NDI Aurora and
// three EPOS4 on one line) until Ctrl+C, for `tendril run --plant prototype --tracker PTY
// --motors PTY` or any other client. `tendril emulate spacenavd`: a fake SpaceMouse daemon for
// `tendril gui` (docs/TELEOP.md, The fake daemon).
#include <cmath>
#include <csignal>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "app/cli/commands.h"
#include "core/base/config_error.h"
#include "core/world/scenario.h"
#include "devices/emulator/fake_spacenavd.h"
#include "devices/emulator/prototype_emulator.h"

namespace tendril::app {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

struct EmulateOptions {
  std::string what;
  std::string robot = "prototype";
  std::string scenario;  // start the arm in this scenario's initial shape, obstacle coil on its
                         // first obstacle
  std::vector<std::string> faults;  // NAME@T: switched on T seconds after start
  double duration = 0;              // 0: until Ctrl+C
  std::string socket;               // spacenavd: where to listen
  std::string script;               // spacenavd: events to play
};

// A device fault switched on at `on_at` and, when it has a duration, off at `off_at`.
struct ScheduledFault {
  emulator::EmulatorFault fault;
  double on_at, off_at;  // off_at < 0: stays on
};

// The robot (or the scenario's) and the emulated arm's start: false on bad input (exit 2).
bool LoadEmulated(const EmulateOptions& opt, RobotModel* model,
                  emulator::PrototypeEmulatorOptions* eo) {
  try {
    *model = LoadRobotModel(opt.robot);
    if (!opt.scenario.empty()) {
      const Scenario sc = LoadScenario(opt.scenario);
      *model = sc.robot;
      if (model->num_segments() != 1) {
        std::cerr << "tendril emulate: scenario '" << sc.name
                  << "' is not for the 1-segment prototype\n";
        return false;
      }
      for (int j = 0; j < 3; ++j) eo->initial_tendons[j] = sc.initial_q[TendonIndex(0, j)];
      if (!sc.obstacles.empty()) eo->obstacle = sc.obstacles[0].center;
    }
  } catch (const ConfigError& e) {
    std::cerr << "tendril emulate: " << e.what() << "\n";
    return false;
  }
  return true;
}

// --fault NAME@T[+D] for every given spec: false with a message naming the spec and the faults.
bool ParseFaultSchedule(const std::vector<std::string>& specs,
                        std::vector<ScheduledFault>* schedule) {
  for (const auto& spec : specs) {
    const size_t at = spec.find('@');
    emulator::EmulatorFault f;
    char* end = nullptr;
    const double t = at == std::string::npos ? -1 : std::strtod(spec.c_str() + at + 1, &end);
    double d = -1;
    if (end != nullptr && *end == '+') {
      const char* ds = end + 1;
      d = std::strtod(ds, &end);
      if (end == ds || !(d > 0) || !std::isfinite(d)) d = -2;
    }
    if (at == std::string::npos || !emulator::ParseEmulatorFault(spec.substr(0, at), &f) ||
        !(t >= 0) || !std::isfinite(t) || d == -2 || *end != '\0') {
      std::string names;
      for (int i = 0; i < static_cast<int>(emulator::EmulatorFault::kCount); ++i) {
        names += std::string(names.empty() ? "" : ", ") +
                 emulator::EmulatorFaultName(static_cast<emulator::EmulatorFault>(i));
      }
      std::cerr << "tendril emulate: --fault '" << spec
                << "': expected NAME@T or NAME@T+D with a device fault (" << names << ")\n";
      return false;
    }
    schedule->push_back({f, t, d > 0 ? t + d : -1});
  }
  return true;
}

// Serves the devices until Ctrl+C or the duration, switching faults on and off on schedule.
void ServeUntilStopped(const EmulateOptions& opt, emulator::PrototypeEmulator* emu,
                       std::vector<ScheduledFault>* schedule) {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const auto t0 = std::chrono::steady_clock::now();
  while (!g_stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (ScheduledFault& s : *schedule) {
      if (s.on_at >= 0 && t >= s.on_at) {
        emu->SetFault(s.fault, true);
        std::cerr << "emulator: " << emulator::EmulatorFaultName(s.fault) << " on at " << t
                  << " s\n";
        s.on_at = -1;
      } else if (s.on_at < 0 && s.off_at >= 0 && t >= s.off_at) {
        emu->SetFault(s.fault, false);
        std::cerr << "emulator: " << emulator::EmulatorFaultName(s.fault) << " off at " << t
                  << " s\n";
        s.off_at = -1;
      }
    }
    if (opt.duration > 0 && t >= opt.duration) break;
  }
}

// The fake spacenavd at --socket, playing --script (or idle) until its end, --duration or Ctrl+C.
int RunFakeSpacenavd(const EmulateOptions& opt) {
  std::vector<emulator::ScriptEvent> events;
  std::string error;
  if (!opt.script.empty()) {
    std::ifstream f(opt.script);
    std::stringstream text;
    text << f.rdbuf();
    if (!f) {
      std::cerr << "tendril emulate: --script " << opt.script << ": cannot read\n";
      return kExitUsage;
    }
    if (!emulator::ParseSpacenavdScript(text.str(), &events, &error)) {
      std::cerr << "tendril emulate: " << opt.script << ": " << error << "\n";
      return kExitUsage;
    }
  }
  const std::string path = opt.socket.empty() ? "/tmp/tendril-spnav.sock" : opt.socket;
  emulator::FakeSpacenavd daemon;
  if (!daemon.Start(path, &error)) {
    std::cerr << "tendril emulate: " << error << "\n";
    return kExitFault;
  }
  std::cerr << "fake spacenavd on " << path << "\n  SPNAV_SOCKET=" << path
            << " tendril gui\nCtrl+C to stop.\n";
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const auto t0 = std::chrono::steady_clock::now();
  size_t next = 0;
  while (!g_stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (; next < events.size() && events[next].t <= t; ++next) {
      const emulator::ScriptEvent& e = events[next];
      if (e.kind == emulator::ScriptEvent::kMotion) {
        daemon.Motion({e.motion[0], e.motion[1], e.motion[2]},
                      {e.motion[3], e.motion[4], e.motion[5]});
      } else if (e.kind == emulator::ScriptEvent::kButton) {
        daemon.Button(e.button, e.pressed);
      } else if (e.kind == emulator::ScriptEvent::kStop) {
        daemon.Stop();
      } else if (e.kind == emulator::ScriptEvent::kStart && !daemon.Start(path, &error)) {
        std::cerr << "tendril emulate: " << error << "\n";
        return kExitFault;
      } else if (e.kind == emulator::ScriptEvent::kEnd) {
        g_stop = 1;
      }
    }
    if (opt.duration > 0 && t >= opt.duration) break;
  }
  daemon.Stop();
  return kExitOk;
}

int RunEmulate(const EmulateOptions& opt) {
  if (opt.what == "spacenavd") return RunFakeSpacenavd(opt);
  if (opt.what != "prototype") {
    std::cerr << "tendril emulate: unknown device set '" << opt.what
              << "' (prototype, spacenavd)\n";
    return kExitUsage;
  }
  RobotModel model;
  emulator::PrototypeEmulatorOptions eo;
  std::vector<ScheduledFault> schedule;
  if (!LoadEmulated(opt, &model, &eo) || !ParseFaultSchedule(opt.faults, &schedule)) {
    return kExitUsage;
  }
  emulator::PrototypeEmulator emu(model, eo);
  std::string error;
  if (!emu.Start(&error)) {
    std::cerr << "tendril emulate: " << error << "\n";
    return kExitFault;
  }
  std::cout << "{\"tracker\": \"" << emu.tracker_path() << "\", \"motors\": \"" << emu.motors_path()
            << "\"}\n"
            << std::flush;
  std::cerr << "Aurora emulator on " << emu.tracker_path() << " (9600 baud until COMM), "
            << "3 x EPOS4 (nodes " << model.drives.node_ids[0] << ", " << model.drives.node_ids[1]
            << ", " << model.drives.node_ids[2] << ") on " << emu.motors_path() << "\n"
            << "  tendril run --scenario e-prototype-line --plant prototype --tracker "
            << emu.tracker_path() << " --motors " << emu.motors_path() << "\n"
            << "Ctrl+C to stop.\n";
  ServeUntilStopped(opt, &emu, &schedule);
  emu.Stop();
  std::cerr << "emulator: served " << emu.aurora().frames_served() << " tracker frames, "
            << emu.epos().requests() << " drive requests (" << emu.epos().bad_frames()
            << " bad frames)\n";
  return kExitOk;
}

}  // namespace

void AddEmulateCommand(CLI::App& app, int* exit_code) {
  auto opt = std::make_shared<EmulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "emulate",
      "Emulate the prototype's devices on pseudo-terminals, or a SpaceMouse daemon, until Ctrl+C");
  cmd->add_option("what", opt->what, "Device set: prototype | spacenavd")->required();
  cmd->add_option("--robot", opt->robot, "Robot file with drives and tracker")
      ->capture_default_str();
  cmd->add_option("--scenario", opt->scenario,
                  "Start in this scenario's initial tendon lengths, obstacle coil on its obstacle");
  cmd->add_option("--fault", opt->faults,
                  "Switch a device fault on at NAME@T, or on for D seconds with NAME@T+D "
                  "(repeatable)");
  cmd->add_option("--duration", opt->duration, "Stop after this many seconds (0: Ctrl+C)");
  cmd->add_option("--socket", opt->socket,
                  "spacenavd: the AF_UNIX socket to serve (default /tmp/tendril-spnav.sock)");
  cmd->add_option("--script", opt->script,
                  "spacenavd: events to play, 'T motion X Y Z RX RY RZ' | 'T button B press' ...");
  cmd->callback([opt, exit_code] { *exit_code = RunEmulate(*opt); });
}

}  // namespace tendril::app
