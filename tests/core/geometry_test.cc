// Exact distances of core/geometry against brute force: dense sampling of each shape's surface
// (refined by zooming in on the best samples) and of the arc; the broad phases against none.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "core/alloc/alloc_counter.h"
#include "core/geometry/geometry_scene.h"
#include "tests/core/tube_mesh.h"

namespace tendril {
namespace {

constexpr double kTol = 1e-6;  // required agreement with brute force [m]

using Patch = std::function<Vec3(double, double)>;

// The smallest distance from p to the patches (maps of [0,1]^2 onto the surface): a coarse grid,
// then zooming in around the best few samples.
double BruteSurfaceDistance(const std::vector<Patch>& patches, const Vec3& p) {
  struct Sample {
    int patch;
    double u, v, d;
  };
  constexpr int kCoarse = 60, kKeep = 6, kFine = 12, kLevels = 12;
  std::vector<Sample> coarse;
  for (int k = 0; k < static_cast<int>(patches.size()); ++k) {
    for (int i = 0; i <= kCoarse; ++i) {
      for (int j = 0; j <= kCoarse; ++j) {
        const double u = 1.0 * i / kCoarse, v = 1.0 * j / kCoarse;
        coarse.push_back({k, u, v, (patches[k](u, v) - p).norm()});
      }
    }
  }
  std::partial_sort(coarse.begin(), coarse.begin() + kKeep, coarse.end(),
                    [](const Sample& a, const Sample& b) { return a.d < b.d; });
  double best = coarse[0].d;
  for (int c = 0; c < kKeep; ++c) {
    Sample s = coarse[c];
    double w = 2.0 / kCoarse;
    for (int level = 0; level < kLevels; ++level) {
      Sample next = s;
      for (int i = -kFine; i <= kFine; ++i) {
        for (int j = -kFine; j <= kFine; ++j) {
          const double u = std::clamp(s.u + w * i / kFine, 0.0, 1.0);
          const double v = std::clamp(s.v + w * j / kFine, 0.0, 1.0);
          const double d = (patches[s.patch](u, v) - p).norm();
          if (d < next.d) next = {s.patch, u, v, d};
        }
      }
      s = next;
      w *= 0.35;
    }
    best = std::min(best, s.d);
  }
  return best;
}

// Two unit vectors completing `axis` to an orthonormal frame.
void Frame(const Vec3& axis, Vec3* e1, Vec3* e2) {
  *e1 = axis.unitOrthogonal();
  *e2 = axis.cross(*e1);
}

std::vector<Patch> SpherePatches(const Vec3& c, double r) {
  return {[=](double u, double v) {
    const double t = M_PI * u, f = 2 * M_PI * v;
    return Vec3(c + r * Vec3(std::sin(t) * std::cos(f), std::sin(t) * std::sin(f), std::cos(t)));
  }};
}

std::vector<Patch> CapsulePatches(const Vec3& a, const Vec3& b, double r) {
  if ((b - a).norm() == 0) return SpherePatches(a, r);
  const Vec3 ax = (b - a).normalized();
  Vec3 e1, e2;
  Frame(ax, &e1, &e2);
  auto ring = [=](double f) { return Vec3(std::cos(f) * e1 + std::sin(f) * e2); };
  return {[=](double u, double v) { return Vec3(a + u * (b - a) + r * ring(2 * M_PI * v)); },
          [=](double u, double v) {  // cap at a: polar angle from -ax
            const double t = 0.5 * M_PI * u;
            return Vec3(a + r * (-std::cos(t) * ax + std::sin(t) * ring(2 * M_PI * v)));
          },
          [=](double u, double v) {
            const double t = 0.5 * M_PI * u;
            return Vec3(b + r * (std::cos(t) * ax + std::sin(t) * ring(2 * M_PI * v)));
          }};
}

std::vector<Patch> BoxPatches(const Vec3& half, const Iso3& pose) {
  std::vector<Patch> out;
  for (int k = 0; k < 3; ++k) {
    for (double sign : {-1.0, 1.0}) {
      out.push_back([=](double u, double v) {
        Vec3 x;
        x[k] = sign * half[k];
        x[(k + 1) % 3] = (2 * u - 1) * half[(k + 1) % 3];
        x[(k + 2) % 3] = (2 * v - 1) * half[(k + 2) % 3];
        return Vec3(pose * x);
      });
    }
  }
  return out;
}

std::vector<Patch> TrianglePatches(const Vec3& a, const Vec3& b, const Vec3& c) {
  return {[=](double u, double v) { return Vec3((1 - u) * a + u * ((1 - v) * b + v * c)); }};
}

Iso3 RandomPose(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> pos(-spread, spread);
  std::normal_distribution<double> n(0, 1);
  Iso3 T = Iso3::Identity();
  T.linear() = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
  T.translation() = Vec3(pos(rng), pos(rng), pos(rng));
  return T;
}

Vec3 RandomVec(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> d(-spread, spread);
  return Vec3(d(rng), d(rng), d(rng));
}

void ExpectSurfacePoint(const SurfacePoint& s, const Vec3& p, const std::vector<Patch>& patches,
                        bool inside) {
  const double brute = BruteSurfaceDistance(patches, p);
  EXPECT_NEAR(s.distance, inside ? -brute : brute, kTol) << "p " << p.transpose();
  EXPECT_NEAR((s.point - p).norm(), std::abs(s.distance), 1e-12);
  EXPECT_LE(BruteSurfaceDistance(patches, s.point), kTol)
      << "p " << p.transpose() << " q " << s.point.transpose();  // the point is on the surface
}

TEST(GeometryPointDistance, SphereInsideOutsideAndCentre) {
  std::mt19937 rng(1);
  for (int i = 0; i < 20; ++i) {
    const Vec3 c = RandomVec(rng, 0.1);
    const double r = 0.005 + 0.03 * (i % 5) / 4.0;
    const Vec3 p = c + RandomVec(rng, 0.05);
    ExpectSurfacePoint(PointSphereDistance(p, c, r), p, SpherePatches(c, r), (p - c).norm() < r);
  }
  const SurfacePoint centre = PointSphereDistance(Vec3(1, 2, 3), Vec3(1, 2, 3), 0.1);
  EXPECT_DOUBLE_EQ(centre.distance, -0.1);
  EXPECT_EQ(centre.gradient, Vec3::Zero());
}

TEST(GeometryPointDistance, CapsuleIncludingZeroLengthAndAxisPoints) {
  std::mt19937 rng(2);
  for (int i = 0; i < 30; ++i) {
    const Vec3 a = RandomVec(rng, 0.05);
    const Vec3 b = i % 5 == 0 ? a : Vec3(a + RandomVec(rng, 0.05));
    const double r = 0.002 + 0.02 * (i % 4) / 3.0;
    const Vec3 p = i % 7 == 0 ? Vec3(0.3 * a + 0.7 * b) : Vec3(a + RandomVec(rng, 0.06));
    const double t = SegmentParameter(p, a, b);
    const bool inside = (p - (a + t * (b - a))).norm() < r;
    SCOPED_TRACE(testing::Message()
                 << i << " a " << a.transpose() << " b " << b.transpose() << " r " << r);
    ExpectSurfacePoint(PointCapsuleDistance(p, a, b, r), p, CapsulePatches(a, b, r), inside);
  }
}

TEST(GeometryPointDistance, BoxIncludingFlatAndInside) {
  std::mt19937 rng(3);
  for (int i = 0; i < 30; ++i) {
    Vec3 half(0.01 + 0.03 * (i % 3), 0.02, 0.005 + 0.01 * (i % 4));
    if (i % 6 == 0) half.z() = 0;  // flat box
    const Iso3 pose = RandomPose(rng, 0.1);
    const Vec3 local = RandomVec(rng, 0.05);
    const Vec3 p = pose * local;
    const bool inside = (local.cwiseAbs() - half).maxCoeff() < 0;
    ExpectSurfacePoint(PointBoxDistance(p, half, pose, pose.inverse()), p, BoxPatches(half, pose),
                       inside);
  }
}

TEST(GeometryPointDistance, TriangleIncludingDegenerate) {
  std::mt19937 rng(4);
  for (int i = 0; i < 40; ++i) {
    const Vec3 a = RandomVec(rng, 0.05), b = RandomVec(rng, 0.05);
    Vec3 c = RandomVec(rng, 0.05);
    if (i % 8 == 1) c = 0.3 * a + 0.7 * b;  // collinear
    if (i % 8 == 2) c = a;                  // two corners coincide
    const Vec3 p = i % 8 == 3 ? Vec3(0.2 * a + 0.3 * b + 0.5 * c) : RandomVec(rng, 0.08);
    ExpectSurfacePoint(PointTriangleDistance(p, a, b, c), p, TrianglePatches(a, b, c), false);
  }
  const Vec3 p(0.01, 0.02, 0.03);
  EXPECT_DOUBLE_EQ(PointTriangleDistance(p, p, p, p).distance, 0);
}

RobotModel Arm(int n) {
  RobotModel m;
  m.name = "test";
  m.segments.resize(n);
  return m;
}

TEST(GeometryArc, PointsAreTheKinematicsBackbone) {
  const RobotModel m = Arm(3);
  VecQ q = m.NeutralQ();
  for (int s = 0; s < 3; ++s) {
    q.segment<3>(TendonIndex(s, 0)) = TendonsFromArc(m.segments[s], 2.0 + 3 * s, 0.7 * s, 0.11);
  }
  q[3] = 0.2;
  q[5] = -0.4;
  KinematicsWorkspace ws;
  UpdateKinematics(m, q, &ws);
  for (int s = 0; s < 3; ++s) {
    const Arc arc = SegmentArc(ws, s, 0.01);
    for (double xi : {0.0, 0.3, 1.0}) {
      EXPECT_LT((arc.Point(xi * arc.length) - PointPosition(ws, s, xi)).norm(), 1e-12);
    }
  }
}

Arc RandomArc(std::mt19937& rng, int i) {
  std::uniform_real_distribution<double> u(0, 1);
  Arc a;
  const Iso3 T = RandomPose(rng, 0.05);
  a.origin = T.translation();
  a.axis = T.linear().col(2);
  a.bend = T.linear().col(0);
  a.kappa = i % 5 == 0 ? 0.0 : 25 * u(rng);  // up to 25/m: 3.75 rad over 0.15 m
  a.length = i % 11 == 0 ? 0.0 : 0.02 + 0.13 * u(rng);
  a.radius = 0.01 * u(rng);
  return a;
}

// The smallest distance from dense backbone samples to the shape, minus the body radius; the
// best few samples are zoomed in on, since a minimum at a kink (inside a box: the maximum of its
// faces) is missed by up to half the spacing.
double BruteArcDistance(const Arc& arc, const std::function<double(const Vec3&)>& dist,
                        int samples = 20000) {
  std::vector<std::pair<double, double>> f;  // (distance, sigma)
  for (int k = 0; k <= samples; ++k) {
    const double sigma = arc.length * k / samples;
    f.push_back({dist(arc.Point(sigma)), sigma});
  }
  const int keep = std::min<int>(8, f.size());
  std::partial_sort(f.begin(), f.begin() + keep, f.end());
  double best = f[0].first;
  for (int c = 0; c < keep; ++c) {
    double sigma = f[c].second, w = arc.length / samples;
    for (int level = 0; level < 10; ++level, w *= 0.2) {
      double next = sigma, fn = dist(arc.Point(sigma));
      for (int i = -10; i <= 10; ++i) {
        const double t = std::clamp(sigma + w * i / 10, 0.0, arc.length);
        const double d = dist(arc.Point(t));
        if (d < fn) fn = d, next = t;
      }
      sigma = next;
      best = std::min(best, fn);
    }
  }
  return best - arc.radius;
}

// A point near the arc (from a random backbone point, offset up to `spread`).
Vec3 NearArc(std::mt19937& rng, const Arc& arc, double spread) {
  std::uniform_real_distribution<double> u(0, 1);
  return arc.Point(u(rng) * arc.length) + RandomVec(rng, spread);
}

void ExpectHit(const GeometryScene& scene, const Arc& arc, int id,
               const std::function<double(const Vec3&)>& dist) {
  GeometryScratch scratch;
  GeometryHit hit;
  ASSERT_TRUE(scene.ArcObstacleDistance(arc, id, 1.0, &scratch, &hit)) << "obstacle " << id;
  const double brute = BruteArcDistance(arc, dist);
  EXPECT_NEAR(hit.distance, brute, kTol) << "obstacle " << id;
  EXPECT_LE(hit.distance, brute + kArcTolerance);
  EXPECT_LT((arc.Point(hit.sigma) - hit.backbone_point).norm(), 1e-12);
  EXPECT_NEAR(dist(hit.backbone_point) - arc.radius, hit.distance, 1e-12);
  EXPECT_NEAR((hit.backbone_point - hit.obstacle_point).norm(), std::abs(hit.distance + arc.radius),
              1e-12);
  EXPECT_NEAR(hit.xi * arc.length, hit.sigma, 1e-12);
}

TEST(GeometryArcDistance, EverySolidKindAgainstBruteForce) {
  std::mt19937 rng(5);
  for (int i = 0; i < 60; ++i) {
    const Arc arc = RandomArc(rng, i);
    GeometryScene scene;
    const Vec3 c = NearArc(rng, arc, 0.03);
    const double r = 0.002 + 0.02 * (i % 3);
    scene.AddSphere(c, r);
    const Vec3 a = NearArc(rng, arc, 0.03);
    const Vec3 b = i % 4 == 0 ? a : Vec3(a + RandomVec(rng, 0.05));
    scene.AddCapsule(a, b, r);
    Iso3 pose = RandomPose(rng, 0.0);
    pose.translation() = NearArc(rng, arc, 0.04);
    Vec3 half(0.02, 0.01 * (i % 3), 0.03);  // flat every third
    scene.AddBox(2 * half, pose);
    scene.Commit();
    ExpectHit(scene, arc, 0, [&](const Vec3& x) { return PointSphereDistance(x, c, r).distance; });
    ExpectHit(scene, arc, 1,
              [&](const Vec3& x) { return PointCapsuleDistance(x, a, b, r).distance; });
    const Iso3 inv = pose.inverse();
    ExpectHit(scene, arc, 2,
              [&](const Vec3& x) { return PointBoxDistance(x, half, pose, inv).distance; });
  }
}

TEST(GeometryArcDistance, ParallelAndTouchingCases) {
  Arc straight;
  straight.origin = Vec3::Zero();
  straight.axis = Vec3::UnitZ();
  straight.length = 0.1;
  straight.radius = 0.01;
  GeometryScene scene;
  // A capsule parallel to the straight arc, 2 cm from its axis: 2 cm - 0.5 cm - 1 cm.
  scene.AddCapsule(Vec3(0.02, 0, -0.05), Vec3(0.02, 0, 0.2), 0.005);
  // A box whose face is parallel to the arc and touches the tube.
  Iso3 pose = Iso3::Identity();
  pose.translation() = Vec3(-0.03, 0, 0.05);
  scene.AddBox(Vec3(0.04, 0.04, 0.04), pose);
  // A sphere touching the bent arc's tube from the inside of its bend.
  Arc bent = straight;
  bent.kappa = 10;
  scene.AddSphere(bent.origin + 0.1 * bent.bend, 0.1 - 0.01);
  scene.Commit();
  GeometryScratch s;
  GeometryHit h;
  ASSERT_TRUE(scene.ArcObstacleDistance(straight, 0, 1, &s, &h));
  EXPECT_NEAR(h.distance, 0.005, 1e-12);
  ASSERT_TRUE(scene.ArcObstacleDistance(straight, 1, 1, &s, &h));
  EXPECT_NEAR(h.distance, 0.0, 1e-12);
  ASSERT_TRUE(scene.ArcObstacleDistance(bent, 2, 1, &s, &h));
  EXPECT_NEAR(h.distance, 0.0, 1e-12);  // every backbone point is 9 cm from the centre
  // A triangle in the plane of a straight arc, crossing it: zero distance to the backbone.
  auto tri = std::make_shared<TriangleMesh>(
      std::vector<Vec3>{Vec3(-0.05, 0, 0.05), Vec3(0.05, 0, 0.05), Vec3(0, 0, 0.2)},
      std::vector<std::array<int, 3>>{{0, 1, 2}});
  GeometryScene crossing;
  crossing.AddMesh(tri, Iso3::Identity());
  crossing.Commit();
  ASSERT_TRUE(crossing.ArcObstacleDistance(straight, 0, 1, &s, &h));
  EXPECT_NEAR(h.distance, -0.01, 1e-12);
}

// A random closed-ish mesh: a jittered UV sphere of radius r at c, in a random pose.
std::shared_ptr<TriangleMesh> JitteredSphereMesh(std::mt19937& rng, double r, int rings,
                                                 int sectors, bool degenerate) {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  for (int i = 0; i <= rings; ++i) {
    for (int j = 0; j < sectors; ++j) {
      const double th = M_PI * i / rings, ph = 2 * M_PI * j / sectors;
      v.push_back(r * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)) +
                  RandomVec(rng, 0.1 * r));
    }
  }
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < sectors; ++j) {
      const int a = i * sectors + j, b = i * sectors + (j + 1) % sectors;
      t.push_back({a, a + sectors, b});
      t.push_back({b, a + sectors, b + sectors});
    }
  }
  if (degenerate) t.push_back({0, 0, 1});
  return std::make_shared<TriangleMesh>(v, t);
}

