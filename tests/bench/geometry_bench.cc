// The body-to-obstacle distance query of core/geometry against FCL 0.7 on the same scenes
// (docs/ARCHITECTURE.md, Distances): an N = 3 arm in a 10,000-point cloud with ~50 points near
// it, the same arm reaching into a 20,000-triangle tube, and an N = 10 arm among 100 spheres.
//
// FCL has no arc: each segment is its chord capsules (radius: the body's), K per segment, either
// 4 or enough that the chords stay within 1e-6 m of the arc (equal accuracy). Points are spheres
// of the point radius in a DynamicAABBTree manager; the mesh is a BVHModel<OBBRSS>. Every
// benchmark reports err_um: the largest difference from the certified reference (core/geometry
// without any broad phase), over the segments' closest distances [um].
#include <benchmark/benchmark.h>
#include <fcl/fcl.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <vector>

#include "core/geometry/geometry_scene.h"
#include "tests/core/tube_mesh.h"

namespace tendril {
namespace {

constexpr double kCutoff = 0.05;        // rho0-like query reach [m]
constexpr double kBodyRadius = 0.0134;  // [m]
constexpr double kTubeRadius = 0.09;    // the arm stays inside, 1-5 cm from the wall [m]

struct ArmArcs {
  std::vector<Arc> arcs;
};

// N segments bent by kappa_scale (2.5 + 0.5 s) [1/m] in turning planes.
ArmArcs BentArm(int n, double kappa_scale = 1.0) {
  RobotModel m;
  m.name = "bench";
  m.segments.resize(n);
  VecQ q = m.NeutralQ();
  for (int s = 0; s < n; ++s) {
    q.segment<3>(TendonIndex(s, 0)) = TendonsFromArc(m.segments[s], kappa_scale * (2.5 + 0.5 * s),
                                                     0.9 * s, 0.12 * (n == 3 ? 1.0 : 0.5));
  }
  KinematicsWorkspace ws;
  UpdateKinematics(m, q, &ws);
  ArmArcs a;
  for (int s = 0; s < n; ++s) a.arcs.push_back(SegmentArc(ws, s, kBodyRadius));
  return a;
}

Vec3 RandomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

double DistanceToArm(const ArmArcs& arm, const Vec3& p) {
  double d = 1e9;
  for (const Arc& a : arm.arcs) d = std::min(d, ClosestArcPoint(a, p).distance);
  return d;
}

// 10,000 points of radius 2 mm: 50 within 1-4 cm of the body surface, the rest farther than
// 15 cm from the backbone in a 2 m cube.
std::vector<Vec3> Cloud(const ArmArcs& arm) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1), box(-1, 1);
  std::vector<Vec3> pts;
  for (int i = 0; i < 50; ++i) {
    const Arc& a = arm.arcs[i % arm.arcs.size()];
    const Vec3 p =
        a.Point(u(rng) * a.length) + RandomUnit(rng) * (kBodyRadius + 0.01 + 0.03 * u(rng));
    if (DistanceToArm(arm, p) > kBodyRadius + 0.005) pts.push_back(p);
  }
  while (pts.size() < 10000) {
    const Vec3 p(box(rng), box(rng), box(rng));
    if (DistanceToArm(arm, p) > 0.15) pts.push_back(p);
  }
  return pts;
}

// A tube of radius 9 cm around the z axis from z = -0.1 to 0.5 m: 100 around x 100 along.
std::shared_ptr<TriangleMesh> Tube() {
  return testing_meshes::CylinderTube(kTubeRadius, -0.1, 0.6, 100, 100);
}

std::vector<Vec3> Spheres(const ArmArcs& arm, std::vector<double>* radii) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(0, 1), box(-0.3, 0.3);
  std::vector<Vec3> c;
  while (c.size() < 100) {
    const Vec3 p(box(rng), box(rng), 0.3 + box(rng));
    const double r = 0.01 + 0.01 * u(rng);
    if (DistanceToArm(arm, p) > r + kBodyRadius + 0.002) {
      c.push_back(p);
      radii->push_back(r);
    }
  }
  return c;
}

enum class SceneKind { kCloud, kTube, kSpheres };

struct Fixture {
  ArmArcs arm;
  GeometryScene scene;
  std::vector<Vec3> cloud;
  std::shared_ptr<TriangleMesh> tube;
  std::vector<Vec3> centres;
  std::vector<double> radii;
  std::vector<double> reference;  // closest surface distance per segment (no broad phase)
};

