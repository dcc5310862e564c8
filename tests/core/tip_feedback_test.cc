// The haptic feedback vector (core/planner/tip_feedback.h, docs/INTERFACE.md, Feedback):
// v_rep at the tip's PSP over k * rho0, at most unit length.
#include "core/planner/tip_feedback.h"

#include <gtest/gtest.h>

#include <vector>

namespace tendril {
namespace {

std::vector<PspDiagnostics> Psps(const Vec3& tip_v_rep) {
  std::vector<PspDiagnostics> psps;
  for (int s = 0; s < 3; ++s) {
    for (int k = 1; k <= 3; ++k) {
      PspDiagnostics d;
      d.segment = s;
      d.xi = k / 3.0;
      d.v_rep = Vec3(0.5, 0.5, 0.5);  // elsewhere on the body: not the tip's
      psps.push_back(d);
    }
  }
  psps.back().v_rep = tip_v_rep;
  return psps;
}

TEST(TipFeedback, IsTheTipRepulsionOverTheAttractionAtOneRho0) {
  PlannerParams p;
  p.k = 5;
  p.rho0 = 0.025;  // k rho0 = 0.125 m/s
  const auto psps = Psps(Vec3(0, -0.0625, 0.025));
  const Vec3 f = TipFeedback(p, psps.data(), static_cast<int>(psps.size()));
  EXPECT_NEAR(f.x(), 0, 1e-15);
  EXPECT_NEAR(f.y(), -0.5, 1e-15);
  EXPECT_NEAR(f.z(), 0.2, 1e-15);
  EXPECT_EQ(TipPsp(psps.data(), static_cast<int>(psps.size())), &psps.back());
}

TEST(TipFeedback, SaturatesAtUnitLengthKeepingTheDirection) {
  PlannerParams p;
  const auto psps = Psps(Vec3(3, 0, -4));
  const Vec3 f = TipFeedback(p, psps.data(), static_cast<int>(psps.size()));
  EXPECT_NEAR(f.norm(), 1, 1e-15);
  EXPECT_NEAR(f.x(), 0.6, 1e-15);
  EXPECT_NEAR(f.z(), -0.8, 1e-15);
}

TEST(TipFeedback, ZeroWithoutATipPspOrWithNonFiniteRepulsion) {
  PlannerParams p;
  auto psps = Psps(Vec3(0.01, 0, 0));
  psps.pop_back();  // the last segment's xi = 1 is gone; segment 1's xi = 1 is now the tip-most
  EXPECT_EQ(TipPsp(psps.data(), static_cast<int>(psps.size()))->segment, 1);
  EXPECT_TRUE(TipFeedback(p, nullptr, 0).isZero());
  auto bad = Psps(Vec3(std::nan(""), 0, 0));
  EXPECT_TRUE(TipFeedback(p, bad.data(), static_cast<int>(bad.size())).isZero());
}

}  // namespace
}  // namespace tendril
