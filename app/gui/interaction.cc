#include "app/gui/interaction.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>

#include "core/world/obstacle_files.h"
#include "core/world/scenario_obstacles.h"
#include "core/world/world.h"
#include "render/mesh_loader.h"

namespace tendril::app {
namespace {

DragMode AxisMode(int axis) {
  return axis == 0 ? DragMode::kAxisX : axis == 1 ? DragMode::kAxisY : DragMode::kAxisZ;
}

}  // namespace

namespace {

// `name` as given if it exists, else in assets/ if it is there; absolute (a saved scenario then
// finds it from anywhere).
std::string ResolveObstacleFile(const std::string& name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p(name);
  if (!fs::exists(p, ec) && p.is_relative()) p = render::AssetPath(name);
  return fs::exists(p, ec) ? fs::absolute(p, ec).lexically_normal().string() : name;
}

bool Positive(double v, const char* what, std::string* error) {
  if (std::isfinite(v) && v > 0) return true;
  *error = std::string(what) + " must be > 0";
  return false;
}

// The file part of the form: a mesh's triangles or a point set's points (of the form's point
// radius) as o's shape, or *error.
bool LoadFormFile(const NewObstacleSpec& spec, WorldObstacle* o, std::string* error) {
  if (spec.file.empty()) {
    *error = spec.kind == ObstacleKind::kMesh ? "give a mesh file (OBJ, STL, PLY, ...)"
                                              : "give a point file (.xyz or ASCII .ply)";
    return false;
  }
  const std::string path = ResolveObstacleFile(spec.file);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    *error = spec.file + ": no such file";
    return false;
  }
  try {  // the loaders' ConfigError says file:line and what is wrong
    if (spec.kind == ObstacleKind::kMesh) {
      o->shape = MeshShape{path, spec.scale, LoadTriangleMesh(path, spec.scale)};
      return true;
    }
    auto points =
        std::make_shared<const std::vector<Vec3>>(LoadPointFile(path, kDefaultPointCapacity));
    if (points->empty()) {
      *error = spec.file + ": no points";
      return false;
    }
    o->shape = PointSetShape{spec.point_radius, std::move(points), path};
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
  return true;
}

}  // namespace

bool ValidMeshScale(double scale, std::string* error) {
  if (std::isfinite(scale) && scale > 0 && scale <= kMaxMeshScale) return true;
  char buf[96];
  std::snprintf(buf, sizeof buf, "scale must be > 0 and at most %g (the file's units to metres)",
                kMaxMeshScale);
  *error = buf;
  return false;
}

bool SetMeshScale(double scale, WorldObstacle* o, std::string* error) {
  MeshShape* mesh = std::get_if<MeshShape>(&o->shape);
  if (!mesh) {
    *error = "only a mesh has a scale";
    return false;
  }
  if (!ValidMeshScale(scale, error)) return false;
  try {  // the loader's ConfigError says file:line and what is wrong
    std::shared_ptr<const TriangleMesh> triangles =
        LoadTriangleMesh(ResolveObstacleFile(mesh->file), scale);
    mesh->triangles = std::move(triangles);
    mesh->scale = scale;
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
  return true;
}

bool SetMeshScaleFromText(const std::string& text, WorldObstacle* o, std::string* error) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double scale = std::strtod(begin, &end);
  while (end && (*end == ' ' || *end == '\t')) ++end;
  if (end == begin || !end || *end != '\0') {
    *error = "scale: \"" + text + "\" is not a number";
    return false;
  }
  return SetMeshScale(scale, o, error);
}

std::optional<WorldObstacle> MakeNewObstacle(const NewObstacleSpec& spec, std::string* error) {
  WorldObstacle o;
  switch (spec.kind) {  // the form's choice of kind: each builds its shape
    case ObstacleKind::kSphere:
      if (!Positive(spec.radius, "radius", error)) return std::nullopt;
      o.shape = SphereShape{spec.radius, ""};
      break;
    case ObstacleKind::kCapsule:
      if (!Positive(spec.radius, "radius", error) || !Positive(spec.length, "length", error)) {
        return std::nullopt;
      }
      o.shape =
          CapsuleShape{Vec3(0, 0, -0.5 * spec.length), Vec3(0, 0, 0.5 * spec.length), spec.radius};
      break;
    case ObstacleKind::kBox:
      if (!Positive(spec.size.minCoeff(), "every edge", error)) return std::nullopt;
      o.shape = BoxShape{spec.size};
      break;
    case ObstacleKind::kMesh:
      if (!ValidMeshScale(spec.scale, error)) return std::nullopt;
      if (!LoadFormFile(spec, &o, error)) return std::nullopt;
      break;
    case ObstacleKind::kPointSet:
      if (!(spec.point_radius >= 0)) {
        *error = "point radius must be >= 0";
        return std::nullopt;
      }
      if (!LoadFormFile(spec, &o, error)) return std::nullopt;
      break;
  }
  return o;
}

void PlaceInFrontOfArm(const Snapshot& s, const Vec3& eye, double gap, WorldObstacle* o) {
  if (!s.scenario) return;
  const RobotModel& robot = s.scenario->robot;
  const int per = std::max(1, s.samples_per_segment);
  const int nseg = robot.num_segments();
  // Level with the middle of the last segment (where the arm works), toward the camera.
  const int mid =
      std::min<int>(static_cast<int>(s.backbone.size()) - 1, (nseg - 1) * per + per / 2);
  const Vec3 anchor = s.backbone.empty() ? s.tip : s.backbone[std::max(0, mid)];
  Vec3 dir = eye - anchor;
  dir.z() = 0;
  dir = dir.norm() > 1e-9 ? Vec3(dir.normalized()) : Vec3::UnitX();
  // The ball's centre relative to the obstacle's frame origin.
  o->time = s.time_s;
  const Obstacle ball0 = o->PlanningSphere(o->time);
  const Vec3 offset = ball0.center - o->center;
  // Out along dir until the ball is `gap` clear of every sampled point of the body.
  auto clearance = [&](const Vec3& c) {
    double d = 1e9;
    for (size_t k = 0; k < s.backbone.size(); ++k) {
      const int seg = std::min(nseg - 1, static_cast<int>(k) / per);
      d = std::min(d, (s.backbone[k] - c).norm() - ball0.radius - robot.segments[seg].body_radius);
    }
    return d;
  };
  double distance = ball0.radius + gap;
  for (int i = 0; i < 200 && clearance(anchor + distance * dir) < gap; ++i) distance += 0.005;
  o->center = anchor + distance * dir - offset;
}

Scenario ScenarioOnScreen(const Snapshot& s, const WorldEdit& edit) {
  // The world on screen at the snapshot's time, written re-referenced so that now becomes t = 0.
  const double now = s.time_s;
  World world;
  for (const WorldObstacle& o : edit.obstacles) {
    WorldObstacle on_screen = o;
    on_screen.time = now;  // its centre is where it is drawn now
    on_screen.dragged = false;
    world.Add(on_screen);
  }
  TargetSpec target;
  target.position = edit.target_now;
  target.start_time = now;
  if (edit.target.mode == TargetMode::kLine) {
    target.has_end = true;
    target.end = edit.target.end;
    target.speed = edit.target.speed;
  }
  world.SetTarget(target);
  Scenario sc = world.ToScenario(*s.scenario, now);
  sc.initial_q = s.q;
  return sc;
}

Obstacle Interaction::PickBall(const WorldObstacle& o) {
  // Every kind by the ball around it, where the edit has it (centre refers to its `time`).
  return o.PlanningSphere(o.time);
}

Vec3 Interaction::CenterOf(const WorldEdit& world, PickId id) {
  if (id.kind == PickKind::kObstacle) return PickBall(world.obstacles[id.index]).center;
  return world.target_now;
}

void Interaction::MoveTo(WorldEdit* world, PickId id, const Vec3& center) {
  if (id.kind == PickKind::kObstacle) {
    // By the displacement of its handle point: a capsule or point set whose frame origin is not
    // its middle moves without a jump.
    world->obstacles[id.index].center += center - CenterOf(*world, id);
  } else if (id.kind == PickKind::kTarget) {
    // The path moves with the target: shift its anchor (and a line's end) by the same amount.
    const Vec3 delta = center - world->target_now;
    if (world->target.mode == TargetMode::kScenario) world->target.mode = TargetMode::kStatic;
    if (world->target.mode == TargetMode::kStatic || world->target.mode == TargetMode::kVelocity) {
      world->target.position = center;
    } else {
      world->target.position += delta;
      world->target.end += delta;
    }
    world->target_now = center;
  }
}

double Interaction::HandleLength(const ViewProjection& vp, const Vec3& at) const {
  return kHandlePixels * WorldPerPixel(vp, at);
}

PickId Interaction::PickAt(const ViewProjection& vp, const Vec2& pixel,
                           const WorldEdit& world) const {
  // Spheres: the target (index 0 in the list) and the obstacles; the nearest hit wins.
  std::vector<PickSphere> spheres;
  spheres.reserve(world.obstacles.size() + 1);
  // Keep small things pickable: at least 6 px of radius.
  const double min_r = 6 * WorldPerPixel(vp, world.target_now);
  spheres.push_back({world.target_now, std::max(world.target_pick_radius, min_r)});
  for (const WorldObstacle& o : world.obstacles) {
    const Obstacle ball = PickBall(o);
    spheres.push_back({ball.center, ball.radius});
  }
  const SphereHit hit = NearestSphere(PixelRay(vp, pixel), spheres);
  PickId id;
  if (hit.index == 0) id.kind = PickKind::kTarget;
  if (hit.index > 0) id = ObstaclePick(world, hit.index - 1);
  return id;
}

bool Interaction::Update(const ViewProjection& vp, const MouseInput& in, WorldEdit* world,
                         bool* consumed) {
  *consumed = false;
  Validate(*world);
  bool changed = false;

  if (drag_.active()) {
    *consumed = true;
    // The depth modifier switches the constraint mid-drag, from where the object is.
    if (in.depth_modifier != depth_ && drag_.mode() != DragMode::kAxisX &&
        drag_.mode() != DragMode::kAxisY && drag_.mode() != DragMode::kAxisZ) {
      depth_ = in.depth_modifier;
      drag_.SetMode(vp, in.position, depth_ ? DragMode::kDepth : DragMode::kViewPlane);
    }
    const Vec3 c = drag_.Update(vp, in.position);
    if ((c - CenterOf(*world, selected_)).norm() > 0) {
      MoveTo(world, selected_, c);
      changed = true;
    }
    if (in.left_released || !in.left_down) {
      current_.drop_pixel = in.position;
      current_.center = c;
      drops_.push_back(current_);
      drag_.End();
      hot_handle_ = -1;
    }
    return changed;
  }

  if (in.over_ui) {
    hover_ = PickId();
    hot_handle_ = -1;
    return false;
  }

  // Hover: a handle of the selection first, then objects.
  hot_handle_ = -1;
  if (selected_.kind != PickKind::kNone) {
    const Vec3 c = CenterOf(*world, selected_);
    hot_handle_ = PickAxisHandle(vp, in.position, c, HandleLength(vp, c), kHandleTolerance);
  }
  hover_ = hot_handle_ >= 0 ? selected_ : PickAt(vp, in.position, *world);

  if (in.left_pressed) {
    if (hot_handle_ >= 0 || hover_.kind != PickKind::kNone) {
      // Press on a handle: axis drag; on an object: select it and drag on the view plane.
      selected_ = hover_;
      const Vec3 c = CenterOf(*world, selected_);
      depth_ = in.depth_modifier && hot_handle_ < 0;
      const DragMode mode = hot_handle_ >= 0 ? AxisMode(hot_handle_)
                            : depth_         ? DragMode::kDepth
                                             : DragMode::kViewPlane;
      drag_.Begin(vp, in.position, c, mode);
      current_ = DropEvent();
      current_.what = selected_;
      current_.press_pixel = in.position;
      current_.start = c;
      current_.mode = mode;
      *consumed = true;
    } else {
      selected_ = PickId();  // a click on empty space clears the selection (and orbits)
    }
  }
  return changed;
}

bool Interaction::Nudge(const Vec3& delta, WorldEdit* world) {
  if (selected_.kind == PickKind::kNone || drag_.active()) return false;
  MoveTo(world, selected_, CenterOf(*world, selected_) + delta);
  return true;
}

namespace {

// Finds pick p's obstacle in `world` again: its row by its id, or a new one's row (taking the
// id the planner gave it there). False when it is gone.
bool Refind(const WorldEdit& world, PickId* p) {
  if (p->kind != PickKind::kObstacle) return true;
  const std::vector<WorldObstacle>& obs = world.obstacles;
  const int n = static_cast<int>(obs.size());
  if (p->id >= 0) {
    for (int i = 0; i < n; ++i) {
      if (obs[i].id == p->id) {
        p->index = i;
        return true;
      }
    }
    return false;
  }
  if (p->index < 0 || p->index >= n) return false;
  p->id = obs[p->index].id;  // stays -1 while the planner has not numbered it
  return true;
}

}  // namespace

PickId ObstaclePick(const WorldEdit& world, int index) {
  PickId p;
  p.kind = PickKind::kObstacle;
  p.index = index;
  if (index >= 0 && index < static_cast<int>(world.obstacles.size())) {
    p.id = world.obstacles[index].id;
  }
  return p;
}

void Interaction::Validate(const WorldEdit& world) {
  if (!Refind(world, &selected_)) {
    selected_ = PickId();
    drag_.End();
  }
  if (!Refind(world, &hover_)) hover_ = PickId();
}

bool Interaction::DeleteSelected(WorldEdit* world) {
  Validate(*world);
  if (selected_.kind != PickKind::kObstacle) return false;
  world->obstacles.erase(world->obstacles.begin() + selected_.index);
  selected_ = PickId();
  drag_.End();
  Validate(*world);  // the hovered one may have been it, or have moved up a row
  return true;
}

std::vector<DropEvent> Interaction::TakeDrops() {
  std::vector<DropEvent> out;
  out.swap(drops_);
  return out;
}

}  // namespace tendril::app