Fixture* MakeFixture(SceneKind kind) {
  auto* f = new Fixture;
  // In the tube the arm bends less, so that it stays inside.
  f->arm = BentArm(kind == SceneKind::kSpheres ? 10 : 3, kind == SceneKind::kTube ? 0.4 : 1.0);
  switch (kind) {
    case SceneKind::kCloud: {
      f->cloud = Cloud(f->arm);
      const int id = f->scene.AddPointSet(10000, 0.002);
      f->scene.SetPoints(id, f->cloud.data(), 10000);
      break;
    }
    case SceneKind::kTube:
      f->tube = Tube();
      f->scene.AddMesh(f->tube, Iso3::Identity());
      break;
    case SceneKind::kSpheres:
      f->centres = Spheres(f->arm, &f->radii);
      for (size_t i = 0; i < f->centres.size(); ++i) f->scene.AddSphere(f->centres[i], f->radii[i]);
      break;
  }
  f->scene.Commit();
  GeometryScratch s;
  for (const Arc& a : f->arm.arcs) {
    double best = 1e9;
    for (int id = 0; id < f->scene.size(); ++id) {
      GeometryHit h;
      if (f->scene.ArcObstacleDistance(a, id, 10, &s, &h, false)) best = std::min(best, h.distance);
    }
    f->reference.push_back(best);
  }
  return f;
}

Fixture& Get(SceneKind kind) {
  static Fixture* fx[3] = {MakeFixture(SceneKind::kCloud), MakeFixture(SceneKind::kTube),
                           MakeFixture(SceneKind::kSpheres)};
  return *fx[static_cast<int>(kind)];
}

// --- core/geometry -------------------------------------------------------------------------

void BM_Geometry(benchmark::State& state) {
  Fixture& f = Get(static_cast<SceneKind>(state.range(0)));
  GeometryScratch s;
  GeometryHit hits[128];
  int total = 0;
  std::vector<double> best(f.arm.arcs.size());
  for (auto _ : state) {
    total = 0;
    for (size_t i = 0; i < f.arm.arcs.size(); ++i) {
      const int n = f.scene.QueryArc(f.arm.arcs[i], kCutoff, &s, hits, 128);
      best[i] = 1e9;
      for (int k = 0; k < n; ++k) best[i] = std::min(best[i], hits[k].distance);
      total += n;
    }
    benchmark::DoNotOptimize(best.data());
  }
  double err = 0;
  for (size_t i = 0; i < best.size(); ++i) {
    if (f.reference[i] < kCutoff) err = std::max(err, std::abs(best[i] - f.reference[i]));
  }
  state.counters["hits"] = total;
  state.counters["err_um"] = err * 1e6;
}
BENCHMARK(BM_Geometry)->Arg(0)->Arg(1)->Arg(2)->ArgName("scene");

// The ball queries of 10 PSPs per segment (N = 10 x 10 PSPs x 100 spheres).
void BM_GeometryPspBalls(benchmark::State& state) {
  Fixture& f = Get(SceneKind::kSpheres);
  GeometryScratch s;
  GeometryHit hits[128];
  for (auto _ : state) {
    int total = 0;
    for (const Arc& a : f.arm.arcs) {
      for (int k = 1; k <= 10; ++k) {
        total +=
            f.scene.QueryPoint(a.Point(a.length * k / 10), kBodyRadius, kCutoff, &s, hits, 128);
      }
    }
    benchmark::DoNotOptimize(total);
  }
}
BENCHMARK(BM_GeometryPspBalls);

// A new 10,000-point frame: copy, BVH rebuild, scene commit.
void BM_GeometryCloudFrame(benchmark::State& state) {
  Fixture& f = Get(SceneKind::kCloud);
  for (auto _ : state) {
    f.scene.SetPoints(0, f.cloud.data(), 10000);
    f.scene.Commit();
  }
}
BENCHMARK(BM_GeometryCloudFrame);

// --- FCL -----------------------------------------------------------------------------------

// Chord capsules per segment: k given, or (k = 0) enough for a sagitta under 1e-6 m.
int CapsulesFor(const Arc& a, int k) {
  if (k > 0) return k;
  int n = 1;
  while (ArcSagitta(a.kappa, a.length / n) > 1e-6) ++n;
  return n;
}

struct FclArm {
  std::vector<std::vector<std::unique_ptr<fcl::CollisionObjectd>>> capsules;  // per segment
};

FclArm MakeFclArm(const ArmArcs& arm, int k) {
  FclArm f;
  for (const Arc& a : arm.arcs) {
    f.capsules.emplace_back();
    const int n = CapsulesFor(a, k);
    for (int i = 0; i < n; ++i) {
      const double len = (a.Point(a.length * (i + 1) / n) - a.Point(a.length * i / n)).norm();
      auto g = std::make_shared<fcl::Capsuled>(a.radius, len);
      f.capsules.back().push_back(std::make_unique<fcl::CollisionObjectd>(g));
    }
  }
  return f;
}

