// `tendril plot FILE --figure distances|strains|tip --out F.png [--csv F]`, or
// `tendril plot --scenario S ...` (runs S on the simulated plant and plots that run).
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <vector>

#include "app/cli/cli_parse.h"
#include "app/cli/cli_plot_calibration.h"
#include "app/cli/commands.h"
#include "app/cli/recording_load.h"
#include "app/headless/plot_render.h"
#include "core/base/config_error.h"
#include "core/base/json_writer.h"
#include "core/loop/simulation.h"
#include "core/record/figures.h"
#include "core/record/recording.h"
#include "core/world/scenario.h"

namespace tendril::app {
namespace {

// Cycles [begin, end) of the part that `rec`'s first cycle belongs to (parts without cycles,
// e.g. a scenario loaded and replaced while paused, are skipped).
struct Part {
  size_t index = 0, begin = 0, end = 0;
};
Part FirstPart(const Recording& rec) {
  Part p;
  p.index = rec.ScenarioIndexOf(0);
  p.end = rec.cycles.size();
  for (size_t k = p.index + 1; k < rec.scenarios.size(); ++k) {
    if (rec.scenarios[k].first_cycle > 0) {
      p.end = std::min(p.end, rec.scenarios[k].first_cycle);
      break;
    }
  }
  return p;
}

// A recording of the cycles and events of one part only, as if it had been recorded alone.
Recording Slice(const Recording& rec, const Part& part) {
  Recording out;
  out.header = rec.header;
  RecordedScenario sc = rec.scenarios[part.index];
  sc.first_cycle = 0;
  out.scenarios.push_back(sc);
  out.cycles.assign(rec.cycles.begin() + part.begin, rec.cycles.begin() + part.end);
  // An event between two parts (the "load") belongs to the later one.
  const bool last = part.end == rec.cycles.size();
  for (RecordedEvent e : rec.events) {
    if (e.cycle_index < part.begin || (e.cycle_index >= part.end && !last)) continue;
    e.cycle_index -= part.begin;
    out.events.push_back(e);
  }
  for (RecordedObstacleTable t : rec.tables) {
    if (t.first_cycle < part.begin || t.first_cycle >= part.end) continue;
    t.first_cycle -= part.begin;
    out.tables.push_back(std::move(t));
  }
  out.truncated = rec.truncated && last;
  out.warning = out.truncated ? rec.warning : "";
  return out;
}

// A temporary file, removed when it goes out of scope.
class TempFile {
 public:
  TempFile() = default;
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (!path_.empty()) unlink(path_.c_str());
  }
  // `pattern` ends in XXXXXX and a suffix; empty on failure.
  std::string Create(const std::string& pattern) {
    std::vector<char> p(pattern.begin(), pattern.end());
    p.push_back(0);
    const int suffix = static_cast<int>(pattern.size() - pattern.rfind("XXXXXX") - 6);
    const int fd = mkstemps(p.data(), suffix);
    if (fd < 0) {
      std::cerr << "tendril plot: cannot create a temporary file: " << std::strerror(errno) << "\n";
      return "";
    }
    close(fd);
    path_ = p.data();
    return path_;
  }