TEST(GeometryArcDistance, MeshAgainstBruteForceWithAndWithoutBvh) {
  std::mt19937 rng(6);
  for (int i = 0; i < 12; ++i) {
    const Arc arc = RandomArc(rng, i);
    const auto mesh = JitteredSphereMesh(rng, 0.03, 6, 8, i % 2 == 0);
    Iso3 pose = RandomPose(rng, 0.0);
    pose.translation() = NearArc(rng, arc, 0.05);
    GeometryScene scene;
    scene.AddMesh(mesh, pose);
    scene.Commit();
    auto dist = [&](const Vec3& x) {
      const Vec3 y = pose.inverse() * x;
      double d = 1e9;
      for (int k = 0; k < mesh->num_triangles(); ++k) {
        d = std::min(
            d, PointTriangleDistance(y, mesh->vertex(k, 0), mesh->vertex(k, 1), mesh->vertex(k, 2))
                   .distance);
      }
      return d;
    };
    const double brute = BruteArcDistance(arc, dist, 2000);
    GeometryScratch s;
    GeometryHit with, without;
    ASSERT_TRUE(scene.ArcObstacleDistance(arc, 0, 1, &s, &with, true));
    ASSERT_TRUE(scene.ArcObstacleDistance(arc, 0, 1, &s, &without, false));
    EXPECT_NEAR(with.distance, brute, kTol) << i;
    EXPECT_LE(with.distance, brute + kArcTolerance) << i;
    EXPECT_NEAR(with.distance, without.distance, 2 * kArcTolerance) << i;
    EXPECT_NEAR(dist(with.backbone_point) - arc.radius, with.distance, 1e-12);
  }
}