// Places the capsules on the arcs' chords (as every cycle must: the arm moves).
void PlaceCapsules(const ArmArcs& arm, FclArm* f) {
  for (size_t s = 0; s < arm.arcs.size(); ++s) {
    const Arc& a = arm.arcs[s];
    const int n = static_cast<int>(f->capsules[s].size());
    Vec3 prev = a.Point(0);
    for (int i = 0; i < n; ++i) {
      const Vec3 next = a.Point(a.length * (i + 1) / n);
      fcl::Transform3d T = fcl::Transform3d::Identity();
      T.linear() =
          Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), next - prev).toRotationMatrix();
      T.translation() = 0.5 * (prev + next);
      f->capsules[s][i]->setTransform(T);
      f->capsules[s][i]->computeAABB();
      prev = next;
    }
  }
}

struct FclScene {
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd> manager;
};

FclScene& GetFclScene(SceneKind kind) {
  static FclScene scenes[3];
  FclScene& fs = scenes[static_cast<int>(kind)];
  if (!fs.objects.empty()) return fs;
  Fixture& f = Get(kind);
  if (kind == SceneKind::kCloud) {
    auto g = std::make_shared<fcl::Sphered>(0.002);
    for (const Vec3& p : f.cloud) {
      fcl::Transform3d T = fcl::Transform3d::Identity();
      T.translation() = p;
      fs.objects.push_back(std::make_unique<fcl::CollisionObjectd>(g, T));
    }
  } else if (kind == SceneKind::kTube) {
    auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    std::vector<fcl::Triangle> tris;
    std::vector<Vec3> verts;
    for (int t = 0; t < f.tube->num_triangles(); ++t) {
      for (int c = 0; c < 3; ++c) verts.push_back(f.tube->vertex(t, c));
      tris.emplace_back(3 * t, 3 * t + 1, 3 * t + 2);
    }
    model->beginModel();
    model->addSubModel(verts, tris);
    model->endModel();
    fs.objects.push_back(std::make_unique<fcl::CollisionObjectd>(model));
  } else {
    for (size_t i = 0; i < f.centres.size(); ++i) {
      fcl::Transform3d T = fcl::Transform3d::Identity();
      T.translation() = f.centres[i];
      fs.objects.push_back(
          std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Sphered>(f.radii[i]), T));
    }
  }
  fs.manager = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
  for (auto& o : fs.objects) fs.manager->registerObject(o.get());
  fs.manager->setup();
  return fs;
}

// Closest distance per segment: the minimum over its capsules of FCL's distance to the scene
// (broad-phase manager for the cloud and the spheres, the mesh's own BVH for the tube).
void BM_Fcl(benchmark::State& state) {
  const auto kind = static_cast<SceneKind>(state.range(0));
  Fixture& f = Get(kind);
  FclScene& fs = GetFclScene(kind);
  FclArm arm = MakeFclArm(f.arm, static_cast<int>(state.range(1)));
  std::vector<double> best(f.arm.arcs.size());
  fcl::DefaultDistanceData<double> data;
  data.request.enable_nearest_points = true;
  int capsules = 0;
  for (auto& seg : arm.capsules) capsules += static_cast<int>(seg.size());
  for (auto _ : state) {
    PlaceCapsules(f.arm, &arm);
    for (size_t s = 0; s < arm.capsules.size(); ++s) {
      best[s] = 1e9;
      for (auto& cap : arm.capsules[s]) {
        data.result.clear();
        data.done = false;
        if (kind == SceneKind::kTube) {
          fcl::distance(cap.get(), fs.objects[0].get(), data.request, data.result);
        } else {
          fs.manager->distance(cap.get(), &data, fcl::DefaultDistanceFunction<double>);
        }
        best[s] = std::min(best[s], data.result.min_distance);
      }
    }
    benchmark::DoNotOptimize(best.data());
  }
  double err = 0;
  for (size_t i = 0; i < best.size(); ++i) {
    if (f.reference[i] < kCutoff) err = std::max(err, std::abs(best[i] - f.reference[i]));
  }
  if (std::getenv("TENDRIL_BENCH_DEBUG")) {
    for (size_t i = 0; i < best.size(); ++i) {
      std::fprintf(stderr, "segment %zu: fcl %.9f reference %.9f\n", i, best[i], f.reference[i]);
    }
  }
  state.counters["capsules"] = capsules;
  state.counters["err_um"] = err * 1e6;
}
// K = 4 chord capsules per segment, and K for 1e-6 m (0).
BENCHMARK(BM_Fcl)->ArgsProduct({{0, 1, 2}, {4, 0}})->ArgNames({"scene", "K"});

}  // namespace
}  // namespace tendril