 private:
  std::string path_;
};

// Runs `name` on the simulated plant for its duration, recording every cycle to `path`.
bool RecordScenario(const std::string& name, const std::string& planner, const std::string& path) {
  Scenario sc;
  try {
    sc = LoadScenario(name);
  } catch (const ConfigError& e) {
    std::cerr << "tendril plot: " << e.what() << "\n";
    return false;
  }
  if (!planner.empty() && !ParsePlannerMethod(planner, &sc.planner.method)) {
    std::cerr << "tendril plot: --planner: unknown method '" << planner
              << "' (pf, hardlimit, nullspace)\n";
    return false;
  }
  Simulation sim(sc);
  RecordingWriter writer;
  std::string error;
  if (!sim.Start(&error) || !writer.Open(path, sim, &error)) {
    std::cerr << "tendril plot: " << error << "\n";
    return false;
  }
  const long long total = sim.TotalCycles();
  for (long long c = 0; c < total; ++c) {
    sim.Step();
    writer.WriteCycle(sim);
  }
  writer.Close();
  std::cerr << "tendril plot: ran " << sc.name << " (" << PlannerMethodName(sc.planner.method)
            << ", " << total << " cycles)\n";
  return true;
}

struct PlotOptions {
  std::string file;
  std::string scenario;  // instead of a file: run it (simulated plant) and plot that
  std::string planner;
  std::string record;  // with --scenario: keep the run's recording here
  std::string figure = "distances";
  std::string out;
  std::string csv;
  std::string size = "1200x800";
  std::string calibration;  // a calibrated robot file: plot it against --data instead
  std::string data;
  std::string columns;
};

int Plot(const PlotOptions& opt) {
  Figure figure;
  if (!ParseFigure(opt.figure, &figure)) {
    std::cerr << "tendril plot: --figure '" << opt.figure
              << "': expected distances, strains or tip\n";
    return kExitUsage;
  }
  int w = 0, h = 0;
  std::string error;
  if (!ParseSize(opt.size, &w, &h, &error)) {
    std::cerr << "tendril plot: " << error << "\n";
    return kExitUsage;
  }
  if (!opt.calibration.empty()) {
    CalibrationPlotOptions c{opt.calibration, opt.data, opt.columns, opt.out, opt.csv, w, h};
    return PlotCalibration(c);
  }
  if (opt.out.empty() && opt.csv.empty()) {
    std::cerr << "tendril plot: give --out F.png and/or --csv F.csv\n";
    return kExitUsage;
  }
  if (opt.file.empty() == opt.scenario.empty()) {
    std::cerr << "tendril plot: give a recording FILE or --scenario NAME (one of them)\n";
    return kExitUsage;
  }
  std::string file = opt.file;
  TempFile temp;
  if (!opt.scenario.empty()) {
    file = opt.record.empty() ? temp.Create("/tmp/tendril-plot-XXXXXX.trec") : opt.record;
    if (file.empty() || !RecordScenario(opt.scenario, opt.planner, file)) return kExitUsage;
  }
  Recording all;
  std::vector<Scenario> scenarios;
  if (!LoadRecordingForCommand("plot", file, &all, &scenarios)) return kExitUsage;
  // A figure is of one robot and world: the first part, when the operator loaded others.
  const Part first = FirstPart(all);
  if (first.end < all.cycles.size()) {
    const RecordedScenario& to = all.scenarios[all.ScenarioIndexOf(first.end)];
    std::cerr << "tendril plot: warning: " << file << ": the recording switches to scenario '"
              << to.name << "' at cycle " << first.end << "; plotting cycles 0.." << first.end - 1
              << " of scenario '" << all.scenarios[first.index].name << "'\n";
  }
  const Recording rec = Slice(all, first);
  const Scenario& sc = scenarios[first.index];
  const PlotSpec plot = MakeFigure(rec, sc.robot, figure);
  if (figure == Figure::kDistances && plot.series.empty()) {
    std::cerr << "tendril plot: " << file << ": the recording has no obstacles\n";
    return kExitUsage;
  }
  PlotSpec shown = plot;
  if (figure == Figure::kDistances) {
    // Distances are to the obstacle's centre; its influence begins at rho0 from its surface
    // (a sphere's radius; other kinds' distances are to their frame's origin).
    const std::vector<WorldObstacle> start = rec.ObstaclesAt(0);
    const SphereShape* sphere = start.empty() ? nullptr : std::get_if<SphereShape>(&start[0].shape);
    const double r = sphere ? sphere->radius : 0;
    shown.references.push_back({sc.planner.rho0 + r, "influence (rho0 + r)"});
  }
  if (!opt.csv.empty() && !WritePlotCsv(plot, opt.csv, &error)) {
    std::cerr << "tendril plot: " << error << "\n";
    return kExitFault;
  }
  if (!opt.out.empty() && !RenderPlotPng(shown, w, h, opt.out, &error)) {
    std::cerr << "tendril plot: " << error << "\n";
    return kExitFault;
  }
  std::cout << "{\"figure\": \"" << opt.figure << "\", \"out\": \"" << JsonWriter::Escape(opt.out)
            << "\", \"series\": " << plot.series.size() << "}\n";
  return kExitOk;
}

}  // namespace

void AddPlotCommand(CLI::App& app, int* exit_code) {
  auto p = std::make_shared<PlotOptions>();
  CLI::App* plot =
      app.add_subcommand("plot", "Plot a paper figure from a recording (or a fresh run)");
  plot->add_option("file", p->file, "Recording made with --record");
  plot->add_option("--scenario", p->scenario,
                   "Instead of FILE: run this scenario (simulated) and plot the run");
  plot->add_option("--planner", p->planner, "With --scenario: pf | hardlimit | nullspace");
  plot->add_option("--record", p->record, "With --scenario: keep the run's recording as FILE");
  plot->add_option("--figure", p->figure, "distances | strains | tip")->capture_default_str();
  plot->add_option("--out", p->out, "PNG to write");
  plot->add_option("--csv", p->csv, "Also export the plotted series as CSV");
  plot->add_option("--size", p->size, "Image size WxH")->capture_default_str();
  plot->add_option("--calibration", p->calibration,
                   "Calibrated robot file: its tip against --data's (docs/CALIBRATION.md)");
  plot->add_option("--data", p->data, "With --calibration: a calibration CSV or a recording");
  plot->add_option("--columns", p->columns, "With --calibration: the CSV's actuator columns");
  plot->callback([p, exit_code] { *exit_code = Plot(*p); });
}

}  // namespace tendril::app