TEST(GeometryArcDistance, PointSetAgainstBruteForceWithAndWithoutBvh) {
  std::mt19937 rng(7);
  for (int i = 0; i < 12; ++i) {
    const Arc arc = RandomArc(rng, i);
    std::vector<Vec3> pts;
    for (int k = 0; k < 300; ++k) pts.push_back(NearArc(rng, arc, 0.06));
    GeometryScene scene;
    const int id = scene.AddPointSet(400, 0.002);
    scene.SetPoints(id, pts.data(), static_cast<int>(pts.size()));
    scene.Commit();
    const double brute = BruteArcDistance(arc, [&](const Vec3& x) {
      double d = 1e9;
      for (const Vec3& p : pts) d = std::min(d, (x - p).norm() - 0.002);
      return d;
    });
    GeometryScratch s;
    GeometryHit with, without;
    ASSERT_TRUE(scene.ArcObstacleDistance(arc, id, 1, &s, &with, true));
    ASSERT_TRUE(scene.ArcObstacleDistance(arc, id, 1, &s, &without, false));
    EXPECT_NEAR(with.distance, brute, kTol);
    EXPECT_LE(with.distance, brute + 1e-12);
    EXPECT_EQ(with.primitive, without.primitive);
    EXPECT_DOUBLE_EQ(with.distance, without.distance);
  }
}

