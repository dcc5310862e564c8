// `tendril calibrate`: fits the robot model (tendon routing, zero offsets, slack, registration,
// tip marker) to tracked data and writes a robot file; `--predict` writes the model's tip and
// coil axis for each row of a data file (docs/CALIBRATION.md).
#include <limits.h>
#include <stdlib.h>

#include <ctime>
#include <fstream>
#include <iostream>
#include <memory>

#include "app/cli/cli_parse.h"
#include "app/cli/commands.h"
#include "core/base/config_error.h"
#include "core/calibrate/calibration_fit.h"
#include "core/calibrate/calibration_model.h"
#include "core/calibrate/calibration_report.h"
#include "core/calibrate/excitation_plan.h"
#include "core/model/robot_writer.h"

namespace tendril::app {
namespace {

struct CalibrateOptions {
  std::vector<std::string> data;
  std::vector<std::string> validate;
  std::string columns;
  std::string robot;
  std::string segments;
  double tendon_radius = 0;
  double body_radius = 0;
  std::string out;
  std::string predict;
  double recording_period = kRecordingRowPeriod;
  bool json = false;
  bool no_slack = false;
  bool plan = false;
  double tip_noise_mm = CalibrationOptions().tip_sigma_mm;
  double axis_noise_deg = CalibrationOptions().axis_sigma_deg;
  double amplitude_mm = 12;
  double pattern_seconds = 6;
};

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The start model: a robot file, or segments of the given lengths with the default routing.
RobotModel StartModel(const CalibrateOptions& o) {
  if (!o.robot.empty()) return LoadRobotModel(o.robot);
  std::vector<double> lengths;
  std::string error;
  if (!ParseDoubles("--segments", o.segments, &lengths, &error)) throw ConfigError(error);
  if (lengths.empty()) throw ConfigError("give --robot START.yaml or --segments L1,L2,...");
  if (!(o.tendon_radius > 0)) throw ConfigError("--segments needs --tendon-radius D > 0 (mm)");
  RobotModel m;
  m.name = "calibrated";
  for (double L : lengths) {
    if (!(L > 0)) throw ConfigError("--segments: lengths must be > 0 mm");
    SegmentSpec s;
    s.normal_length = L * 1e-3;
    s.tendon_radius = o.tendon_radius * 1e-3;
    s.body_radius = o.body_radius > 0 ? o.body_radius * 1e-3 : s.tendon_radius;
    m.segments.push_back(s);
  }
  m.base_locked.fill(true);
  try {
    m.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("--segments: ") + e.what());
  }
  return m;
}

std::vector<std::string> Columns(const CalibrateOptions& o, const RobotModel& m) {
  std::vector<std::string> c;
  std::string error;
  // Recordings name their actuators themselves: --columns is for CSV files only.
  bool csv = !o.predict.empty();
  for (const auto* files : {&o.data, &o.validate}) {
    for (const std::string& f : *files) csv = csv || EndsWith(f, ".csv");
  }
  if (o.columns.empty() && !csv) {
    for (int t = 0; t < 3 * m.num_segments(); ++t) c.push_back("a" + std::to_string(t + 1));
    return c;
  }
  if (!ParseTendonColumns(m, o.columns, &c, &error)) throw ConfigError(error);
  return c;
}

void Read(const std::string& file, const std::vector<std::string>& columns, const RobotModel& m,
          double period, CalibrationData* data) {
  if (EndsWith(file, ".csv")) {
    ReadCalibrationCsv(file, columns, data);
  } else {
    ReadCalibrationRecording(file, m, period, data);
  }
}

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

int Predict(const CalibrateOptions& o) {
  const RobotModel m = LoadRobotModel(o.robot);
  const std::vector<std::string> columns = Columns(o, m);
  CalibrationData data;
  ReadCalibrationCsv(o.predict, columns, &data, false);
  for (const std::string& s : data.skipped) std::cerr << "tendril calibrate: skipped " << s << "\n";
  const CalibrationParams params(m);
  std::ofstream out(o.out);
  if (!out) throw ConfigError(o.out + ": cannot write");
  // The tip in mm and the coil's axis (unit), both in the tracker frame.
  out << "tip_x,tip_y,tip_z,axis_x,axis_y,axis_z\n";
  const char* const kNanRow = "nan,nan,nan,nan,nan,nan\n";
  size_t next_skip = 0;
  auto nan_rows_before = [&](int line) {
    while (next_skip < data.skipped_lines.size() && data.skipped_lines[next_skip] < line) {
      out << kNanRow;
      ++next_skip;
    }
  };
  char buf[160];
  for (const CalibrationRow& row : data.rows) {
    nan_rows_before(row.line);
    Vec3 tip, axis;
    if (!PredictTrackerTip(params, params.values(), row.pulls, m.base_pose, &tip, &axis)) {
      out << kNanRow;
      continue;
    }
    std::snprintf(buf, sizeof(buf), "%.6f,%.6f,%.6f,%.7f,%.7f,%.7f\n", tip[0] * 1e3, tip[1] * 1e3,
                  tip[2] * 1e3, axis[0], axis[1], axis[2]);
    out << buf;
  }
  nan_rows_before(1 << 30);
  std::cerr << "tendril calibrate: " << data.rows.size() << " predictions written to " << o.out
            << "\n";
  return kExitOk;
}

// --plan: the excitation scenario for the start robot (docs/CALIBRATION.md, An excitation plan).
int Plan(const CalibrateOptions& o) {
  if (o.robot.empty()) throw ConfigError("--plan needs --robot R.yaml (the arm to excite)");
  if (!(o.amplitude_mm > 0 && o.amplitude_mm <= 50)) {
    throw ConfigError("--amplitude must be in (0, 50] mm");
  }
  if (!(o.pattern_seconds >= 0.5 && o.pattern_seconds <= 600)) {
    throw ConfigError("--pattern-seconds must be in [0.5, 600] s");
  }
  const RobotModel robot = LoadRobotModel(o.robot);
  // The scenario names the robot as given when it is a shipped name, else by its absolute path,
  // so that the plan runs from any folder.
  std::string ref = o.robot;
  char real[PATH_MAX];
  if (ref.find('/') != std::string::npos || EndsWith(ref, ".yaml")) {
    if (realpath(ref.c_str(), real)) ref = real;
  }
  ExcitationPlanOptions po;
  po.amplitude = o.amplitude_mm * 1e-3;
  po.pattern_seconds = o.pattern_seconds;
  const ExcitationPlan plan = MakeExcitationPlan(robot, ref, po);
  std::ofstream out(o.out);
  if (!out) throw ConfigError(o.out + ": cannot write");
  out << plan.yaml;
  out.close();
  if (!out) throw ConfigError(o.out + ": write failed");
  std::cout << "wrote " << o.out << ": " << plan.patterns << " patterns of " << plan.pattern_seconds
            << " s at " << plan.amplitude * 1e3 << " mm (" << plan.duration
            << " s); run it with --record and calibrate from the recording\n";
  return kExitOk;
}

int Calibrate(const CalibrateOptions& o) {
  if (o.out.empty()) throw ConfigError("give --out CAL.yaml (or PRED.csv with --predict)");
  if (o.plan) return Plan(o);
  if (!o.predict.empty()) {
    if (o.robot.empty()) throw ConfigError("--predict needs --robot CAL.yaml");
    return Predict(o);
  }
  if (o.data.empty()) throw ConfigError("give at least one --data TRAIN.csv");
  if (!o.robot.empty() && !o.segments.empty()) {
    throw ConfigError("give --robot or --segments, not both");
  }
  const RobotModel start = StartModel(o);
  const std::vector<std::string> columns = Columns(o, start);
  CalibrationData train, validate;
  for (const std::string& f : o.data) Read(f, columns, start, o.recording_period, &train);
  for (const std::string& f : o.validate) Read(f, columns, start, o.recording_period, &validate);
  for (const auto* d : {&train, &validate}) {
    for (const std::string& s : d->skipped) std::cerr << "tendril calibrate: skipped " << s << "\n";
  }
  const CalibrationParams layout(start);
  CheckCalibrationData(train, 3 * start.num_segments(), static_cast<size_t>(layout.size()), 0.001,
                       columns);
  if (!o.validate.empty() && validate.rows.empty()) {
    throw ConfigError("--validate: no usable rows");
  }
  if (!(o.tip_noise_mm > 0 && o.tip_noise_mm <= 100)) {
    throw ConfigError("--tip-noise must be in (0, 100] mm");
  }
  if (!(o.axis_noise_deg > 0 && o.axis_noise_deg <= 45)) {
    throw ConfigError("--axis-noise must be in (0, 45] deg");
  }
  CalibrationOptions co;
  co.fit_slack = !o.no_slack;
  co.tip_sigma_mm = o.tip_noise_mm;
  co.axis_sigma_deg = o.axis_noise_deg;
  CalibrationResult result = FitCalibration(start, train, co);
  result.model.name = start.name + "-calibrated";
  ResidualStats val_start, val;
  CalibrationReportInput in;
  in.result = &result;
  in.train_files = train.files;
  in.validate_files = validate.files;
  in.skipped_rows = train.skipped.size() + validate.skipped.size();
  in.date = UtcNow();
  if (!validate.rows.empty()) {
    val_start = EvaluateResiduals(result.start, start, validate);
    val = EvaluateResiduals(result.fitted, start, validate);
    in.validate_start = &val_start;
    in.validate = &val;
  }
  {
    std::ofstream out(o.out);
    if (!out) throw ConfigError(o.out + ": cannot write");
    out << "# Calibrated from " << start.name << " by tendril calibrate (docs/CALIBRATION.md).\n";
    WriteRobotModel(result.model, out, CalibrationYamlBlock(in));
    if (!out) throw ConfigError(o.out + ": write failed");
  }
  // The written file must load as every command loads it.
  LoadRobotModel(o.out);
  if (o.json) {
    WriteCalibrationJson(in, std::cout);
  } else {
    WriteCalibrationText(in, std::cout);
    std::cout << "wrote " << o.out << "\n";
  }
  return kExitOk;
}

}  // namespace

