// `tendril calibrate` as a user runs it (docs/CALIBRATION.md): a fit on synthetic data from the
// realistic plant writes a robot file that `fk`, `run` and a headless `screenshot` load;
// `--predict` reproduces the held-out tips; bad data is reported or refused; a recording of an
// emulated session is calibrated.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "core/calibrate/synthetic_data.h"
#include "core/model/kinematics.h"
#include "core/model/robot_writer.h"
#include "core/model/tendon_routing.h"
#include "tests/e2e/tendril_process.h"

namespace tendril {
namespace {

using cli_testing::Result;

Result Tendril(const std::string& args) {
  return cli_testing::RunTendril(args, "env -u DISPLAY -u WAYLAND_DISPLAY ");
}

std::string TempDir() {
  const char* base = std::getenv("TMPDIR");
  std::string tmpl = std::string(base && *base ? base : "/tmp") + "/calibrate-cli-XXXXXX";
  if (!mkdtemp(tmpl.data())) ADD_FAILURE() << "mkdtemp failed";
  return tmpl;
}

bool Has(const std::string& s, const std::string& what) {
  return s.find(what) != std::string::npos;
}

// The number after `"key": ` following `after` in a JSON text (NaN when absent).
double JsonNumber(const std::string& json, const std::string& after, const std::string& key) {
  const size_t a = json.find("\"" + after + "\"");
  if (a == std::string::npos) return std::nan("");
  const size_t k = json.find("\"" + key + "\":", a);
  if (k == std::string::npos) return std::nan("");
  return std::strtod(json.c_str() + k + key.size() + 3, nullptr);
}

// paper-sim's arm with a true routing off the drawing, offsets, slack, a registration and a tip
// marker (as tests/core/calibration_test.cc, smaller).
RobotModel Truth() {
  RobotModel m = LoadRobotModel("paper-sim");
  std::vector<TendonRoute> r = DefaultRouting(m);
  for (size_t t = 0; t < r.size(); ++t) {
    for (size_t k = 0; k <= t / 3; ++k) {
      if (t > 0) r[t].angle[k] += 0.02 * std::sin(3.0 * t + k);
      r[t].distance[k] += 0.0004 * std::cos(2.0 * t + k);
    }
    r[t].zero_offset = 0.001 * std::sin(5.0 * t);
    r[t].slack = 0.0003;
  }
  m.plant_model.routing = r;
  m.tracker.tracker_to_base.linear() = BaseRotation(0.02, 0.01, 0.2);
  m.tracker.tracker_to_base.translation() = Vec3(0.01, 0.005, -0.04);
  m.tracker.tip_marker_offset = 0.004;
  return m;
}

const char* kColumns = "a1,a2,a3,a4,a5,a6,a7,a8,a9";

TEST(CalibrateCli, FitWritesARobotFileThatEveryCommandLoads) {
  const std::string dir = TempDir();
  const RobotModel truth = Truth();
  SyntheticOptions so;
  WriteCalibrationCsv(GenerateCalibrationData(truth, so), dir + "/train.csv");
  so.patterns = "validate";
  so.seed = 3;
  const CalibrationData val = GenerateCalibrationData(truth, so);
  WriteCalibrationCsv(val, dir + "/val.csv");
  const std::string cal = dir + "/cal.yaml";
  Result r =
      Tendril("calibrate --data " + dir + "/train.csv --validate " + dir + "/val.csv --columns " +
              kColumns + " --robot paper-sim --out " + cal + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const double val_rmse = JsonNumber(r.out, "validate", "rmse_mm");
  const double val_start = JsonNumber(r.out, "validate_start", "rmse_mm");
  EXPECT_LT(val_rmse, 0.65) << r.out;  // the noise floor: sqrt(3) x 0.3 mm
  EXPECT_GT(val_start, 10 * val_rmse) << r.out;
  // The parameter the data can never identify is held and named with its reason.
  EXPECT_TRUE(Has(r.out, "\"held\": \"defines the base frame's x-axis (the registration turns)\""))
      << r.out;
  // Each fitted parameter says whether the data identifies it: the zero offsets it does.
  EXPECT_TRUE(Has(r.out, "\"name\": \"t1.zero_offset\"")) << r.out;
  const size_t t1 = r.out.find("\"name\": \"t1.zero_offset\"");
  EXPECT_NE(r.out.find("\"identified\": true", t1), std::string::npos) << r.out;
  EXPECT_LT(r.out.find("\"identified\": true", t1), r.out.find("\"name\": \"t1.slack\"")) << r.out;
  std::ifstream in(cal);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_TRUE(Has(text.str(), "routing:")) << text.str();
  EXPECT_TRUE(Has(text.str(), "calibration:\n  date: ")) << text.str();
  EXPECT_TRUE(Has(text.str(), "train.csv")) << text.str();
  EXPECT_TRUE(Has(text.str(), "  held: [t1.angle.s1, s1.length, s2.length, s3.length]\n"))
      << text.str();
  EXPECT_TRUE(Has(text.str(), "  not_identified: [")) << text.str();

  // fk, run and a headless frame load the written file.
  r = Tendril("fk --robot " + cal);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Has(r.out, "\"name\": \"paper-sim-calibrated\"")) << r.out;
  r = Tendril("run --scenario a1-moving-obstacles --robot " + cal + " --duration 0.3");
  EXPECT_EQ(r.code, 0) << r.out;
  r = Tendril("screenshot --robot " + cal + " --size 160x120 --out " + dir + "/cal.png");
  EXPECT_EQ(r.code, 0) << r.out;

  // --predict: the model's tips for the held-out rows, in their order, near the measured ones.
  const std::string pred = dir + "/pred.csv";
  r = Tendril("calibrate --robot " + cal + " --columns " + kColumns + " --predict " + dir +
              "/val.csv --out " + pred);
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream p(pred);
  std::string line;
  std::getline(p, line);
  EXPECT_EQ(line, "tip_x,tip_y,tip_z,axis_x,axis_y,axis_z");
  double sum2 = 0, axis2 = 0;
  size_t rows = 0;
  while (std::getline(p, line) && rows < val.rows.size()) {
    double x = 0, y = 0, z = 0, ax = 0, ay = 0, az = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf", &x, &y, &z, &ax, &ay, &az), 6)
        << line;
    sum2 += (Vec3(x, y, z) * 1e-3 - val.rows[rows].tip).squaredNorm();
    axis2 += (Vec3(ax, ay, az) - val.rows[rows].axis).squaredNorm();
    ++rows;
  }
  EXPECT_EQ(rows, val.rows.size());
  EXPECT_LT(std::sqrt(sum2 / static_cast<double>(rows)) * 1e3, 0.65);
  // The measured axes carry 0.2 degree of noise about each of two directions.
  EXPECT_LT(std::sqrt(axis2 / static_cast<double>(rows)) * 180 / M_PI, 0.4);

  // plot --calibration: the tips and the residuals per pattern as two PNGs.
  r = Tendril("plot --calibration " + cal + " --data " + dir + "/val.csv --columns " + kColumns +
              " --size 400x300 --out " + dir + "/cal-plot.png");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Has(r.out, "\"patterns\": 6")) << r.out;
  for (const char* f : {"/cal-plot.png", "/cal-plot-residuals.png"}) {
    std::ifstream png(dir + f, std::ios::binary | std::ios::ate);
    EXPECT_GT(static_cast<long>(png.tellg()), 1000L) << f;
  }
}

TEST(CalibrateCli, BadDataIsReportedOrRefusedWithTheReason) {
  const std::string dir = TempDir();
  SyntheticOptions so;
  CalibrationData d = GenerateCalibrationData(Truth(), so);
  WriteCalibrationCsv(d, dir + "/train.csv");
  {
    std::ifstream in(dir + "/train.csv");
    std::ofstream out(dir + "/bad.csv");
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (n == 5) line = "0.2,tendon-1,nan,0,0,0,0,0,0,0,0,1,2,360,0,0,1";
      out << line << "\n";
    }
  }
  Result r = Tendril("calibrate --data " + dir + "/bad.csv --columns " + kColumns +
                     " --robot paper-sim --out " + dir + "/cal.yaml");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Has(r.out, "skipped " + dir + "/bad.csv:5: non-finite value 'nan' in column 'a1'"))
      << r.out;
  // Only tendon 1 moving: refused, naming the first still tendon.
  d.rows.resize(100);
  for (auto& row : d.rows) row.pulls.tail(8).setZero();
  WriteCalibrationCsv(d, dir + "/one.csv");
  r = Tendril("calibrate --data " + dir + "/one.csv --columns " + kColumns +
              " --robot paper-sim --out " + dir + "/cal2.yaml");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(Has(r.out, "tendon 2 ('a2') moves only 0 mm")) << r.out;
  d.rows.resize(10);
  WriteCalibrationCsv(d, dir + "/few.csv");
  r = Tendril("calibrate --data " + dir + "/few.csv --columns " + kColumns +
              " --robot paper-sim --out " + dir + "/cal3.yaml");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(Has(r.out, "10 usable rows; a fit of this model needs at least ")) << r.out;
  r = Tendril("calibrate --data " + dir + "/few.csv --columns a1,a2 --robot paper-sim --out x");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(Has(r.out, "--columns: 2 names for 9 tendons")) << r.out;
}

