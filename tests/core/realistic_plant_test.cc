// The plant that is not the model: each effect against its closed form, the ideal default against
// SimulatedPlant, the robot-file block, and the tip error against constant curvature.
#include "core/loop/realistic_plant.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <vector>

#include "core/base/config_error.h"
#include "tests/temp_dir.h"

namespace tendril {
namespace {

RobotModel Arm(int segments) {
  RobotModel m;
  m.name = "test";
  m.segments.resize(segments);
  return m;
}

// Drives both plants with the same random commands: the ideal realistic plant is SimulatedPlant.
TEST(RealisticPlant, IdealConfigurationIsTheSimulatedPlant) {
  const RobotModel m = Arm(3);
  ASSERT_TRUE(m.plant_model.Ideal());
  VecQ q0 = m.NeutralQ();
  q0[TendonIndex(0, 0)] = 0.11;
  SimulatedPlant sim(m, q0);
  RealisticPlant real(m, q0);
  std::string error;
  ASSERT_TRUE(sim.Start(&error) && real.Start(&error)) << error;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  PlantReading a, b;
  for (int k = 0; k < 500; ++k) {
    VecQ qdot = VecQ::Zero(m.dof());
    for (int i = kBaseDof; i < m.dof(); ++i) qdot[i] = u(rng);
    sim.Command(qdot, 0.001);
    real.Command(qdot, 0.001);
  }
  sim.Read(&a);
  real.Read(&b);
  EXPECT_EQ(a.q, b.q);
  EXPECT_LT((a.tip - b.tip).norm(), 1e-12);
  EXPECT_LT((real.body().Point(1, 0.37) -
             [&] {
               KinematicsWorkspace ws;
               UpdateKinematics(m, a.q, &ws);
               return PointPosition(ws, 1, 0.37);
             }())
                .norm(),
            1e-12);
}

// A straight horizontal cantilever under its own weight: Euler-Bernoulli gives the tip deflection
// w L^4 / (8 EI) and the tip slope w L^3 / (6 EI).
TEST(RealisticPlant, GravitySagMatchesTheCantilever) {
  RobotModel m = Arm(1);
  m.plant_model.bending_stiffness = 0.5;
  m.plant_model.mass_per_length = 0.05;
  VecQ q = m.NeutralQ();
  q[4] = M_PI / 2;  // pitch: the arm leaves the base along world +x
  TrueBody body;
  KinematicsWorkspace ws;
  body.Update(m, q, &ws);
  const double L = 0.12, w = 0.05 * 9.81, EI = 0.5;
  const double expect = w * std::pow(L, 4) / (8 * EI);
  EXPECT_NEAR(-body.tip().z(), expect, 0.03 * expect);
  EXPECT_NEAR(body.tip().x(), L, 1e-6);
  const double slope = -body.tip_axis().z() / body.tip_axis().x();
  EXPECT_NEAR(slope, w * L * L * L / (6 * EI), 0.03 * w * L * L * L / (6 * EI));
  // Pointing up the arm does not sag.
  body.Update(m, m.NeutralQ(), &ws);
  EXPECT_LT((body.tip() - Vec3(0, 0, L)).norm(), 1e-12);
}

// Friction: the tendon side follows the motor only outside a play band of half-width b.
TEST(RealisticPlant, FrictionLagsTheCommandByTheBacklashBand) {
  RobotModel m = Arm(1);
  m.plant_model.backlash = 0.0005;
  RealisticPlant plant(m, m.NeutralQ());
  std::string error;
  ASSERT_TRUE(plant.Start(&error)) << error;
  VecQ qdot = VecQ::Zero(m.dof());
  const int t = TendonIndex(0, 0);
  qdot[t] = -0.01;  // shorten by 2 mm
  for (int k = 0; k < 200; ++k) plant.Command(qdot, 0.001);
  EXPECT_NEAR(plant.motor_q()[t], 0.118, 1e-9);
  EXPECT_NEAR(plant.effective_q()[t], 0.1185, 1e-9);  // lags by b
  qdot[t] = 0.01;  // reverse by 0.8 mm: inside the band 2b, nothing moves
  for (int k = 0; k < 80; ++k) plant.Command(qdot, 0.001);
  EXPECT_NEAR(plant.effective_q()[t], 0.1185, 1e-9);
  for (int k = 0; k < 120; ++k) plant.Command(qdot, 0.001);  // 2 mm back: lags the other way
  EXPECT_NEAR(plant.effective_q()[t], 0.12 - 0.0005, 1e-9);
}

// Slack: a dead band around the normal length; compliance: stretch T L / EA.
TEST(RealisticPlant, SlackIsADeadBandAndTendonsStretchUnderTension) {
  RobotModel m = Arm(1);
  m.plant_model.slack = 0.001;
  VecQ q = m.NeutralQ(), eff;
  q[TendonIndex(0, 0)] = 0.1195;
  EffectiveTendons(m, q, &eff);
  EXPECT_EQ(eff[TendonIndex(0, 0)], 0.12);
  q[TendonIndex(0, 0)] = 0.115;
  EffectiveTendons(m, q, &eff);
  EXPECT_NEAR(eff[TendonIndex(0, 0)], 0.116, 1e-12);

  m.plant_model.slack = 0;
  m.plant_model.tendon_stiffness = 2000;
  m.plant_model.pretension = 10;
  EffectiveTendons(m, m.NeutralQ(), &eff);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(eff[TendonIndex(0, j)], 0.12 * (1 + 10.0 / 2000), 1e-12);
  // Bent: the pulled (shortest) tendon carries the bending moment and stretches most; the arm
  // bends less than commanded.
  m.plant_model.bending_stiffness = 0.05;
  q = m.NeutralQ();
  q.segment<3>(TendonIndex(0, 0)) = TendonsFromArc(m.segments[0], 8.0, 0.0, 0.12);
  EffectiveTendons(m, q, &eff);
  const double stretch0 = eff[TendonIndex(0, 0)] / q[TendonIndex(0, 0)] - 1;
  const double stretch1 = eff[TendonIndex(0, 1)] / q[TendonIndex(0, 1)] - 1;
  // Tension of tendon 1 from the shape it produces (a fixed point): 2/3 EI/d (u.e_1 - u.e_2).
  const SegmentShape sh = ShapeFromTendons(m.segments[0], eff.segment<3>(TendonIndex(0, 0)));
  EXPECT_NEAR(stretch0, (10 + 2.0 / 3 * 0.05 / 0.0134 * sh.kappa() * 1.5) / 2000, 1e-5);
  EXPECT_NEAR(stretch1, 10.0 / 2000, 1e-5);
  EXPECT_LT(sh.kappa(), 8.0 * 0.97);
}

// The tracker sees the true tip at its sample times, delivered `latency` late.
TEST(RealisticPlant, TrackerFramesCarryTheirSampleTime) {
  RobotModel m = Arm(1);
  RealisticPlant::Options o;
  o.tracker_period = 0.025;
  o.tracker_latency = 0.01;
  RealisticPlant plant(m, m.NeutralQ(), o);
  std::string error;
  ASSERT_TRUE(plant.Start(&error)) << error;
  VecQ qdot = VecQ::Zero(m.dof());
  qdot[TendonIndex(0, 0)] = -0.01;
  std::vector<Vec3> truth;
  PlantReading r;
  for (int k = 0; k < 100; ++k) {
    truth.push_back(plant.body().tip());  // at time k ms
    plant.Read(&r);
    if (k < 10) {
      EXPECT_FALSE(r.tip_measured) << k;
    } else {
      ASSERT_TRUE(r.tip_measured);
      const double expect_t = std::floor((k - 10) / 25.0) * 0.025;
      EXPECT_NEAR(r.tip_time_s, expect_t, 1e-9) << k;
      EXPECT_LT((r.tip - truth[std::lround(expect_t * 1000)]).norm(), 1e-12) << k;
    }
    plant.Command(qdot, 0.001);
  }
}

// Random bent configurations: the tip of the realistic plant against the constant-curvature tip of
// the motor-side tendons (what the planner believes). Prints median and max.
struct TipErrorStats {
  double median = 0, max = 0;
};
TipErrorStats TipErrorAgainstModel(const RobotModel& m, int samples) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> err;
  VecQ eff;
  TrueBody body;
  KinematicsWorkspace ws;
  for (int k = 0; k < samples; ++k) {
    VecQ q = m.NeutralQ();
    for (int i = 0; i < m.num_segments(); ++i) {
      const SegmentSpec& s = m.segments[i];
      const double kappa = u(rng) * 0.5 * s.max_strain / s.tendon_radius;
      q.segment<3>(TendonIndex(i, 0)) =
          TendonsFromArc(s, kappa, 2 * M_PI * u(rng), s.normal_length);
    }
    EffectiveTendons(m, q, &eff);
    body.Update(m, eff, &ws);
    err.push_back((body.tip() - TipPosition(m, q)).norm());
  }
  std::sort(err.begin(), err.end());
  return {err[err.size() / 2], err.back()};
}

TEST(RealisticPlant, TipErrorAgainstConstantCurvatureIsInTheLiteratureRange) {
  // The literature's 2-5 mm are for arms of this size (paper-sim: 3 x 0.12 m); the prototype is
  // one such segment.
  struct Expect {
    const char* name;
    double median_lo, median_hi, max_hi;
  };
  for (const Expect& e : {Expect{"paper-sim-realistic", 0.002, 0.005, 0.010},
                          Expect{"prototype-realistic", 0.0005, 0.003, 0.005}}) {
    const RobotModel m = LoadRobotModel(e.name);
    ASSERT_FALSE(m.plant_model.Ideal());
    const TipErrorStats st = TipErrorAgainstModel(m, 1000);
    std::printf(
        "%s: tip error vs CC over 1000 random configurations: median %.2f mm, max %.2f mm\n",
        e.name, 1e3 * st.median, 1e3 * st.max);
    EXPECT_GT(st.median, e.median_lo) << e.name;
    EXPECT_LT(st.median, e.median_hi) << e.name;
    EXPECT_LT(st.max, e.max_hi) << e.name;
  }
}

TEST(RealisticPlant, FactoryPicksThePlantTheRobotFileAsksFor) {
  EXPECT_STREQ(
      MakeModelPlant(LoadRobotModel("paper-sim"), LoadRobotModel("paper-sim").NeutralQ())->Name(),
      "sim");
  const RobotModel m = LoadRobotModel("paper-sim-realistic");
  EXPECT_STREQ(MakeModelPlant(m, m.NeutralQ())->Name(), "realistic");
}

std::string RobotError(const std::string& block) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  const std::string path = tmp_dir.File("plant_model_robot.yaml");
  std::ofstream(path) << "name: t\nsegments:\n  - {length: 0.12}\n" << block;
  try {
    LoadRobotModel(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RealisticPlant, RobotFileBlockIsValidatedWithFileAndLine) {
  EXPECT_EQ(RobotError("plant_model: {slack: 0.0005, backlash: 0.0003}\n"), "");
  EXPECT_EQ(RobotError("estimation: {homing_tolerance: 0.003}\n"), "");
  const std::string neg = RobotError("plant_model:\n  slack: -0.001\n");
  EXPECT_NE(neg.find("plant_model_robot.yaml:5:"), std::string::npos) << neg;
  EXPECT_NE(neg.find("'slack' must be >= 0"), std::string::npos) << neg;
  EXPECT_NE(RobotError("plant_model: {friction: 1}\n").find("friction"), std::string::npos);
  EXPECT_NE(RobotError("plant_model: {bending_stiffness: 0.1}\n").find("mass_per_length"),
            std::string::npos);
  EXPECT_NE(RobotError("plant_model: {pretension: 5}\n").find("tendon_stiffness"),
            std::string::npos);
  EXPECT_NE(RobotError("estimation:\n  homing_tolerance: 0\n").find(":5:"), std::string::npos);
}

}  // namespace
}  // namespace tendril
