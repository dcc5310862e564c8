// Calibration (docs/CALIBRATION.md): the routing maps against closed forms and each other, the
// templated model against core/model's kinematics, the robot file round trip, recovery of a
// realistic plant's true routing, offsets, slack and registration from synthetic data, and bad
// data reported or refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

#include "core/base/config_error.h"
#include "core/calibrate/calibration_data.h"
#include "core/calibrate/calibration_fit.h"
#include "core/calibrate/calibration_model.h"
#include "core/calibrate/synthetic_data.h"
#include "core/loop/realistic_plant.h"
#include "core/model/kinematics.h"
#include "core/model/robot_writer.h"
#include "core/model/tendon_routing.h"

namespace tendril {
namespace {

constexpr double kDeg = M_PI / 180;

std::string TempDir() {
  const char* base = std::getenv("TMPDIR");
  std::string tmpl = std::string(base && *base ? base : "/tmp") + "/calibration-XXXXXX";
  if (!mkdtemp(tmpl.data())) ADD_FAILURE() << "mkdtemp failed";
  return tmpl;
}

VecQ RandomBentQ(const RobotModel& m, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-0.006, 0.006);
  VecQ q = m.NeutralQ();
  for (int i = 0; i < m.num_segments(); ++i) {
    for (int j = 0; j < 3; ++j) q[TendonIndex(i, j)] += u(*rng);
  }
  return q;
}

// A routing off the nominal drawing by tenths of millimetres and degrees, with offsets and slack
// (tendon 1's angle in segment 1 stays: it defines the base frame's x-axis).
std::vector<TendonRoute> PerturbedRouting(const RobotModel& m, unsigned long long seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<TendonRoute> routes = DefaultRouting(m);
  for (size_t t = 0; t < routes.size(); ++t) {
    for (size_t k = 0; k <= t / 3; ++k) {
      if (t != 0 || k != 0) routes[t].angle[k] += 3 * kDeg * u(rng);
      routes[t].distance[k] += 0.0006 * u(rng);
    }
    routes[t].zero_offset = 0.0015 * u(rng);
    routes[t].slack = 0.0002 + 0.0002 * std::abs(u(rng));
  }
  return routes;
}

TEST(TendonRouting, OneSegmentDefaultPullIsTheLengthChange) {
  const RobotModel m = LoadRobotModel("prototype");
  std::mt19937_64 rng(3);
  const VecQ q = RandomBentQ(m, &rng);
  VecQ pulls;
  PullsFromLengths(m, m.routing, q, &pulls);
  ASSERT_EQ(pulls.size(), 3);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(pulls[j], m.segments[0].normal_length - q[TendonIndex(0, j)], 1e-15);
  }
}

TEST(TendonRouting, DistalTendonsPullThroughProximalBend) {
  // Segment 1 bent, segments 2 and 3 straight: a distal tendon's pull is its length change in
  // segment 1, which at segment 1's tendon radius and its own angle is that of the ideal tendon.
  const RobotModel m = LoadRobotModel("paper-sim");
  VecQ q = m.NeutralQ();
  q.segment<3>(TendonIndex(0, 0)) = TendonsFromArc(m.segments[0], 4.0, 0.7, 0.12);
  VecQ pulls;
  PullsFromLengths(m, m.routing, q, &pulls);
  for (int j = 0; j < 3; ++j) {
    const double own = m.segments[0].normal_length - q[TendonIndex(0, j)];
    EXPECT_NEAR(pulls[j], own, 1e-15);
    EXPECT_NEAR(pulls[3 + j], own, 1e-12);
    EXPECT_NEAR(pulls[6 + j], own, 1e-12);
  }
}

