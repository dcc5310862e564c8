// The calibration row cost's derivatives (core/calibrate/calibration_cost.h): the two-stage cost
// (shapes analytically, the chain automatically) against automatic derivatives through the whole
// model, for arms of one to four segments, rows inside and outside the tendons' slack bands,
// with and without the coil's axis, with and without derivatives asked for; and against central
// differences.
#include "core/calibrate/calibration_cost.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "core/model/robot_model.h"

namespace tendril {
namespace {

// paper-sim's segments, `n` of them.
RobotModel Arm(int n) {
  RobotModel m = LoadRobotModel("paper-sim");
  m.segments.resize(1);
  while (static_cast<int>(m.segments.size()) < n) m.segments.push_back(m.segments[0]);
  return m;
}

// Parameters off the drawing (every routing entry, offset and slack, the registration, the marker)
// and a row of pulls up to 12 mm with a measured tip and axis near the prediction.
struct Case {
  std::unique_ptr<CalibrationParams> layout;
  std::vector<double> values;
  CalibrationRow row;
};

Case MakeCase(int n, bool axis, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Case c;
  c.layout = std::make_unique<CalibrationParams>(Arm(n));
  c.values = c.layout->values();
  for (int i = 0; i < c.layout->size(); ++i) {
    const ParamInfo& info = c.layout->info()[i];
    switch (info.kind) {
      case ParamKind::kAngle:
        c.values[i] += 0.05 * u(rng);
        break;
      case ParamKind::kDistance:
        c.values[i] += 0.001 * u(rng);
        break;
      case ParamKind::kOffset:
        c.values[i] = 0.002 * u(rng);
        break;
      case ParamKind::kSlack:
        c.values[i] = 0.0005 + 0.0005 * u(rng);
        break;
      case ParamKind::kRotation:
        c.values[i] = 0.3 * u(rng);
        break;
      case ParamKind::kTranslation:
        c.values[i] = 0.05 * u(rng);
        break;
      case ParamKind::kMarker:
        c.values[i] = 0.005;
        break;
      case ParamKind::kLength:
        c.values[i] += 0.002 * u(rng);
        break;
    }
  }
  c.row.pulls = VecQ::Zero(3 * n);
  for (int t = 0; t < 3 * n; ++t) c.row.pulls[t] = 0.012 * u(rng);
  // One tendon inside its slack band: no derivative through its offset or slack.
  c.row.pulls[0] = c.values[c.layout->offset(0)] + 0.5 * c.values[c.layout->slack(0)];
  c.row.tip = Vec3(0.01 * u(rng), 0.01 * u(rng), 0.3);
  c.row.has_axis = axis;
  c.row.axis = Vec3(0.1 * u(rng), 0.1 * u(rng), 1).normalized();
  return c;
}

// Residuals and the Jacobian (residual-major, a column per parameter) of `cost` at `values`.
void Evaluate(const ceres::CostFunction& cost, const std::vector<double>& values,
              std::vector<double>* r, std::vector<std::vector<double>>* jac) {
  const int np = static_cast<int>(values.size());
  const int nr = cost.num_residuals();
  std::vector<const double*> p(np);
  for (int i = 0; i < np; ++i) p[i] = &values[i];
  r->assign(nr, 0);
  jac->assign(np, std::vector<double>(nr, 0));
  std::vector<double*> j(np);
  for (int i = 0; i < np; ++i) j[i] = (*jac)[i].data();
  ASSERT_TRUE(cost.Evaluate(p.data(), r->data(), j.data()));
}

TEST(CalibrationCost, TheTwoStageJacobianIsTheAutomaticOne) {
  for (int n = 1; n <= kMaxChainSegments + 1; ++n) {
    for (bool axis : {false, true}) {
      for (unsigned seed = 1; seed <= 3; ++seed) {
        const Case c = MakeCase(n, axis, seed * 31 + n);
        const std::array<double, 6> base{0.01, -0.02, 0.03, 0.1, -0.05, 0.2};
        const std::unique_ptr<ceres::CostFunction> two(
            MakeRowCost(c.layout.get(), &c.row, base, 1e3 / 0.3, 180 / (M_PI * 0.2)));
        const std::unique_ptr<ceres::CostFunction> ref(
            MakeAutoDiffRowCost(c.layout.get(), &c.row, base, 1e3 / 0.3, 180 / (M_PI * 0.2)));
        ASSERT_EQ(two->num_residuals(), axis ? 6 : 3);
        ASSERT_EQ(two->parameter_block_sizes().size(), c.values.size());
        std::vector<double> r2, r1;
        std::vector<std::vector<double>> j2, j1;
        Evaluate(*two, c.values, &r2, &j2);
        Evaluate(*ref, c.values, &r1, &j1);
        double scale = 0;
        for (const auto& col : j1) {
          for (double v : col) scale = std::max(scale, std::abs(v));
        }
        ASSERT_GT(scale, 1.0);
        for (int k = 0; k < two->num_residuals(); ++k) EXPECT_NEAR(r2[k], r1[k], 1e-9);
        // The residual alone (the solver's trial steps) is the same as with the derivatives.
        std::vector<const double*> p;
        for (const double& v : c.values) p.push_back(&v);
        std::vector<double> r0(two->num_residuals());
        ASSERT_TRUE(two->Evaluate(p.data(), r0.data(), nullptr));
        for (int k = 0; k < two->num_residuals(); ++k)
          EXPECT_NEAR(r0[k], r2[k], 1e-12 * std::abs(r2[k]));
        for (size_t i = 0; i < c.values.size(); ++i) {
          for (int k = 0; k < two->num_residuals(); ++k) {
            EXPECT_NEAR(j2[i][k], j1[i][k], 1e-10 * scale)
                << n << " segments, " << c.layout->info()[i].name << ", residual " << k;
          }
        }
        // The tendon inside its slack band: no slope through its offset and slack.
        for (int k = 0; k < two->num_residuals(); ++k) {
          EXPECT_EQ(j2[c.layout->offset(0)][k], 0.0);
          EXPECT_EQ(j2[c.layout->slack(0)][k], 0.0);
        }
      }
    }
  }
}

TEST(CalibrationCost, TheJacobianMatchesCentralDifferences) {
  const Case c = MakeCase(3, true, 7);
  const std::array<double, 6> base{0, 0, 0, 0, 0, 0};
  const std::unique_ptr<ceres::CostFunction> cost(
      MakeRowCost(c.layout.get(), &c.row, base, 1.0, 1.0));
  std::vector<double> r;
  std::vector<std::vector<double>> jac;
  Evaluate(*cost, c.values, &r, &jac);
  for (size_t i = 0; i < c.values.size(); ++i) {
    const double h = 1e-7;
    std::vector<double> plus = c.values, minus = c.values, rp, rm;
    plus[i] += h;
    minus[i] -= h;
    std::vector<std::vector<double>> unused;
    Evaluate(*cost, plus, &rp, &unused);
    Evaluate(*cost, minus, &rm, &unused);
    for (int k = 0; k < 6; ++k) {
      EXPECT_NEAR(jac[i][k], (rp[k] - rm[k]) / (2 * h), 1e-6) << c.layout->info()[i].name;
    }
  }
}

}  // namespace
}  // namespace tendril
