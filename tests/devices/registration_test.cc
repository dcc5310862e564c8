// Rigid registration from point pairs, and the drives/tracker keys of the robot file.
#include "devices/registration.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "core/base/config_error.h"
#include "core/model/robot_model.h"
#include "devices/epos4.h"
#include "tests/temp_dir.h"

namespace tendril::devices {
namespace {

TEST(DevicesRegistration, RecoversAKnownTransformFromNoisyPairs) {
  Iso3 truth = Iso3::Identity();
  truth.linear() = Eigen::AngleAxisd(0.7, Vec3(0.2, -1, 0.4).normalized()).toRotationMatrix();
  truth.translation() = Vec3(0.1, -0.25, 0.3);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  std::normal_distribution<double> noise(0, 1e-4);
  std::vector<Vec3> a, b;
  for (int i = 0; i < 30; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    a.push_back(p);
    b.push_back(truth * p + Vec3(noise(rng), noise(rng), noise(rng)));
  }
  RigidFit fit;
  std::string error;
  ASSERT_TRUE(FitRigidTransform(a, b, &fit, &error)) << error;
  EXPECT_LT((fit.transform.linear() - truth.linear()).norm(), 2e-3);
  EXPECT_LT((fit.transform.translation() - truth.translation()).norm(), 2e-4);
  EXPECT_LT(fit.rms, 3e-4);
  EXPECT_NEAR(fit.transform.linear().determinant(), 1.0, 1e-12);
}

TEST(DevicesRegistration, RejectsDegenerateInput) {
  RigidFit fit;
  std::string error;
  EXPECT_FALSE(FitRigidTransform({Vec3::Zero(), Vec3::UnitX()}, {Vec3::Zero(), Vec3::UnitX()}, &fit,
                                 &error));
  std::vector<Vec3> line = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0)};
  EXPECT_FALSE(FitRigidTransform(line, line, &fit, &error));
  EXPECT_NE(error.find("collinear"), std::string::npos);
}

TEST(DevicesRobotConfig, PrototypeDrivesAndTracker) {
  const RobotModel m = LoadRobotModel("prototype");
  EXPECT_EQ(m.drives.gear_ratio, 128);
  EXPECT_EQ(m.drives.node_ids, (std::array<int, 3>{1, 2, 3}));
  EXPECT_EQ(m.drives.counts_per_turn, 2048);
  EXPECT_NEAR(m.tracker.tracker_to_base.translation().z(), -0.05, 1e-12);
  // One motor turn moves the tendon 2 pi r / 128.
  EXPECT_NEAR(TendonMetersPerCount(m.drives) * 2048 * 128, 2 * M_PI * 0.005, 1e-12);
  // 10 mm/s of tendon = 2 rad/s at the pulley = 256 rad/s at the motor = 2445 rpm.
  EXPECT_EQ(TendonSpeedToRpm(m.drives, 0.01), 2445);
  EXPECT_NEAR(RpmToTendonSpeed(m.drives, 2445), 0.01, 1e-5);
}

TEST(DevicesRobotConfig, BadDriveKeysNameFileAndLine) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  const std::string path = tmp_dir.File("bad_drives.yaml");
  std::ofstream(path) << "name: x\nsegments:\n  - {length: 0.12}\ndrives:\n"
                         "  node_ids: [1, 1, 2]\n";
  try {
    LoadRobotModel(path);
    FAIL() << "accepted duplicate node ids";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_drives.yaml:5"), std::string::npos) << e.what();
  }
  // A staleness budget beyond the fault table's 100 ms is refused where it is written.
  std::ofstream(path) << "name: x\nsegments:\n  - {length: 0.12}\ndrives:\n"
                         "  reply_timeout: 0.02\n  stale_limit: 0.2\n";
  try {
    LoadRobotModel(path);
    FAIL() << "accepted stale_limit 0.2 s";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_drives.yaml:6"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("stale_limit"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "name: x\nsegments:\n  - {length: 0.12}\ndrives:\n  max_missed: 0\n";
  EXPECT_THROW(LoadRobotModel(path), ConfigError);
  std::ofstream(path) << "name: x\nsegments:\n  - {length: 0.12}\ntracker:\n  baud: 14400\n";
  EXPECT_THROW(LoadRobotModel(path), ConfigError);
  std::ofstream(path) << "name: x\nsegments:\n  - {length: 0.12}\ntracker:\n  rate: 1\n";
  EXPECT_THROW(LoadRobotModel(path), ConfigError);
}

}  // namespace
}  // namespace tendril::devices