TEST(GeometryBvh, EveryItemOnceAndBoxesNested) {
  std::mt19937 rng(8);
  for (int n : {1, 3, 4, 5, 17, 1000}) {
    std::vector<Aabb> boxes;
    for (int i = 0; i < n; ++i) boxes.push_back(PointBox(RandomVec(rng, 1), 0.01));
    Bvh bvh;
    bvh.Reserve(n);
    bvh.Build(boxes.data(), n);
    std::vector<int> seen(n, 0);
    std::vector<int> stack{bvh.root()};
    while (!stack.empty()) {
      const Bvh::Node& node = bvh.node(stack.back());
      stack.pop_back();
      if (node.left < 0) {
        for (int k = 0; k < node.count; ++k) {
          const Aabb& b = boxes[bvh.item(node.first + k)];
          EXPECT_TRUE((b.lo.array() >= node.box.lo.array()).all());
          EXPECT_TRUE((b.hi.array() <= node.box.hi.array()).all());
          ++seen[bvh.item(node.first + k)];
        }
        continue;
      }
      for (int child : {node.left, node.right}) {
        EXPECT_TRUE((bvh.node(child).box.lo.array() >= node.box.lo.array()).all());
        stack.push_back(child);
      }
    }
    for (int i = 0; i < n; ++i) EXPECT_EQ(seen[i], 1) << "item " << i << " of " << n;
  }
}

