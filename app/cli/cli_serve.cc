// `tendril serve --scenario S [--plant sim|emulator|prototype] [--listen HOST:PORT]`: the planner
// worker without a window, commandable and observable over the network interface
// (docs/INTERFACE.md) until SIGINT or SIGTERM, which HOLD the arm, close the recording and exit 0.
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include "app/cli/commands.h"
#include "app/interface/curve_keys.h"
#include "app/interface/interface_server.h"
#include "app/worker/planner_worker.h"
#include "core/base/config_error.h"
#include "core/world/scenario.h"

namespace tendril::app {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

struct ServeOptions {
  std::string scenario = "wholebody-demo";
  std::string plant = "sim";
  std::string tracker, motors;
  std::string listen = "127.0.0.1:5560";
  double rate_hz = 1000;
  double state_rate_hz = 250;
  double max_command_rate = 2000;
  std::string record;
  bool paused = false;
  double quit_after_s = 0;
  bool allow_remote = false;
  std::string server_key, client_keys;
  std::string make_keys;
};

int MakeKeys(const std::string& path) {
  CurveKeyPair keys;
  if (!MakeCurveKeyPair(&keys)) {
    std::cerr << "tendril serve: this libzmq has no CURVE support\n";
    return kExitFault;
  }
  std::ofstream out(path);
  out << CurveKeyFileText(keys);
  if (!out) {
    std::cerr << "tendril serve: cannot write " << path << "\n";
    return kExitFault;
  }
  std::cout << keys.public_key << "\n";
  return kExitOk;
}

// HOLD, then wait (at most 0.5 s) for a snapshot that shows it, so the recording ends held.
void HoldAndWait(PlannerWorker* worker) {
  const uint64_t n = worker->Submit([](WorkerCommand* c) { c->hold = true; });
  for (int i = 0; i < 500 && worker->Latest()->applied_command < n; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

int Serve(const ServeOptions& opt) {
  if (!opt.make_keys.empty()) return MakeKeys(opt.make_keys);
  InterfaceOptions io;
  std::string error;
  if (!ParseListenAddress(opt.listen, &io.host, &io.port, &error)) {
    std::cerr << "tendril serve: --listen " << error << "\n";
    return kExitUsage;
  }
  if (opt.plant == "prototype" && (opt.tracker.empty() || opt.motors.empty())) {
    std::cerr << "tendril serve: --plant prototype needs --tracker DEV and --motors DEV\n";
    return kExitUsage;
  }
  io.state_rate_hz = opt.state_rate_hz;
  io.max_commands_per_s = opt.max_command_rate;
  io.allow_remote = opt.allow_remote;
  io.server_key_file = opt.server_key;
  io.client_keys_file = opt.client_keys;
  Scenario sc;
  try {
    sc = LoadScenario(opt.scenario);
  } catch (const ConfigError& e) {
    std::cerr << "tendril serve: " << e.what() << "\n";
    return kExitUsage;
  }
  WorkerOptions wo;
  wo.rate_hz = opt.rate_hz;
  wo.publish_hz = std::max(250.0, opt.state_rate_hz);
  wo.paused = opt.paused;
  wo.record_path = opt.record;
  PlannerWorker worker(sc, wo);
  if (opt.plant != "sim") {
    worker.Submit([&](WorkerCommand* c) {
      c->plant = opt.plant;
      c->plant_tracker = opt.tracker;
      c->plant_motors = opt.motors;
    });
  }
  InterfaceServer server(&worker, io);
  // The address is checked and bound before the planner starts: a refused bind moves nothing.
  if (!server.Start(&error)) {
    std::cerr << "tendril serve: " << error << "\n";
    return kExitUsage;
  }
  if (!worker.Start(&error)) {
    std::cerr << "tendril serve: plant: " << error << "\n";
    return kExitFault;
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::cout << "tendril serve: " << sc.name << " listening: state tcp://" << io.host << ":"
            << server.state_port() << " commands tcp://" << io.host << ":" << server.command_port()
            << (io.allow_remote ? " (CurveZMQ)" : "") << std::endl;
  const auto t0 = std::chrono::steady_clock::now();
  while (!g_stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (opt.quit_after_s > 0 && t >= opt.quit_after_s) break;
  }
  HoldAndWait(&worker);
  server.Stop();
  worker.Stop();
  const InterfaceStatus st = server.Status();
  std::cout << "tendril serve: stopped (held); " << st.commands << " commands, " << st.errors
            << " errors, " << st.publications << " states, " << st.clients_seen << " clients"
            << std::endl;
  return kExitOk;
}

}  // namespace

void AddServeCommand(CLI::App& app, int* exit_code) {
  auto opt = std::make_shared<ServeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "serve", "Run the planner without a window, served over ZeroMQ (docs/INTERFACE.md)");
  cmd->add_option("--scenario", opt->scenario, "Scenario name in config/scenarios, or a file")
      ->capture_default_str();
  cmd->add_option("--plant", opt->plant, "sim | emulator | prototype")
      ->check(CLI::IsMember({"sim", "emulator", "prototype"}))
      ->capture_default_str();
  cmd->add_option("--tracker", opt->tracker, "prototype: the NDI Aurora's serial device");
  cmd->add_option("--motors", opt->motors, "prototype: the EPOS4 line's serial device");
  cmd->add_option("--listen", opt->listen,
                  "HOST:PORT: states on PORT, commands on PORT + 1 (PORT 0: any free pair)")
      ->capture_default_str();
  cmd->add_option("--state-rate", opt->state_rate_hz, "State publications per second")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--rate", opt->rate_hz, "Planner rate [Hz]")
      ->check(CLI::Range(10.0, 20000.0))
      ->capture_default_str();
  cmd->add_option("--max-command-rate", opt->max_command_rate,
                  "Requests per second before replies say busy")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--record", opt->record, "Record every cycle and event to FILE");
  cmd->add_flag("--paused", opt->paused, "Start with the simulation paused");
  cmd->add_option("--quit-after", opt->quit_after_s, "Stop (as on SIGINT) after S seconds");
  cmd->add_flag("--allow-remote", opt->allow_remote,
                "Permit a non-loopback --listen host (needs --server-key and --client-keys)");
  cmd->add_option("--server-key", opt->server_key, "CurveZMQ: the server's key pair file");
  cmd->add_option("--client-keys", opt->client_keys,
                  "CurveZMQ: the allowlist of client public keys, one per line");
  cmd->add_option("--make-keys", opt->make_keys,
                  "Write a new CurveZMQ key pair to FILE, print its public key, and exit");
  cmd->callback([opt, exit_code] { *exit_code = Serve(*opt); });
}

}  // namespace tendril::app