void AddCalibrateCommand(CLI::App& app, int* exit_code) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* c = app.add_subcommand(
      "calibrate", "Fit tendon routing, offsets, slack and registration to tracked tip data");
  c->add_option("--data", o->data, "Training data: CSV or a Tendril recording (repeatable)");
  c->add_option("--validate", o->validate, "Held-out data for the report (repeatable)");
  c->add_option("--columns", o->columns,
                "Actuator columns in tendon order (segment 1's three first), mm, + pulls");
  c->add_option("--robot", o->robot, "Start robot file (fit) or calibrated file (--predict)");
  c->add_option("--segments", o->segments, "Without --robot: segment lengths L1,L2,... [mm]");
  c->add_option("--tendon-radius", o->tendon_radius, "With --segments: tendon distance [mm]");
  c->add_option("--body-radius", o->body_radius, "With --segments: body radius [mm]");
  c->add_option("--out", o->out, "Calibrated robot file to write (PRED.csv with --predict)");
  c->add_option("--predict", o->predict, "Write the model's tip for each row of this CSV");
  c->add_option("--recording-period", o->recording_period,
                "Rows from a recording: one per this much session time [s]")
      ->capture_default_str();
  c->add_option("--tip-noise", o->tip_noise_mm,
                "Tracker noise on the tip, 1 sigma per axis [mm] (weighs the coil axis)")
      ->capture_default_str();
  c->add_option("--axis-noise", o->axis_noise_deg,
                "Tracker noise on the coil axis (axis_x.. or q0.. columns), 1 sigma [deg]")
      ->capture_default_str();
  c->add_flag("--json", o->json, "Report as JSON");
  c->add_flag("--no-slack", o->no_slack, "Hold the tendons' slack at the start file's");
  c->add_flag("--plan", o->plan,
              "Instead: write to --out a scenario that excites --robot's tendons for calibration");
  c->add_option("--amplitude", o->amplitude_mm, "--plan: peak pull [mm] (lowered to fit limits)")
      ->capture_default_str();
  c->add_option("--pattern-seconds", o->pattern_seconds,
                "--plan: time per pattern [s] (raised to keep within the tendon speed)")
      ->capture_default_str();
  c->callback([o, exit_code] {
    try {
      *exit_code = Calibrate(*o);
    } catch (const std::exception& e) {
      std::cerr << "tendril calibrate: " << e.what() << "\n";
      *exit_code = kExitUsage;
    }
  });
}

}  // namespace tendril::app