// A random scene of every kind; QueryArc against each obstacle checked without any broad phase.
TEST(GeometryScene, BroadPhaseFindsWhatNoBroadPhaseFinds) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  GeometryScene scene;
  for (int i = 0; i < 80; ++i) {
    const Vec3 c = RandomVec(rng, 0.3);
    switch (i % 5) {
      case 0:
        scene.AddSphere(c, 0.01 + 0.02 * u(rng));
        break;
      case 1:
        scene.AddCapsule(c, c + RandomVec(rng, 0.05), 0.01 * u(rng));
        break;
      case 2: {
        Iso3 pose = RandomPose(rng, 0);
        pose.translation() = c;
        scene.AddBox(Vec3(0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng)), pose);
        break;
      }
      case 3: {
        Iso3 pose = RandomPose(rng, 0);
        pose.translation() = c;
        scene.AddMesh(JitteredSphereMesh(rng, 0.02, 4, 6, false), pose);
        break;
      }
      case 4: {
        const int id = scene.AddPointSet(200, 0.003);
        std::vector<Vec3> pts;
        for (int k = 0; k < 100; ++k) pts.push_back(c + RandomVec(rng, 0.05));
        scene.SetPoints(id, pts.data(), 100);
        break;
      }
    }
  }
  scene.Commit();
  GeometryScratch s;
  std::vector<GeometryHit> hits(scene.size());
  int total = 0;
  for (int i = 0; i < 40; ++i) {
    const Arc arc = RandomArc(rng, i);
    const double cutoff = 0.02 + 0.1 * u(rng);
    const int n = scene.QueryArc(arc, cutoff, &s, hits.data(), scene.size());
    std::vector<double> by_id(scene.size(), std::nan(""));
    for (int k = 0; k < n; ++k) by_id[hits[k].obstacle] = hits[k].distance;
    for (int id = 0; id < scene.size(); ++id) {
      GeometryHit ref;
      if (scene.ArcObstacleDistance(arc, id, cutoff, &s, &ref, false)) {
        ++total;
        ASSERT_FALSE(std::isnan(by_id[id])) << "obstacle " << id << " missed, arc " << i;
        EXPECT_NEAR(by_id[id], ref.distance, 2 * kArcTolerance);
      } else {
        EXPECT_TRUE(std::isnan(by_id[id])) << "obstacle " << id << " extra, arc " << i;
      }
    }
  }
  EXPECT_GT(total, 40);  // the scenes do have obstacles in reach
}