TEST(CalibrateCli, ARecordingOfAnEmulatedSessionIsCalibrated) {
  const std::string dir = TempDir();
  // The prototype whose arm is off its drawing; the host starts from the nominal file.
  RobotModel arm = LoadRobotModel("prototype");
  std::vector<TendonRoute> r0 = DefaultRouting(arm);
  r0[1].angle[0] += 0.03;
  r0[2].distance[0] += 0.0005;
  r0[0].zero_offset = 0.0008;
  arm.plant_model.routing = r0;
  {
    std::ofstream out(dir + "/arm.yaml");
    WriteRobotModel(arm, out);
  }
  std::ofstream(dir + "/sweep.yaml")
      << "name: sweep\nrobot: " << dir << "/arm.yaml\n"
      << "planner: {method: pf, k: 1.0, psp_per_segment: 1}\n"
         "sim: {dt: 0.001, duration: 4.0, seed: 1}\n"
         "initial:\n  base: [0, 0, 0, 0, 0, 0]\n  tendons: [[0.12, 0.12, 0.12]]\n"
         "target: {position: [0.035, 0.02, 0.105], velocity: [-0.015, 0, 0]}\n";
  const std::string rec = dir + "/session.trec";
  Result r = Tendril("run --scenario " + dir + "/sweep.yaml --plant emulator --record " + rec);
  ASSERT_EQ(r.code, 0) << r.out;
  r = Tendril("calibrate --data " + rec + " --columns m1,m2,m3 --robot prototype --out " + dir +
              "/cal.yaml --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const double train = JsonNumber(r.out, "train", "rmse_mm");
  const double start = JsonNumber(r.out, "train_start", "rmse_mm");
  EXPECT_LT(train, start) << r.out;
  // The emulated Aurora's coil axis comes with the recording (record type 12) into every row.
  EXPECT_EQ(JsonNumber(r.out, "train", "axis_rows"), JsonNumber(r.out, "train", "rows")) << r.out;
  EXPECT_GT(JsonNumber(r.out, "train", "rows"), 150) << r.out;
  EXPECT_LT(JsonNumber(r.out, "train", "axis_rmse_deg"),
            JsonNumber(r.out, "train_start", "axis_rmse_deg"))
      << r.out;
  EXPECT_TRUE(Has(r.out, "session.trec")) << r.out;
  EXPECT_EQ(Tendril("fk --robot " + dir + "/cal.yaml").code, 0);
  // The plot reads the recording as the fit did (through the robot the session ran with): the
  // same rows, and the calibrated model's RMSE on them is the fit's.
  Result p = Tendril("plot --calibration " + dir + "/cal.yaml --data " + rec +
                     " --size 400x300 --out " + dir + "/p.png");
  ASSERT_EQ(p.code, 0) << p.out;
  EXPECT_EQ(JsonNumber(p.out, "figure", "rows"), JsonNumber(r.out, "train", "rows")) << p.out;
  EXPECT_NEAR(JsonNumber(p.out, "figure", "rmse_mm"), train, 1e-3 * train) << p.out;
  for (const char* f : {"/p.png", "/p-residuals.png"}) {
    std::ifstream png(dir + f, std::ios::binary | std::ios::ate);
    EXPECT_GT(static_cast<long>(png.tellg()), 1000L) << f;
  }
  p = Tendril("plot --calibration " + dir + "/cal.yaml --data " + rec + " --columns m1,m2,m3" +
              " --out " + dir + "/p2.png");
  EXPECT_EQ(p.code, 2) << p.out;
  EXPECT_TRUE(Has(p.out, "--columns: a recording names its actuators")) << p.out;
  // A recording of another arm: refused with both tendon counts.
  p = Tendril("plot --calibration paper-sim --data " + rec + " --out " + dir + "/p3.png");
  EXPECT_EQ(p.code, 2) << p.out;
  EXPECT_TRUE(Has(p.out, "recorded with robot 'prototype' (3 tendons), the calibrated file has 9"))
      << p.out;
}

// The excitation plan on an arm off its drawing: `calibrate --plan` writes the scenario, `run`
// plays it on that arm (its routing, offsets and slack in the plant) and records it, and the
// recording calibrates with rows labelled by the plan's patterns.
TEST(CalibrateCli, ThePlansRecordingCalibratesTheArm) {
  const std::string dir = TempDir();
  {
    std::ofstream out(dir + "/arm.yaml");
    WriteRobotModel(Truth(), out);
  }
  Result r = Tendril("calibrate --plan --robot paper-sim --amplitude 4 --pattern-seconds 3 --out " +
                     dir + "/plan.yaml");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Has(r.out, "21 patterns")) << r.out;
  const std::string rec = dir + "/plan.trec";
  r = Tendril("run --scenario " + dir + "/plan.yaml --robot " + dir + "/arm.yaml --record " + rec);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Has(r.out, "\"limit_violations\": 0")) << r.out;
  EXPECT_TRUE(Has(r.out, "\"collisions\": 0")) << r.out;
  r = Tendril("calibrate --data " + rec + " --robot paper-sim --recording-period 0.05 --out " +
              dir + "/cal.yaml --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const double train = JsonNumber(r.out, "train", "rmse_mm");
  const double start = JsonNumber(r.out, "train_start", "rmse_mm");
  std::cout << "the plan's recording: train RMSE " << train << " mm (start " << start << " mm)\n";
  EXPECT_LT(train, 0.25 * start) << r.out;
  EXPECT_TRUE(Has(r.out, "\"label\": \"tendon-") || Has(r.out, "\"label\": \"circle-") ||
              Has(r.out, "\"label\": \"pair-"))
      << r.out;
  // A plan needs the arm it is for.
  r = Tendril("calibrate --plan --out " + dir + "/p2.yaml");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Has(r.out, "--plan needs --robot")) << r.out;
}

}  // namespace
}  // namespace tendril
