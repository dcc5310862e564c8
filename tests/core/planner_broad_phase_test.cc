// The planner's sphere broad phase (docs/ARCHITECTURE.md, Distances: the sphere broad
// phase) against the all-pairs loops: random arms among random spheres, in the paper's and the
// whole-body mode, must give the same output bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "core/model/kinematics.h"
#include "core/planner/planner.h"
#include "core/world/scenario.h"

namespace tendril {
namespace {

bool SameBits(double a, double b) {
  std::uint64_t x, y;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

bool SameBits(const Vec3& a, const Vec3& b) {
  return SameBits(a[0], b[0]) && SameBits(a[1], b[1]) && SameBits(a[2], b[2]);
}

// The first field in which two diagnostics differ, or "".
std::string DiagnosticsDiffer(const PspDiagnostics& a, const PspDiagnostics& b) {
  if (a.segment != b.segment || !SameBits(a.xi, b.xi)) return "point";
  if (!SameBits(a.position, b.position)) return "position";
  if (!SameBits(a.min_rho, b.min_rho)) return "min_rho";
  if (a.active != b.active) return "active";
  if (!SameBits(a.v_rep, b.v_rep)) return "v_rep";
  if (!SameBits(a.damping, b.damping)) return "damping";
  return "";
}

// The first output field in which a (broad phase) and r (all pairs) differ, or "".
std::string OutputsDiffer(const PlannerOutput& a, const PlannerOutput& r) {
  if (a.qdot.size() != r.qdot.size()) return "qdot size";
  for (int i = 0; i < a.qdot.size(); ++i) {
    if (!SameBits(a.qdot[i], r.qdot[i])) return "qdot[" + std::to_string(i) + "]";
  }
  if (!SameBits(a.min_rho, r.min_rho)) return "min_rho";
  if (a.penetrating != r.penetrating) return "penetrating";
  if (a.active_repulsions != r.active_repulsions) return "active_repulsions";
  if (!SameBits(a.slowdown_scale, r.slowdown_scale)) return "slowdown_scale";
  if (a.escaping != r.escaping || a.local_minimum != r.local_minimum) return "escape";
  if (a.valid != r.valid) return "valid";
  if (a.num_psps != r.num_psps) return "num_psps";
  for (int i = 0; i < a.num_psps; ++i) {
    const std::string d = DiagnosticsDiffer(a.psps[i], r.psps[i]);
    if (!d.empty()) return "psps[" + std::to_string(i) + "]." + d;
  }
  if (a.num_closest_psps != r.num_closest_psps) return "num_closest_psps";
  if (a.num_closest_diag != r.num_closest_diag) return "num_closest_diag";
  for (int i = 0; i < a.num_closest_diag; ++i) {
    const std::string d = DiagnosticsDiffer(a.closest_psps[i], r.closest_psps[i]);
    if (!d.empty()) return "closest_psps[" + std::to_string(i) + "]." + d;
  }
  return "";
}

// A bent arm of `n` segments with a random pose of its base.
VecQ RandomArm(const RobotModel& robot, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(0, 1);
  VecQ q = robot.NeutralQ();
  for (int i = 0; i < 3; ++i) q[i] = 0.05 * (u(*rng) - 0.5);
  for (int i = 3; i < kBaseDof; ++i) q[i] = 0.4 * (u(*rng) - 0.5);
  for (int s = 0; s < robot.num_segments(); ++s) {
    const SegmentSpec& spec = robot.segments[s];
    const double kappa = u(*rng) < 0.1 ? 0.0 : 12 * u(*rng);
    const double length = spec.normal_length * (0.9 + 0.2 * u(*rng));
    q.segment<3>(TendonIndex(s, 0)) = TendonsFromArc(spec, kappa, 6.3 * u(*rng), length);
  }
  return q;
}

// Spheres around random backbone points (fixed PSPs among them), at the distances where a
// pair's terms switch: centre on the backbone, inside the body, touching, at exactly rho0, the
// slowdown clearance and reach, anywhere within a few reaches, and far away.
std::vector<Obstacle> RandomSpheres(const RobotModel& robot, const KinematicsWorkspace& kin,
                                    int psp_per_segment, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const int n = robot.num_segments();
  const double body = robot.segments[0].body_radius;
  const int count = static_cast<int>(40 * u(*rng));
  std::vector<Obstacle> spheres;
  for (int b = 0; b < count; ++b) {
    const int s = static_cast<int>(u(*rng) * n) % n;
    const double xi = u(*rng) < 0.4 ? (1 + static_cast<int>(u(*rng) * psp_per_segment)) /
                                          static_cast<double>(psp_per_segment)
                                    : u(*rng);
    const Vec3 on = PointPosition(kin, s, xi);
    const Vec3 dir = Vec3(u(*rng) - 0.5, u(*rng) - 0.5, u(*rng) - 0.5).normalized();
    const double r = u(*rng) < 0.1 ? 0.0 : 0.03 * u(*rng);
    // Surface distances for the whole-body mode (body) and backbone distances (0) alike.
    const double offset = u(*rng) < 0.5 ? body : 0.0;
    const double gaps[] = {-r - offset, -0.5 * (r + offset), 0.0,           0.025,
                           0.02,        0.025 + 1e-12,       0.1 * u(*rng), 1.0 * u(*rng)};
    const double gap = gaps[static_cast<int>(u(*rng) * 8) % 8];
    spheres.push_back({on + (r + offset + gap) * dir, r});
  }
  return spheres;
}

// How often the scenes reached the cases that matter, over both modes.
struct Coverage {
  int skipped = 0;           // scenes where the broad phase left pairs out
  int penetrating = 0;       // scenes with a penetrating pair
  int repelled = 0;          // scenes with a repulsion
  int closest = 0;           // whole-body scenes with closest-point PSPs
  int far_min_rho = 0;       // scenes with a PSP whose min_rho is a sphere beyond reach
  int nothing_in_reach = 0;  // scenes with spheres but no repulsion
};

void Count(const PlannerParams& p, const PlannerWorkspace& ws, int num_obstacles, Coverage* c) {
  const PlannerOutput& out = ws.out;
  int pairs = 0;
  for (int s = 0; s < ws.kin.num_segments; ++s) {
    pairs += ws.spheres.near_count[s] + ws.spheres.far_count[s];
  }
  if (pairs < ws.kin.num_segments * num_obstacles) ++c->skipped;
  if (out.penetrating > 0) ++c->penetrating;
  if (out.active_repulsions > 0) ++c->repelled;
  if (out.active_repulsions == 0 && num_obstacles > 0) ++c->nothing_in_reach;
  if (out.num_closest_psps > 0) ++c->closest;
  for (int i = 0; i < out.num_psps; ++i) {
    if (std::isfinite(out.psps[i].min_rho) && out.psps[i].min_rho > p.rho0 + 0.01) {
      ++c->far_min_rho;
      break;
    }
  }
}

// Plans one random scene with and without the broad phase; "" if the outputs are the same.
std::string PlanBoth(const RobotModel& robot, const PlannerParams& params, std::mt19937* rng,
                     PlannerWorkspace* ws, PlannerWorkspace* ref, Coverage* coverage) {
  const VecQ q = RandomArm(robot, rng);
  UpdateKinematics(robot, q, &ws->kin);
  const std::vector<Obstacle> spheres = RandomSpheres(robot, ws->kin, params.psp_per_segment, rng);
  PlannerInput in;
  in.q = &q;
  in.tip_measured = TipPosition(robot, q) + Vec3(0.001, -0.002, 0.0005);
  in.target = in.tip_measured + Vec3(0.03, 0.01, -0.02);
  in.obstacles = spheres.data();
  in.num_obstacles = static_cast<int>(spheres.size());
  PlannerMemory memory, ref_memory;
  PlanStep(robot, params, in, ws, &memory);
  PlanStep(robot, params, in, ref, &ref_memory);
  Count(params, *ws, in.num_obstacles, coverage);
  return OutputsDiffer(ws->out, ref->out);
}

void ExpectBroadPhaseIsExact(const RobotModel& robot, unsigned seed) {
  std::mt19937 rng(seed);
  PlannerWorkspace ws(robot, 64), ref(robot, 64);
  ref.sphere_broad_phase = false;
  Coverage c;
  const int kScenes = 400;
  for (int i = 0; i < kScenes; ++i) {
    PlannerParams p;
    p.psp_per_segment = (i % 3 == 0) ? 1 : (i % 3 == 1) ? 3 : 10;
    if (i % 2 == 1) SetWholeBodyMode(&p);
    const std::string what = PlanBoth(robot, p, &rng, &ws, &ref, &c);
    ASSERT_EQ(what, "") << robot.name << " scene " << i << (i % 2 ? " whole-body" : " paper")
                        << " mode, " << p.psp_per_segment << " PSPs per segment";
  }
  // The scenes reach every case, and the broad phase had something to skip.
  EXPECT_GT(c.skipped, kScenes / 4);
  EXPECT_GT(c.penetrating, kScenes / 10);
  EXPECT_GT(c.repelled, kScenes / 4);
  EXPECT_GT(c.closest, kScenes / 10);
  EXPECT_GT(c.far_min_rho, kScenes / 10);
  EXPECT_GT(c.nothing_in_reach, 0);
}

TEST(PlannerBroadPhase, PaperArmGivesTheAllPairsOutputBitForBit) {
  ExpectBroadPhaseIsExact(LoadRobotModel("paper-sim"), 11);
}

TEST(PlannerBroadPhase, TenSegmentArmGivesTheAllPairsOutputBitForBit) {
  RobotModel robot;
  robot.name = "ten segments";
  robot.segments.resize(10);
  ExpectBroadPhaseIsExact(robot, 12);
}

}  // namespace
}  // namespace tendril