TEST(GeometryScene, QueriesAllocateNothingAndMovesNeedCommit) {
  GeometryScene scene;
  scene.AddSphere(Vec3(0.05, 0, 0.05), 0.01);
  auto mesh = std::make_shared<TriangleMesh>(
      std::vector<Vec3>{Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(0, 0.1, 0)},
      std::vector<std::array<int, 3>>{{0, 1, 2}});
  scene.AddMesh(mesh, Iso3::Identity());
  const int cloud = scene.AddPointSet(1000, 0.001);
  std::vector<Vec3> pts(1000, Vec3(0, 0.05, 0.05));
  scene.Commit();
  Arc arc;
  arc.length = 0.1;
  arc.kappa = 5;
  arc.radius = 0.01;
  GeometryScratch s;
  GeometryHit hits[8];
  const long long before = ThreadAllocationCount();
  scene.SetPoints(cloud, pts.data(), 1000);
  scene.SetSphere(0, Vec3(0.04, 0, 0.05), 0.01);
  scene.Commit();
  const int n = scene.QueryArc(arc, 0.1, &s, hits, 8);
  const int m = scene.QueryPoint(Vec3(0, 0, 0.05), 0.01, 0.1, &s, hits, 8);
  EXPECT_EQ(ThreadAllocationCount() - before, 0);
  EXPECT_EQ(n, 3);
  EXPECT_EQ(m, 3);
  scene.SetSphere(0, Vec3(0.04, 0, 0.05), 0.02);
  EXPECT_THROW(scene.QueryArc(arc, 0.1, &s, hits, 8), std::logic_error);
}