TEST(TendonRouting, PullsAndLengthsAreInverseForAnyRouting) {
  RobotModel m = LoadRobotModel("paper-sim");
  m.routing = PerturbedRouting(m, 5);
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < 20; ++trial) {
    const VecQ q = RandomBentQ(m, &rng);
    VecQ pulls, back;
    PullsFromLengths(m, m.routing, q, &pulls);
    ASSERT_TRUE(LengthsFromPulls(m, m.routing, pulls, false, q, &back));
    EXPECT_LT((back - q).cwiseAbs().maxCoeff(), 1e-12);
  }
  // Within the slack dead band around its zero offset a tendon does not move the arm.
  VecQ pulls = VecQ::Zero(9), a, b;
  for (int t = 0; t < 9; ++t) pulls[t] = m.routing[t].zero_offset;
  ASSERT_TRUE(LengthsFromPulls(m, m.routing, pulls, true, m.NeutralQ(), &a));
  pulls[4] += 0.9 * m.routing[4].slack;
  ASSERT_TRUE(LengthsFromPulls(m, m.routing, pulls, true, m.NeutralQ(), &b));
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((a - m.NeutralQ()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(CalibrationModel, TemplatedTipMatchesTheKinematics) {
  RobotModel m = LoadRobotModel("paper-sim");
  m.routing = PerturbedRouting(m, 11);
  m.base_pose = {0.01, -0.02, 0.03, 0.1, -0.05, 0.3};
  m.tracker.tip_marker_offset = 0.004;
  m.tracker.tracker_to_base.linear() = BaseRotation(0.05, -0.02, 0.4);
  m.tracker.tracker_to_base.translation() = Vec3(0.02, -0.01, -0.05);
  const CalibrationParams params(m);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-0.005, 0.005);
  for (int trial = 0; trial < 10; ++trial) {
    VecQ pulls(9);
    for (int t = 0; t < 9; ++t) pulls[t] = u(rng);
    Vec3 tip;
    ASSERT_TRUE(PredictTrackerTip(params, params.values(), pulls, m.base_pose, &tip));
    VecQ base = m.NeutralQ(), q;
    for (int i = 0; i < 6; ++i) base[i] = m.base_pose[i];
    ASSERT_TRUE(LengthsFromPulls(m, m.routing, pulls, true, base, &q));
    KinematicsWorkspace ws;
    UpdateKinematics(m, q, &ws);
    const Iso3 f = PointFrame(ws, 2, 1.0);
    const Vec3 marker = f.translation() + 0.004 * f.linear().col(2);
    const Vec3 expect = m.tracker.tracker_to_base.inverse() * marker;
    EXPECT_LT((tip - expect).norm(), 1e-12) << trial;
  }
  // The straight arm at zero pulls, nothing calibrated: the tip is the arm's length up.
  const RobotModel plain = LoadRobotModel("paper-sim");
  const CalibrationParams p0(plain);
  Vec3 tip;
  ASSERT_TRUE(PredictTrackerTip(p0, p0.values(), VecQ::Zero(9), plain.base_pose, &tip));
  EXPECT_LT((tip - Vec3(0, 0, 0.36)).norm(), 1e-15);
}

TEST(RobotWriter, WrittenFileLoadsBackToTheSameModel) {
  RobotModel m = LoadRobotModel("prototype");
  m.routing = PerturbedRouting(m, 4);
  m.plant_model.routing = PerturbedRouting(m, 6);
  m.tracker.tip_marker_offset = -0.003;
  m.tracker.tracker_to_base.linear() = BaseRotation(0.1, 0.2, -0.3);
  const std::string path = TempDir() + "/robot.yaml";
  {
    std::ofstream out(path);
    WriteRobotModel(m, out, "calibration:\n  date: \"now\"\n");
  }
  const RobotModel back = LoadRobotModel(path);
  ASSERT_EQ(back.routing.size(), 3u);
  ASSERT_EQ(back.plant_model.routing.size(), 3u);
  for (int t = 0; t < 3; ++t) {
    EXPECT_EQ(back.routing[t].angle[0], m.routing[t].angle[0]);
    EXPECT_EQ(back.routing[t].distance[0], m.routing[t].distance[0]);
    EXPECT_EQ(back.routing[t].zero_offset, m.routing[t].zero_offset);
    EXPECT_EQ(back.plant_model.routing[t].slack, m.plant_model.routing[t].slack);
  }
  EXPECT_EQ(back.tracker.tip_marker_offset, m.tracker.tip_marker_offset);
  EXPECT_LT((back.tracker.tracker_to_base.matrix() - m.tracker.tracker_to_base.matrix())
                .cwiseAbs()
                .maxCoeff(),
            1e-14);
  EXPECT_EQ(back.base_locked, m.base_locked);
  EXPECT_EQ(back.drives.node_ids, m.drives.node_ids);
  EXPECT_EQ(back.segments[0].normal_length, m.segments[0].normal_length);
}

TEST(RobotModelRouting, BadRoutingIsNamed) {
  const std::string dir = TempDir();
  auto load_error = [&](const std::string& routing) {
    const std::string path = dir + "/r.yaml";
    std::ofstream(path) << "name: r\nsegments:\n  - {tendon_radius: 0.01, length: 0.1}\n"
                        << routing;
    try {
      LoadRobotModel(path);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  EXPECT_NE(load_error("routing: [{angle: [0], distance: [0.01]}]\n").find("must list 3 tendons"),
            std::string::npos);
  const std::string two =
      "  - {angle: [2.1], distance: [0.01]}\n  - {angle: [4.2], distance: [0.01]}\n";
  EXPECT_NE(load_error("routing:\n  - {angle: [0], distance: [-0.01]}\n" + two)
                .find("r.yaml:5: routing: 'distance' must be in (0, 1) m"),
            std::string::npos);
  EXPECT_NE(load_error("routing:\n  - {angle: [0], distance: [0.01], slack: 0.5}\n" + two)
                .find("'slack' is at most 0.01 m"),
            std::string::npos);
  EXPECT_NE(
      load_error("routing:\n  - {angle: [0], distance: [0.01], twist: 1}\n" + two).find("twist"),
      std::string::npos);
  EXPECT_EQ(load_error("routing:\n  - {angle: [0], distance: [0.01]}\n" + two), "loaded");
}

// paper-sim-realistic's arm with a true routing off the drawing, per-tendon slack and a
// hand registration off by 10 degrees and centimetres; its compliance, friction and sag are the
// parts the calibration model does not have (docs/CALIBRATION.md, What is not modelled), so they
// are off here.
RobotModel TruthArm() {
  RobotModel m = LoadRobotModel("paper-sim-realistic");
  m.plant_model.tendon_stiffness = 0;
  m.plant_model.pretension = 0;
  m.plant_model.backlash = 0;
  m.plant_model.bending_stiffness = 0;
  m.plant_model.mass_per_length = 0;
  m.plant_model.slack = 0;
  m.plant_model.routing = PerturbedRouting(m, 21);
  m.tracker.tracker_to_base.linear() = BaseRotation(0.03, -0.02, 0.17);
  m.tracker.tracker_to_base.translation() = Vec3(0.012, -0.008, -0.05);
  m.tracker.tip_marker_offset = 0.005;
  return m;
}

// The start: the nominal drawing, the registration measured by hand to 5 cm below the base.
RobotModel HandStart() {
  RobotModel start = LoadRobotModel("paper-sim-realistic");
  start.plant_model = PlantModelConfig();
  start.tracker.tracker_to_base = Iso3::Identity();
  start.tracker.tracker_to_base.translation() = Vec3(0, 0, -0.05);
  return start;
}

// The truth in the calibration's layout: the plant's routing, offsets and slack, the drawing's
// lengths and the true registration and marker.
CalibrationParams TrueParams(const RobotModel& truth, const RobotModel& start) {
  RobotModel m = start;
  m.routing = truth.plant_model.routing;
  m.tracker = truth.tracker;
  return CalibrationParams(m);
}

// The fit told the synthetic tracker's noise (as --tip-noise and --axis-noise).
CalibrationOptions ToldTheNoise(const SyntheticOptions& so) {
  CalibrationOptions co;
  co.tip_sigma_mm = so.noise * 1e3;
  co.axis_sigma_deg = so.axis_noise / kDeg;
  return co;
}

TEST(Calibration, NoiseFreeDataRecoversEveryParameterExactly) {
  // The calibration's model is the plant's (compliance, play and sag off): without noise and
  // without the priors' pull toward the start, every fitted parameter comes back.
  const RobotModel truth = TruthArm();
  SyntheticOptions so;
  so.noise = 0;
  so.axis_noise = 0;
  so.amplitude = 0.012;
  so.sample_period = 0.2;
  const CalibrationData train = GenerateCalibrationData(truth, so);
  const RobotModel start = HandStart();
  CalibrationOptions co;
  co.prior_weight = 0;
  const CalibrationResult r = FitCalibration(start, train, co);
  EXPECT_TRUE(r.converged) << r.solver_report;
  EXPECT_LT(r.train.rmse, 1e-9);
  const CalibrationParams want = TrueParams(truth, start);
  for (int i = 0; i < want.size(); ++i) {
    const ParamInfo& info = want.info()[i];
    EXPECT_NEAR(r.fitted.values()[i], want.values()[i], info.angular() ? 1e-6 * kDeg : 1e-9)
        << info.name;
  }
}

TEST(Calibration, RecoversTheRealisticPlantsParametersThatTheDataIdentifies) {
  // 0.3 mm of tracker noise per axis and 0.2 deg on the coil's axis, the 21 train patterns at
  // 18 mm (docs/CALIBRATION.md, What it achieves), validated on 6 held-out random mixtures.
  const RobotModel truth = TruthArm();
  SyntheticOptions so;
  so.noise = 0.0003;
  so.amplitude = 0.018;
  const CalibrationData train = GenerateCalibrationData(truth, so);
  so.patterns = "validate";
  so.seed = 2;
  const CalibrationData validate = GenerateCalibrationData(truth, so);
  const RobotModel start = HandStart();
  const CalibrationOptions co = ToldTheNoise(so);
  const CalibrationResult r = FitCalibration(start, train, co);
  const ResidualStats val = EvaluateResiduals(r.fitted, start, validate);
  const ResidualStats val0 = EvaluateResiduals(r.start, start, validate);
  EXPECT_TRUE(r.converged) << r.solver_report;
  const CalibrationParams want = TrueParams(truth, start);
  int identified = 0;
  double worst_id_angle = 0, worst_id_length = 0, worst_angle = 0, worst_length = 0;
  for (int i = 0; i < want.size(); ++i) {
    const ParamInfo& info = want.info()[i];
    const double err = std::abs(r.fitted.values()[i] - want.values()[i]);
    (info.angular() ? worst_angle : worst_length) =
        std::max(info.angular() ? worst_angle : worst_length, err);
    if (r.identified[i]) {
      ++identified;
      (info.angular() ? worst_id_angle : worst_id_length) =
          std::max(info.angular() ? worst_id_angle : worst_id_length, err);
      // The target for every parameter the fit reports as identified.
      EXPECT_LT(err, info.angular() ? 0.5 * kDeg : 0.0001) << info.name;
    } else if (std::isfinite(r.stddev[i])) {
      // The rest are as far off as their standard deviation says, no more.
      EXPECT_LT(err, 4 * r.stddev[i]) << info.name << ": sd " << r.stddev[i];
    }
  }
  std::cout << "train rows " << train.rows.size() << ", fit " << r.fit_seconds << " s, "
            << r.iterations << " iterations; " << identified << " of " << want.size()
            << " identified, largest errors there " << worst_id_angle / kDeg << " deg and "
            << worst_id_length * 1e3 << " mm, among all " << worst_angle / kDeg << " deg and "
            << worst_length * 1e3 << " mm; validation RMSE " << val.rmse * 1e3 << " mm (start "
            << val0.rmse * 1e3 << " mm), mean removed " << val.rmse_mean_removed * 1e3 << " mm\n";
  // Not a vacuous list: every tendon's zero offset and slack, the registration's tilt.
  for (int t = 0; t < 9; ++t) {
    EXPECT_TRUE(r.identified[want.offset(t)]) << "t" << t + 1 << " offset";
    EXPECT_TRUE(r.identified[want.slack(t)]) << "t" << t + 1 << " slack";
  }
  EXPECT_TRUE(r.identified[want.rotation(0)] && r.identified[want.rotation(1)]);
  // The fit's residuals are the tracker's noise as the fit was told it.
  EXPECT_NEAR(r.residual_spread, 1, 0.1);
  // Held-out patterns: the residual is the tracker's noise (sqrt(3) sigma for |r|).
  EXPECT_LT(val.rmse, 1.15 * std::sqrt(3.0) * so.noise);
  EXPECT_GT(val0.rmse, 20 * val.rmse);

  // The coil's axis: at the fit its residual is the tracker's (sqrt(2) sigma across the axis),
  // and it tells the tendons apart better than the tip alone (docs/CALIBRATION.md, What it
  // achieves): the same rows without it leave every angle and distance less certain.
  EXPECT_EQ(r.train.axis_rows, train.rows.size());
  EXPECT_NEAR(r.train.axis_rmse, std::sqrt(2.0) * so.axis_noise, 0.1 * so.axis_noise);
  CalibrationData positions = train;
  for (CalibrationRow& row : positions.rows) row.has_axis = false;
  const CalibrationResult rp = FitCalibration(start, positions, co);
  EXPECT_EQ(rp.train.axis_rows, 0u);
  double sd_angle = 0, sd_angle_p = 0, sd_length = 0, sd_length_p = 0;
  int identified_p = 0;
  for (int i = 0; i < want.size(); ++i) {
    identified_p += rp.identified[i];
    const ParamKind k = want.info()[i].kind;
    if (!std::isfinite(r.stddev[i]) || (k != ParamKind::kAngle && k != ParamKind::kDistance)) {
      continue;
    }
    EXPECT_LT(r.stddev[i], rp.stddev[i]) << want.info()[i].name;
    if (k == ParamKind::kAngle) {
      sd_angle = std::max(sd_angle, r.stddev[i]);
      sd_angle_p = std::max(sd_angle_p, rp.stddev[i]);
    } else {
      sd_length = std::max(sd_length, r.stddev[i]);
      sd_length_p = std::max(sd_length_p, rp.stddev[i]);
    }
  }
  std::cout << "largest standard deviations with the coil axis " << sd_angle / kDeg << " deg, "
            << sd_length * 1e3 << " mm (" << identified << " identified); tip alone "
            << sd_angle_p / kDeg << " deg, " << sd_length_p * 1e3 << " mm (" << identified_p
            << ")\n";
  EXPECT_GT(identified, identified_p);
}

TEST(Calibration, WithAPreciseTrackerEveryParameterIsRecoveredWithinTheTarget) {
  // 0.05 mm and 0.05 degree (an optical tracker's noise): the data now identifies every free
  // parameter, and each comes back within 0.1 mm / 0.5 degree and within 4 of its standard
  // deviation. The priors, weighed against the data in the tracker's noise, pull nothing off
  // the truth (weighed as if the noise were 1 mm they held the weakest 0.46 degree off, more
  // than four standard deviations).
  const RobotModel truth = TruthArm();
  SyntheticOptions so;
  so.noise = 0.00005;
  so.axis_noise = 0.05 * kDeg;
  so.amplitude = 0.018;
  const CalibrationData train = GenerateCalibrationData(truth, so);
  const RobotModel start = HandStart();
  const CalibrationResult r = FitCalibration(start, train, ToldTheNoise(so));
  EXPECT_TRUE(r.converged) << r.solver_report;
  EXPECT_NEAR(r.residual_spread, 1, 0.1);
  const CalibrationParams want = TrueParams(truth, start);
  int fitted = 0, identified = 0;
  double worst_angle = 0, worst_length = 0;
  for (int i = 0; i < want.size(); ++i) {
    if (!std::isfinite(r.stddev[i])) continue;  // held
    const ParamInfo& info = want.info()[i];
    const double err = std::abs(r.fitted.values()[i] - want.values()[i]);
    ++fitted;
    identified += r.identified[i];
    (info.angular() ? worst_angle : worst_length) =
        std::max(info.angular() ? worst_angle : worst_length, err);
    EXPECT_LT(err, info.angular() ? 0.5 * kDeg : 0.0001) << info.name;
    EXPECT_LT(err, 4 * r.stddev[i]) << info.name << ": sd " << r.stddev[i];
  }
  std::cout << "precise tracker: " << identified << " of " << fitted
            << " fitted parameters identified, largest errors " << worst_angle / kDeg << " deg and "
            << worst_length * 1e3 << " mm, fit " << r.fit_seconds << " s\n";
  EXPECT_EQ(identified, fitted);
  EXPECT_EQ(fitted, want.size() - 4);  // all but the gauge angle and the three lengths
}

TEST(Calibration, WithTheUnmodelledCompliancePlayAndSagTheFitStillTakesOffMostOfTheError) {
  // The whole paper-sim-realistic plant: EA 10 kN at 5 N, 0.15 mm play, EI 0.05 N m^2 sagging
  // under 0.03 kg/m, none of which the calibration models (docs/CALIBRATION.md).
  RobotModel truth = LoadRobotModel("paper-sim-realistic");
  const RobotModel ideal = TruthArm();
  truth.plant_model.routing = ideal.plant_model.routing;
  truth.tracker = ideal.tracker;
  SyntheticOptions so;
  const CalibrationData train = GenerateCalibrationData(truth, so);
  so.patterns = "validate";
  so.seed = 2;
  const CalibrationData validate = GenerateCalibrationData(truth, so);
  const RobotModel start = HandStart();
  const CalibrationResult r = FitCalibration(start, train);
  const ResidualStats val = EvaluateResiduals(r.fitted, start, validate);
  const ResidualStats val0 = EvaluateResiduals(r.start, start, validate);
  std::cout << "unmodelled effects on: validation RMSE " << val.rmse * 1e3 << " mm, mean removed "
            << val.rmse_mean_removed * 1e3 << " mm (start " << val0.rmse * 1e3 << " / "
            << val0.rmse_mean_removed * 1e3 << " mm), p95 " << val.p95 * 1e3 << " mm, fit "
            << r.fit_seconds << " s\n";
  // Six times better than the drawing; with the constant offset forgiven, the sag of the
  // leaning patterns is what stays (docs/CALIBRATION.md, What it achieves).
  EXPECT_LT(val.rmse, 0.2 * val0.rmse);
  // The report says the model misses more than the tracker's noise.
  EXPECT_GT(r.residual_spread, 3);
  EXPECT_LT(val.rmse_mean_removed, 0.6 * val0.rmse_mean_removed);
}

TEST(CalibrationData, BadRowsAreReportedWithTheirLineAndSkipped) {
  const std::string path = TempDir() + "/d.csv";
  std::ofstream(path) << "timestamp,a1,a2,a3,tip_x,tip_y,tip_z,pattern_label\n"
                         "0,1,0,0,1,2,120,one\n"
                         "1,nan,0,0,1,2,120,one\n"
                         "2,1,0,,1,2,120,one\n"
                         "3,1,0,0,1,2\n"
                         "4,1,0,x,1,2,120,one\n"
                         "5,1,0,0,1,inf,120,two\n"
                         "6,2,1,0,1,2,119,two\n";
  CalibrationData d;
  ReadCalibrationCsv(path, {"a1", "a2", "a3"}, &d);
  ASSERT_EQ(d.rows.size(), 2u);
  EXPECT_EQ(d.rows[1].line, 8);
  EXPECT_NEAR(d.rows[1].pulls[0], 0.002, 1e-15);
  EXPECT_NEAR(d.rows[1].tip[2], 0.119, 1e-15);
  EXPECT_EQ(d.rows[1].label, "two");
  ASSERT_EQ(d.skipped.size(), 5u);
  EXPECT_NE(d.skipped[0].find("d.csv:3: non-finite value 'nan' in column 'a1'"), std::string::npos)
      << d.skipped[0];
  EXPECT_NE(d.skipped[1].find("d.csv:4: missing value in column 'a3'"), std::string::npos);
  EXPECT_NE(d.skipped[2].find("d.csv:5: 6 fields, the header has 8"), std::string::npos);
  EXPECT_NE(d.skipped[3].find("d.csv:6: 'x' is not a number"), std::string::npos);
  EXPECT_NE(d.skipped[4].find("d.csv:7: non-finite value 'inf' in column 'tip_y'"),
            std::string::npos);
  // Too few rows, and a tendon that never moves, are refused with the reason.
  try {
    CheckCalibrationData(d, 3, 30, 0.001, {"a1", "a2", "a3"});
    ADD_FAILURE() << "too few rows accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("2 usable rows; a fit of this model needs at least 30"),
              std::string::npos)
        << e.what();
  }
  try {
    CheckCalibrationData(d, 3, 2, 0.001, {"a1", "a2", "a3"});
    ADD_FAILURE() << "unexcited tendon accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tendon 3 ('a3') moves only 0 mm"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ReadCalibrationCsv(path, {"a1", "a2", "a9"}, &d), ConfigError);
  EXPECT_THROW(ReadCalibrationCsv(path + ".none", {"a1"}, &d), ConfigError);
}

TEST(CalibrationData, TheCoilAxisIsReadAsAUnitVectorOrAsTheTrackersQuaternion) {
  const std::string dir = TempDir();
  // The Aurora's quaternion q0 qx qy qz: 90 degrees about x turns the sensor's z to -y.
  const double h = std::sqrt(0.5);
  std::ofstream(dir + "/q.csv") << "a1,a2,a3,tip_x,tip_y,tip_z,q0,qx,qy,qz\n"
                                << "1,0,0,1,2,120," << h << "," << h << ",0,0\n"
                                << "1,0,0,1,2,120,1.5,0,0,0\n"
                                << "1,0,0,1,2,120,1,0,0,\n";
  CalibrationData d;
  ReadCalibrationCsv(dir + "/q.csv", {"a1", "a2", "a3"}, &d);
  ASSERT_EQ(d.rows.size(), 1u);
  EXPECT_TRUE(d.rows[0].has_axis);
  EXPECT_LT((d.rows[0].axis - Vec3(0, -1, 0)).norm(), 1e-12);
  ASSERT_EQ(d.skipped.size(), 2u);
  EXPECT_NE(d.skipped[0].find("q.csv:3: quaternion q0..qz has norm 1.5"), std::string::npos)
      << d.skipped[0];
  EXPECT_NE(d.skipped[1].find("q.csv:4: missing value in column 'qz'"), std::string::npos)
      << d.skipped[1];
  // As a unit vector; one that is far from unit is a wrong column, not noise.
  std::ofstream(dir + "/a.csv") << "a1,a2,a3,tip_x,tip_y,tip_z,axis_x,axis_y,axis_z\n"
                                   "1,0,0,1,2,120,0,0.6,0.8\n"
                                   "1,0,0,1,2,120,0,0,2\n";
  CalibrationData a;
  ReadCalibrationCsv(dir + "/a.csv", {"a1", "a2", "a3"}, &a);
  ASSERT_EQ(a.rows.size(), 1u);
  EXPECT_LT((a.rows[0].axis - Vec3(0, 0.6, 0.8)).norm(), 1e-15);
  ASSERT_EQ(a.skipped.size(), 1u);
  EXPECT_NE(a.skipped[0].find("a.csv:3: axis_x..axis_z has length 2"), std::string::npos)
      << a.skipped[0];
  // Without either, the rows have no axis; half a group or both groups are refused.
  CalibrationData none;
  std::ofstream(dir + "/n.csv") << "a1,a2,a3,tip_x,tip_y,tip_z\n1,0,0,1,2,120\n";
  ReadCalibrationCsv(dir + "/n.csv", {"a1", "a2", "a3"}, &none);
  ASSERT_EQ(none.rows.size(), 1u);
  EXPECT_FALSE(none.rows[0].has_axis);
  auto refusal = [&](const std::string& header) {
    std::ofstream(dir + "/r.csv") << header << "\n";
    try {
      CalibrationData r;
      ReadCalibrationCsv(dir + "/r.csv", {"a1", "a2", "a3"}, &r);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal("a1,a2,a3,tip_x,tip_y,tip_z,axis_x,axis_z")
                .find("r.csv:1: the coil's axis lacks 'axis_y' in the header"),
            std::string::npos);
  EXPECT_NE(refusal("a1,a2,a3,tip_x,tip_y,tip_z,q0,qx").find("lacks 'qy', 'qz'"),
            std::string::npos);
  EXPECT_NE(refusal("a1,a2,a3,tip_x,tip_y,tip_z,axis_x,axis_y,axis_z,q0,qx,qy,qz")
                .find("give the coil's axis one way"),
            std::string::npos);
}

}  // namespace
}  // namespace tendril
