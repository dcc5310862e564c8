#include "app/scene/scene_builder.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/base/overloaded.h"
#include "core/guide/ghost_waypoints.h"
#include "core/loop/simulation.h"
#include "core/planner/scene_repulsion.h"
#include "core/world/world.h"

namespace tendril::app {

namespace {

constexpr size_t kMaxDrawnPoints = 1500;  // a larger point set is drawn every k-th point
constexpr size_t kMaxPointShells = 150;   // and its rho0 band by this many of its balls
const render::Color kSceneObstacleColor{0.75f, 0.12f, 0.12f, 1.0f};

// True if a point of the arm's drawn backbone lies inside the world box of mesh `o`: it
// encloses the arm (a tube around it) and is drawn cut away.
bool EnclosesArm(const MeshShape& mesh, const Iso3& pose, const render::Scene& scene) {
  if (!mesh.triangles || mesh.triangles->num_triangles() == 0) return false;
  const Aabb& local = mesh.triangles->box();
  Eigen::AlignedBox3d world;
  for (int k = 0; k < 8; ++k) {
    world.extend(pose * Vec3(k & 1 ? local.hi.x() : local.lo.x(),
                             k & 2 ? local.hi.y() : local.lo.y(),
                             k & 4 ? local.hi.z() : local.lo.z()));
  }
  for (const render::SceneSegment& seg : scene.segments) {
    for (const Vec3& p : seg.backbone) {
      if (world.contains(p)) return true;
    }
  }
  return false;
}

// A point set's points as small balls (every k-th of a large one); its rho0 band as the union
// of the shells of at most kMaxPointShells of them (a sparser subset: the shells are wide).
void AddPointSet(const PointSetShape& set, const Iso3& pose, int owner, double rho0,
                 render::Scene* scene) {
  if (!set.points) return;
  const size_t n = set.points->size();
  const size_t stride = std::max<size_t>(1, (n + kMaxDrawnPoints - 1) / kMaxDrawnPoints);
  const size_t drawn = (n + stride - 1) / stride;
  const size_t shell_every = std::max<size_t>(1, (drawn + kMaxPointShells - 1) / kMaxPointShells);
  for (size_t i = 0, k = 0; i < n; i += stride, ++k) {
    render::SceneObstacle so;
    so.center = pose * (*set.points)[i];
    so.radius = std::max(set.radius, 0.0015);
    so.influence_radius = k % shell_every == 0 ? rho0 : 0;
    so.shell_union = true;
    so.owner = owner;
    scene->obstacles.push_back(so);
  }
}

// The one place an obstacle becomes the renderer's draw primitives (render/ knows nothing of
// the world: docs/ARCHITECTURE.md, Rendering), one overload per kind, each with its rho0 band
// (render::SceneObstacle influence_radius, SceneMesh, SceneCapsule): a sphere (or its drawing
// mesh), a mesh (scaled as the scenario says) or box at its pose, a capsule, a point set's
// points. A mesh around the arm is drawn cut away. Every part drawn is tagged with `owner` (the
// obstacle's index in the inputs).
void AddObstacle(const WorldObstacle& o, int owner, double rho0, render::Scene* scene) {
  const Iso3 pose = o.PoseAt(o.time);
  auto add_mesh = [&](render::SceneMesh m) {
    m.pose = pose;
    m.color = kSceneObstacleColor;
    m.owner = owner;
    m.influence_radius = rho0;
    scene->meshes.push_back(m);
  };
  std::visit(
      Overloaded{[&](const SphereShape& sphere) {
                   render::SceneObstacle so;
                   so.center = o.center;
                   so.radius = sphere.radius;
                   so.mesh_path = sphere.draw_mesh;
                   so.influence_radius = rho0;
                   so.owner = owner;
                   scene->obstacles.push_back(so);
                 },
                 [&](const MeshShape& mesh) {
                   render::SceneMesh m;
                   m.path = mesh.file;
                   m.scale = Vec3::Constant(mesh.scale);
                   m.fallback_box = Vec3::Constant(0.01);
                   m.cut_away = EnclosesArm(mesh, pose, *scene);
                   add_mesh(m);
                 },
                 [&](const BoxShape& box) {
                   render::SceneMesh m;
                   m.fallback_box = box.size;
                   add_mesh(m);
                 },
                 [&](const CapsuleShape& capsule) {
                   render::SceneCapsule c;
                   c.a = pose * capsule.a;
                   c.b = pose * capsule.b;
                   c.radius = capsule.radius;
                   c.influence_radius = rho0;
                   c.color = kSceneObstacleColor;
                   c.owner = owner;
                   scene->capsules.push_back(c);
                 },
                 [&](const PointSetShape& set) { AddPointSet(set, pose, owner, rho0, scene); }},
      o.shape);
}

const render::Color kSegmentColors[] = {{0.92f, 0.52f, 0.16f, 1},
                                        {0.20f, 0.56f, 0.82f, 1},
                                        {0.56f, 0.76f, 0.26f, 1},
                                        {0.72f, 0.40f, 0.75f, 1}};

// Plane frame of a slice through `center`: the plane is spanned by the frame's x and y.
Iso3 SlicePose(SlicePlane plane, const Vec3& center) {
  Iso3 pose = Iso3::Identity();
  Mat3 r = Mat3::Identity();
  if (plane == SlicePlane::kXZ) r << 1, 0, 0, 0, 0, -1, 0, 1, 0;  // x, z, -y
  if (plane == SlicePlane::kYZ) r << 0, 0, 1, 1, 0, 0, 0, 1, 0;   // y, z, x
  pose.linear() = r;
  pose.translation() = center;
  return pose;
}

// The non-sphere obstacles of `obstacles` where each is described (at its own `time`), as one
// committed scene; null if there are none.
std::unique_ptr<GeometryScene> PlacedScene(const std::vector<WorldObstacle>& obstacles) {
  std::vector<WorldObstacle> placed;
  for (const WorldObstacle& o : obstacles) {
    if (o.kind() == ObstacleKind::kSphere) continue;
    placed.push_back(o);
    placed.back().center = o.At(o.time);
    placed.back().velocity = Vec3::Zero();
    placed.back().time = 0;
  }
  return SceneOfObstacles(placed, 0);
}

// The field slice: the spheres' potential and velocity (WorkspacePotential, WorkspaceVelocity)
// and every other kind's through its scene (AddSceneWorkspaceField), as the planner repels.
void BuildSlice(const SceneInputs& in, const std::vector<Obstacle>& obstacles,
                const SceneStyle& style, double half_size, const Vec3& center,
                render::FieldSlice* fs) {
  const std::unique_ptr<GeometryScene> scene = PlacedScene(in.obstacles);
  auto scratch = std::make_unique<SceneQueryScratch>();
  auto potential = [&](const PlannerParams& p, const Vec3& x, const Vec3& target) {
    double u =
        WorkspacePotential(p, x, target, obstacles.data(), static_cast<int>(obstacles.size()));
    Vec3 v = Vec3::Zero();
    if (scene) AddSceneWorkspaceField(p, *scene, x, scratch.get(), &u, &v);
    return u;
  };
  auto velocity = [&](const PlannerParams& p, const Vec3& x, const Vec3& target) {
    Vec3 v = WorkspaceVelocity(p, x, target, obstacles.data(), static_cast<int>(obstacles.size()));
    double u = 0;
    if (scene) AddSceneWorkspaceField(p, *scene, x, scratch.get(), &u, &v);
    return v;
  };
  // Without a target only the repulsive field is drawn.
  PlannerParams params = in.params;
  if (!in.has_target) params.k = 0;
  const Vec3 target = in.has_target ? in.target : center;
  fs->visible = true;
  fs->pose = SlicePose(style.slice, center);
  fs->half_u = fs->half_v = half_size;
  fs->nu = fs->nv = std::max(2, style.slice_resolution);
  fs->value.resize(fs->nu * fs->nv);
  for (int iv = 0; iv < fs->nv; ++iv) {
    for (int iu = 0; iu < fs->nu; ++iu) {
      const Vec3 local(fs->half_u * (2.0 * iu / (fs->nu - 1) - 1),
                       fs->half_v * (2.0 * iv / (fs->nv - 1) - 1), 0);
      fs->value[iv * fs->nu + iu] =
          static_cast<float>(std::log10(potential(params, fs->pose * local, target) + 1e-6));
    }
  }
  // Legend range: the 2% and 98% quantiles, so one singular obstacle does not wash it out.
  std::vector<float> sorted = fs->value;
  std::sort(sorted.begin(), sorted.end());
  fs->value_min = sorted[sorted.size() / 50];
  fs->value_max = std::max(sorted[sorted.size() - 1 - sorted.size() / 50], fs->value_min + 1e-3f);

  // Arrows of the commanded velocity, lengths compressed to fit a cell.
  const int n = std::max(2, style.slice_arrows);
  const double cell = 2 * half_size / (n - 1);
  std::vector<std::pair<Vec3, Vec3>> samples;
  std::vector<double> speeds;
  for (int iv = 0; iv < n; ++iv) {
    for (int iu = 0; iu < n; ++iu) {
      const Vec3 x = fs->pose * Vec3(-fs->half_u + iu * cell, -fs->half_v + iv * cell, 0);
      Vec3 v = velocity(params, x, target);
      v -= v.dot(fs->pose.linear().col(2)) * fs->pose.linear().col(2);  // in-plane part
      samples.emplace_back(x, v);
      speeds.push_back(v.norm());
    }
  }
  std::nth_element(speeds.begin(), speeds.begin() + speeds.size() / 2, speeds.end());
  const double v_half = std::max(speeds[speeds.size() / 2], 1e-9);
  for (const auto& [x, v] : samples) {
    const double speed = v.norm();
    if (speed < 1e-12) continue;
    const double length = 0.8 * cell * speed / (speed + v_half);
    fs->arrows.push_back({x, length * v / speed, {0.12f, 0.12f, 0.16f, 1}});
  }
}

}  // namespace

void AddGuideGhosts(const std::vector<VecQ>& waypoints, SceneInputs* in) {
  int index[kGuideGhosts];
  const int ghosts = GhostWaypoints(static_cast<int>(waypoints.size()), kGuideGhosts, index);
  for (int k = 0; k < ghosts; ++k) in->guide_ghosts.push_back(waypoints[index[k]]);
}

void AddRecordedGuide(const Recording& rec, size_t cycle, SceneInputs* in) {
  in->guide_tip_curve.clear();
  in->guide_ghosts.clear();
  if (const RecordedGuidePath* g = rec.GuidePathAt(cycle)) {
    in->guide_tip_curve = g->tip_curve;
    AddGuideGhosts(g->waypoints, in);
  }
}

std::vector<WorldObstacle> PlannedSpheres(const std::vector<Obstacle>& spheres,
                                          const std::vector<WorldObstacle>& specs) {
  std::vector<WorldObstacle> out;
  for (size_t b = 0; b < spheres.size(); ++b) {
    const SphereShape* spec =
        b < specs.size() ? std::get_if<SphereShape>(&specs[b].shape) : nullptr;
    out.push_back(
        WorldObstacle::Sphere(spheres[b].center, spheres[b].radius, spec ? spec->draw_mesh : ""));
    out.back().id = spheres[b].id;
  }
  return out;
}

std::vector<Obstacle> PlanningObstacles(const SceneInputs& in) {
  std::vector<Obstacle> out;
  // The spheres (the field slice and the PSP arrows take the others through their scene).
  for (const WorldObstacle& ob : in.obstacles) {
    if (const auto* sphere = std::get_if<SphereShape>(&ob.shape)) {
      out.push_back({ob.center, sphere->radius});
    }
  }
  return out;
}

std::vector<PspInput> PlannerPsps(const RobotModel& model, const VecQ& q,
                                  const PlannerParams& params,
                                  const std::vector<Obstacle>& obstacles,
                                  const std::vector<WorldObstacle>& others) {
  // The fixed PSPs' repulsion depends on q, the obstacles and the parameters only: the tip,
  // the target and the planner's memory do not enter it. Every other kind through its scene,
  // as the planner sees it (each where `others` describes it).
  const std::unique_ptr<GeometryScene> scene = PlacedScene(others);
  auto scratch = std::make_unique<SceneQueryScratch>();
  PlannerWorkspace ws(model, static_cast<int>(obstacles.size()));
  PlannerInput pin;
  pin.q = &q;
  pin.obstacles = obstacles.data();
  pin.num_obstacles = static_cast<int>(obstacles.size());
  pin.scene = scene.get();
  pin.scene_scratch = scene ? scratch.get() : nullptr;
  pin.tip_measured = pin.target = Vec3::Zero();  // no attraction: not needed here
  PlanStep(model, params, pin, &ws, nullptr);
  std::vector<PspInput> out;
  for (int a = 0; a < ws.out.num_psps; ++a) {
    out.push_back({ws.out.psps[a].segment, ws.out.psps[a].position, ws.out.psps[a].v_rep});
  }
  return out;
}

SceneInputs InputsFromSimulation(const Simulation& sim, const std::vector<Vec3>& target_path) {
  SceneInputs in;
  // The spheres as planned (measured ones where they were), then every other kind.
  std::vector<WorldObstacle> sphere_specs;
  for (const WorldObstacle& o : sim.world().obstacles()) {
    if (o.kind() == ObstacleKind::kSphere) sphere_specs.push_back(o);
  }
  in.obstacles = PlannedSpheres(sim.obstacles(), sphere_specs);
  for (int i = 0; i < sim.world().num_obstacles(); ++i) {
    if (sim.world().obstacles()[i].kind() != ObstacleKind::kSphere) {
      in.obstacles.push_back(sim.world().ObstacleAt(i, sim.time()));
    }
  }
  in.has_target = true;
  in.target = sim.target();
  in.target_path = target_path;
  in.params = sim.params();
  const PlannerOutput& out = sim.planner_output();
  for (int a = 0; a < out.num_psps; ++a) {
    in.psps.push_back({out.psps[a].segment, out.psps[a].position, out.psps[a].v_rep});
  }
  if (sim.params().guide == GuideMode::kGlobal) {
    if (const std::shared_ptr<const GuidePath> path = sim.guide_path()) {
      in.guide_tip_curve = path->tip_curve;
      AddGuideGhosts(path->waypoints, &in);
    }
  }
  return in;
}

render::Scene BuildScene(const RobotModel& model, const VecQ& q, const SceneInputs& in,
                         const SceneStyle& style) {
  render::Scene scene;
  KinematicsWorkspace ws;
  UpdateKinematics(model, q, &ws);
  scene.base_pose = Iso3::Identity();
  scene.base_pose.linear() = ws.frame_R[0];
  scene.base_pose.translation() = ws.frame_o[0];
  scene.ground_height = -0.1;  // the base stand (plate + housing) is 0.1 m tall
  scene.axes_length = 0.25 * model.NominalLength();

  // Base assembly (assets/ meshes in the base frame) and the example environment.
  if (style.base_meshes) {
    scene.meshes.push_back(
        {"base_plate.obj", scene.base_pose, {0.55f, 0.57f, 0.6f, 1}, Vec3(0.16, 0.16, 0.008)});
    scene.meshes.push_back(
        {"motor_housing.obj", scene.base_pose, {0.3f, 0.32f, 0.36f, 1}, Vec3(0.1, 0.1, 0.09)});
  }
  if (style.environment) {
    scene.meshes.push_back(
        {"environment_cell.obj", Iso3::Identity(), {0.7f, 0.66f, 0.58f, 1}, Vec3(0.05, 0.05, 0.3)});
  }

  // Arm: backbone samples per segment, rings at the segment ends, tendon paths.
  const int m = std::max(2, style.samples_per_segment);
  for (int i = 0; i < model.num_segments(); ++i) {
    const SegmentSpec& spec = model.segments[i];
    render::SceneSegment seg;
    seg.body_radius = spec.body_radius;
    seg.color = kSegmentColors[i % 4];
    for (int k = 0; k <= m; ++k) seg.backbone.push_back(PointPosition(ws, i, double(k) / m));
    scene.segments.push_back(seg);
    scene.rings.push_back({PointFrame(ws, i, 1.0), 1.25 * spec.body_radius});
    if (i == 0) scene.rings.push_back({PointFrame(ws, 0, 0.0), 1.25 * spec.body_radius});
    if (style.tendons) {
      // Drawn just outside the body when the tendons run on its surface, to stay visible.
      const double r = std::max(spec.tendon_radius, 1.04 * spec.body_radius);
      for (int j = 0; j < 3; ++j) {
        const double beta = 2 * M_PI * j / 3 + spec.tendon_offset;
        render::ScenePolyline line;
        line.color = {0.15f, 0.15f, 0.18f, 1};
        for (int k = 0; k <= m; ++k) {
          line.points.push_back(PointFrame(ws, i, double(k) / m) *
                                Vec3(r * std::cos(beta), r * std::sin(beta), 0));
        }
        scene.tendons.push_back(line);
      }
    }
  }

  // Obstacles with their rho0 shells; PSPs with their repulsive velocities.
  for (int i = 0; i < static_cast<int>(in.obstacles.size()); ++i) {
    AddObstacle(in.obstacles[i], i, in.params.rho0, &scene);
  }
  const std::vector<Obstacle> obstacles = PlanningObstacles(in);
  if (style.psps) {
    const std::vector<PspInput> psps =
        in.psps.empty() ? PlannerPsps(model, q, in.params, obstacles, in.obstacles) : in.psps;
    for (const PspInput& in_psp : psps) {
      render::ScenePsp psp;
      psp.position = in_psp.position;
      const int seg = std::clamp(in_psp.segment, 0, model.num_segments() - 1);
      psp.radius = 1.1 * model.segments[seg].body_radius;
      const double speed = in_psp.v_rep.norm();
      if (speed > 1e-9) {
        const Vec3 dir = in_psp.v_rep / speed;
        const double length = 0.01 + 0.05 * speed / (speed + style.psp_arrow_speed);
        psp.repulsion = {psp.position + psp.radius * dir, length * dir, {0.85f, 0.15f, 0.55f, 1}};
      }
      scene.psps.push_back(psp);
    }
  }
  scene.has_target = in.has_target;
  scene.target = in.target;
  scene.target_path.points = in.target_path;
  scene.target_path.color = {0.1f, 0.6f, 0.2f, 1};

  AddGuidePath(model, in, style.samples_per_segment, &scene);

  if (style.slice != SlicePlane::kNone) {
    const Vec3 center = in.has_target ? in.target : ws.frame_o[model.num_segments()];
    const double half_size =
        style.slice_half_size > 0 ? style.slice_half_size : 0.45 * model.NominalLength();
    BuildSlice(in, obstacles, style, half_size, center, &scene.slice);
  }
  return scene;
}

void AddGuidePath(const RobotModel& model, const SceneInputs& in, int samples_per_segment,
                  render::Scene* scene) {
  if (in.guide_tip_curve.size() >= 2) {
    render::SceneTubePath tip;
    tip.points = in.guide_tip_curve;
    tip.radius = 0.0015;
    tip.end_ball_radius = 0.003;
    tip.color = {0.62f, 0.22f, 0.88f, 1.0f};
    scene->tube_paths.push_back(std::move(tip));
  }
  const int m = std::max(2, samples_per_segment / 2);
  KinematicsWorkspace ws;
  for (const VecQ& q : in.guide_ghosts) {
    if (q.size() != model.dof()) continue;
    UpdateKinematics(model, q, &ws);
    render::SceneTubePath ghost;
    ghost.radius = 0.3 * model.segments[0].body_radius;
    ghost.end_ball_radius = 1.5 * ghost.radius;
    ghost.color = {0.5f, 0.3f, 0.88f, 0.45f};
    ghost.points.push_back(PointPosition(ws, 0, 0.0));
    for (int i = 0; i < model.num_segments(); ++i) {
      for (int k = 1; k <= m; ++k) ghost.points.push_back(PointPosition(ws, i, double(k) / m));
    }
    scene->tube_paths.push_back(std::move(ghost));
  }
}

render::Camera FrameCamera(const RobotModel& model, const VecQ& q, const SceneInputs& in) {
  KinematicsWorkspace ws;
  UpdateKinematics(model, q, &ws);
  // Bounds of the arm at full length around its base, the current tip and the obstacles.
  Eigen::AlignedBox3d box;
  const Vec3 base = ws.frame_o[0];
  const double reach = model.NominalLength();
  box.extend(base + Vec3(-0.3 * reach, -0.3 * reach, -0.1));
  box.extend(base + Vec3(0.3 * reach, 0.3 * reach, reach));
  box.extend(ws.frame_o[model.num_segments()]);
  // Every obstacle whole: the ball around it (a tube standing over the arm is framed to its top).
  for (const WorldObstacle& ob : in.obstacles) {
    const Obstacle ball = ob.PlanningSphere(ob.time);
    box.extend(ball.center - Vec3::Constant(ball.radius));
    box.extend(ball.center + Vec3::Constant(ball.radius));
  }
  if (in.has_target) box.extend(in.target);
  render::Camera cam;
  cam.target = box.center();
  const double radius = 0.5 * box.diagonal().norm();
  cam.distance = 1.12 * radius / std::sin(0.5 * cam.fov_y);
  return cam;
}

}  // namespace tendril::app