TEST(GeometryScene, RefusesBadInput) {
  GeometryScene scene;
  EXPECT_THROW(scene.AddSphere(Vec3(std::nan(""), 0, 0), 0.1), std::invalid_argument);
  EXPECT_THROW(scene.AddCapsule(Vec3::Zero(), Vec3::Zero(), -1), std::invalid_argument);
  const int id = scene.AddPointSet(2, 0.01);
  const Vec3 pts[3] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  EXPECT_THROW(scene.SetPoints(id, pts, 3), std::length_error);
  const Vec3 bad[1] = {Vec3(0, std::nan(""), 0)};
  EXPECT_THROW(scene.SetPoints(id, bad, 1), std::invalid_argument);
  EXPECT_THROW(TriangleMesh({Vec3::Zero()}, {{0, 0, 1}}), std::invalid_argument);
  EXPECT_THROW(TriangleMesh({Vec3::Zero()}, {}), std::invalid_argument);
  EXPECT_THROW(scene.SetPose(id, Iso3::Identity()), std::invalid_argument);  // not a box
}

// --- Coherence between cycles (docs/ARCHITECTURE.md, Distances: coherence) -------------------

// The largest distance between the two backbones at equal xi, densely sampled, plus the change of
// radius: what MemoDisplacement must bound.
double BruteDisplacement(const Arc& a, const Arc& b) {
  double m = 0;
  for (int k = 0; k <= 4000; ++k) {
    const double xi = k / 4000.0;
    m = std::max(m, (a.Point(xi * a.length) - b.Point(xi * b.length)).norm());
  }
  return m + std::abs(a.radius - b.radius);
}

// The arc after a small motion: its base moved and turned, its bend and length changed.
Arc Moved(std::mt19937& rng, const Arc& a, double step) {
  std::normal_distribution<double> n(0, 1);
  Arc b = a;
  b.origin += RandomVec(rng, step);
  const Vec3 w = RandomVec(rng, 10 * step);  // a small rotation [rad]
  const Eigen::AngleAxisd R(w.norm(), w.norm() > 0 ? Vec3(w.normalized()) : Vec3(Vec3::UnitZ()));
  b.axis = (R * a.axis).normalized();
  b.bend = (R * a.bend - (R * a.bend).dot(b.axis) * b.axis).normalized();
  b.kappa = std::max(0.0, a.kappa + 100 * step * n(rng));
  if (a.length > 0) b.length = std::max(0.01, a.length + step * n(rng));
  return b;
}

TEST(GeometryCoherence, DisplacementBoundsEveryBodyPoint) {
  std::mt19937 rng(21);
  GeometryScene scene;
  scene.AddSphere(Vec3::Zero(), 0.01);
  scene.Commit();
  for (int i = 0; i < 300; ++i) {
    const Arc a = RandomArc(rng, i);
    // Small motions, large ones, and an unrelated arc.
    const Arc b = i % 7 == 6 ? RandomArc(rng, i + 1) : Moved(rng, a, i % 3 == 0 ? 1e-5 : 3e-3);
    ArcMemo memo;
    scene.Remember(a, 0, 1, &memo);
    const double bound = MemoDisplacement(memo, b);
    const double brute = BruteDisplacement(a, b);
    EXPECT_GE(bound, brute) << i;
    // Tight: the sampling's curvature term is all it adds.
    const double h = 1.0 / kMemoSamples;
    const double curve =
        0.125 * h * h * (a.kappa * a.length * a.length + b.kappa * b.length * b.length);
    EXPECT_LE(bound, brute + curve + 1e-9) << i;
  }
}

// A scene of every kind, a tube mesh among them, for the coherent queries.
GeometryScene* CoherenceScene(std::mt19937& rng, std::shared_ptr<TriangleMesh>* tube) {
  *tube = testing_meshes::CylinderTube(0.05, -0.05, 0.2, 60, 10);
  auto* scene = new GeometryScene;
  scene->AddMesh(*tube, Iso3::Identity());
  // Between the tube's axis and its wall: about 2 cm from a body on the axis.
  scene->AddSphere(Vec3(0.04, 0, 0.10), 0.006);
  scene->AddCapsule(Vec3(-0.04, -0.02, 0.02), Vec3(-0.04, 0.02, 0.03), 0.004);
  Iso3 pose = RandomPose(rng, 0);
  pose.translation() = Vec3(0, 0.04, 0.06);
  scene->AddBox(Vec3(0.01, 0.02, 0.005), pose);
  const int id = scene->AddPointSet(50, 0.002);
  std::vector<Vec3> pts;
  for (int k = 0; k < 50; ++k) pts.push_back(Vec3(0, -0.04, 0.09) + RandomVec(rng, 0.005));
  scene->SetPoints(id, pts.data(), 50);
  scene->Commit();
  return scene;
}

bool SameHit(const GeometryHit& a, const GeometryHit& b) {
  return a.obstacle == b.obstacle && a.primitive == b.primitive && a.distance == b.distance &&
         a.sigma == b.sigma && a.normal == b.normal && a.body_point == b.body_point;
}

TEST(GeometryCoherence, CoherentQueriesEqualPlainQueriesBitForBit) {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> u(0, 1);
  std::shared_ptr<TriangleMesh> tube;
  std::unique_ptr<GeometryScene> scene(CoherenceScene(rng, &tube));
  auto plain = std::make_unique<GeometryScratch>();
  auto coherent = std::make_unique<GeometryScratch>();
  GeometryHit a[16], b[16];
  int skipped = 0, with_hits = 0, total = 0;
  for (int run = 0; run < 6; ++run) {
    // A segment (or a ball) wandering inside the tube, past the other obstacles, through some.
    Arc arc;
    // Run 4 starts in contact with the sphere.
    arc.origin = run == 4 ? Vec3(0.03, 0, 0) : Vec3(0.01 * u(rng), 0.01 * u(rng), -0.02);
    arc.axis = Vec3(0.1 * u(rng), 0.1 * u(rng), 1).normalized();
    arc.bend = arc.axis.unitOrthogonal();
    arc.kappa = 3;
    arc.length = 0.1;
    arc.radius = 0.0134;
    if (run == 5) arc.length = 0;  // a PSP's ball
    ArcMemo memo;
    const double cutoff = run % 2 ? 0.025 : 0.01;
    for (int c = 0; c < 150; ++c, ++total) {
      arc = Moved(rng, arc, c % 50 == 49 ? 5e-3 : 2e-5);
      if (c == 75 && run == 3) {  // the tube moves: the memo no longer holds
        Iso3 pose = Iso3::Identity();
        pose.translation() = Vec3(0.004, 0, 0);
        scene->SetPose(0, pose);
        scene->Commit();
      }
      const int n = scene->QueryArc(arc, cutoff, plain.get(), a, 16);
      ArcMemo before = memo;
      const int m = scene->QueryArcCoherent(arc, cutoff, 0.002, coherent.get(), b, 16, &memo);
      if (scene->ProvablyClear(before, arc, cutoff)) ++skipped;
      ASSERT_EQ(n, m) << "run " << run << " cycle " << c;
      for (int k = 0; k < n; ++k) EXPECT_TRUE(SameHit(a[k], b[k])) << run << " " << c;
      if (n > 0) ++with_hits;
    }
  }
  EXPECT_GT(skipped, total / 10);  // the memos did skip searches
  EXPECT_GT(with_hits, 20);        // and the arcs did come near
  EXPECT_LT(skipped + with_hits, total + 1);
}

TEST(GeometryCoherence, ProbesAndSkipsAllocateNothing) {
  std::mt19937 rng(23);
  std::shared_ptr<TriangleMesh> tube;
  std::unique_ptr<GeometryScene> scene(CoherenceScene(rng, &tube));
  auto s = std::make_unique<GeometryScratch>();
  Arc arc;
  arc.origin = Vec3(0, 0, 0.01);
  arc.kappa = 2;
  arc.length = 0.08;
  arc.radius = 0.0134;
  GeometryHit hits[16];
  ArcMemo memo;
  const long long before = ThreadAllocationCount();
  int n = 0;
  for (int c = 0; c < 20; ++c) {
    arc.origin.z() += 1e-4;
    n += scene->QueryArcCoherent(arc, 0.005, 0.002, s.get(), hits, 16, &memo);
  }
  EXPECT_EQ(ThreadAllocationCount() - before, 0);
  EXPECT_EQ(n, 0);
  EXPECT_GT(memo.lower, 0.005);  // everything is over 1.5 cm from the body
}

}  // namespace
}  // namespace tendril
