#include "core/world/world.h"

#include <algorithm>

#include "core/base/overloaded.h"

namespace tendril {

namespace {
// Spare capacity for obstacles the operator adds, so that adding one does not allocate in
// the cycle (docs/ARCHITECTURE.md, Threads: what runs at 1 kHz).
constexpr size_t kSpareObstacles = 8;
}  // namespace

std::unique_ptr<GeometryScene> SceneOfObstacles(const std::vector<WorldObstacle>& obstacles,
                                                double t) {
  Scenario sc;
  sc.obstacles = obstacles;
  World world(sc);
  world.Advance(t);
  if (!world.scene()) return nullptr;
  return std::move(world.scene_);
}

World::World() : scene_(std::make_unique<GeometryScene>()) {}

World::World(const Scenario& scenario)
    : obstacles_(scenario.obstacles), target_motion_(scenario.target) {
  AssignObstacleIds(&obstacles_, &next_id_);
  Reserve();
  BuildScene();
}

World::World(const World& other)
    : obstacles_(other.obstacles_),
      target_motion_(other.target_motion_),
      target_(other.target_),
      advanced_to_(other.advanced_to_),
      next_id_(other.next_id_),
      num_measured_(other.num_measured_) {
  Reserve();
  spheres_ = other.spheres_;
  BuildScene();
}

World& World::operator=(const World& other) {
  if (this == &other) return *this;
  obstacles_ = other.obstacles_;
  target_motion_ = other.target_motion_;
  target_ = other.target_;
  advanced_to_ = other.advanced_to_;
  next_id_ = other.next_id_;
  num_measured_ = other.num_measured_;
  Reserve();
  spheres_ = other.spheres_;
  BuildScene();
  return *this;
}

World::~World() = default;

void World::Reserve() {
  if (spheres_.capacity() < obstacles_.size() + 1) {
    spheres_.reserve(obstacles_.size() + kSpareObstacles);
  }
}

void AssignObstacleIds(std::vector<WorldObstacle>* obstacles, int* next_id) {
  std::vector<WorldObstacle>& obs = *obstacles;
  for (const WorldObstacle& o : obs) *next_id = std::max(*next_id, o.id + 1);
  for (size_t i = 0; i < obs.size(); ++i) {
    WorldObstacle& o = obs[i];
    bool taken = false;
    for (size_t j = 0; j < i && !taken && o.id >= 0; ++j) taken = obs[j].id == o.id;
    if (o.id < 0 || taken) o.id = (*next_id)++;
  }
}

int World::IndexOf(int id) const {
  for (size_t i = 0; i < obstacles_.size(); ++i) {
    if (obstacles_[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

int World::FindByName(const std::string& name) const {
  for (size_t i = 0; i < obstacles_.size() && !name.empty(); ++i) {
    if (obstacles_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

void World::BuildScene() {
  scene_ = std::make_unique<GeometryScene>();
  scene_id_.assign(obstacles_.size(), -1);
  scene_owner_.clear();
  scene_stable_id_.clear();
  size_t max_points = 0;
  for (size_t i = 0; i < obstacles_.size(); ++i) {
    const int id = std::visit(
        Overloaded{
            [](const SphereShape&) { return -1; },  // the planner's spheres
            [this](const CapsuleShape& c) { return scene_->AddCapsule(c.a, c.b, c.radius); },
            [this](const BoxShape& box) { return scene_->AddBox(box.size, Iso3::Identity()); },
            [this](const MeshShape& mesh) {
              return scene_->AddMesh(mesh.triangles, Iso3::Identity());
            },
            [this, &max_points](const PointSetShape& set) {
              const int n = set.points ? static_cast<int>(set.points->size()) : 0;
              max_points = std::max(max_points, static_cast<size_t>(n));
              return scene_->AddPointSet(n, set.radius);
            }},
        obstacles_[i].shape);
    if (id < 0) continue;
    scene_id_[i] = id;
    scene_owner_.push_back(static_cast<int>(i));
    scene_stable_id_.push_back(obstacles_[i].id);
  }
  scene_count_ = scene_->size();
  point_buffer_.resize(max_points);
  scene_placed_ = false;
}

void World::PlaceInScene(int i, int id, double t) {
  const WorldObstacle& o = obstacles_[i];
  const Iso3 pose = o.PoseAt(t);
  std::visit(Overloaded{[](const SphereShape&) {},
                        [&](const CapsuleShape& c) {
                          scene_->SetCapsule(id, pose * c.a, pose * c.b, c.radius);
                        },
                        [&](const BoxShape&) { scene_->SetPose(id, pose); },
                        [&](const MeshShape&) { scene_->SetPose(id, pose); },
                        [&](const PointSetShape& set) {
                          const std::vector<Vec3>& pts = *set.points;
                          const int n = static_cast<int>(pts.size());
                          for (int k = 0; k < n; ++k) point_buffer_[k] = pose * pts[k];
                          scene_->SetPoints(id, point_buffer_.data(), n);
                        }},
             o.shape);
}

void World::Advance(double t, const Vec3* measured, int num_measured) {
  advanced_to_ = t;
  const size_t n = obstacles_.size();
  spheres_.clear();  // within the reserve
  for (size_t b = 0; b < n; ++b) {
    const WorldObstacle& o = obstacles_[b];
    if (o.kind() != ObstacleKind::kSphere) continue;
    spheres_.push_back(o.PlanningSphere(t));
    if (static_cast<int>(spheres_.size()) <= num_measured) {
      spheres_.back().center = measured[spheres_.size() - 1];
    }
  }
  num_measured_ = std::min(num_measured, static_cast<int>(spheres_.size()));
  // The scene: the moving obstacles every cycle, all of them after an edit.
  PlaceSceneObstacles(t, /*moving=*/true);
  target_ = target_motion_.At(t);
}

void World::PlaceSceneObstacles(double t, bool moving) {
  bool changed = false;
  for (size_t i = 0; i < obstacles_.size() && scene_count_ > 0; ++i) {
    const int id = scene_id_[i];
    if (id < 0) continue;
    const bool moves = moving && obstacles_[i].motion() == ObstacleMotion::kConstantVelocity;
    if (scene_placed_ && !moves) continue;
    PlaceInScene(static_cast<int>(i), id, t);
    changed = true;
  }
  if (changed) scene_->Commit();
  scene_placed_ = true;
}

void World::Move(int i, const Vec3& position, double now) {
  WorldObstacle& o = obstacles_[i];
  o.center = position;
  o.time = now;
  scene_placed_ = false;
}

void World::SetVelocity(int i, const Vec3& velocity, double now) {
  WorldObstacle& o = obstacles_[i];
  o = o.AsOf(now);
  o.velocity = velocity;
  scene_placed_ = false;
}

void World::SetDragged(int i, bool dragged, double now) {
  WorldObstacle& o = obstacles_[i];
  if (o.dragged == dragged) return;
  o = o.AsOf(now);  // held (or released) where it is now
  o.dragged = dragged;
  scene_placed_ = false;
}

void World::SetRadius(int i, double radius) {
  double* r = RadiusOf(&obstacles_[i].shape);
  if (!r || *r == radius) return;  // every edit sets it: no rebuild for nothing
  *r = radius;
  // A point set's radius is fixed at its construction: rebuilt (an edit, outside the cycle).
  if (obstacles_[i].kind() == ObstacleKind::kPointSet) BuildScene();
  scene_placed_ = false;
}

void World::SetDrawMesh(int i, const std::string& draw_mesh) {
  if (auto* sphere = std::get_if<SphereShape>(&obstacles_[i].shape)) sphere->draw_mesh = draw_mesh;
}

int World::Add(const WorldObstacle& obstacle) {
  obstacles_.push_back(obstacle);
  // Names stay unique (the interface refuses a taken one first): a copy's is dropped.
  if (!obstacle.name.empty() && FindByName(obstacle.name) != num_obstacles() - 1) {
    obstacles_.back().name.clear();
  }
  AssignObstacleIds(&obstacles_, &next_id_);
  Reserve();
  if (obstacle.kind() != ObstacleKind::kSphere) BuildScene();
  scene_id_.resize(obstacles_.size(), -1);
  return static_cast<int>(obstacles_.size()) - 1;
}

void World::Remove(int i) {
  const bool in_scene = obstacles_[i].kind() != ObstacleKind::kSphere;
  obstacles_.erase(obstacles_.begin() + i);
  if (in_scene) {
    BuildScene();
  } else {
    scene_id_.erase(scene_id_.begin() + i);
    for (int& owner : scene_owner_) owner -= owner > i ? 1 : 0;
  }
  if (spheres_.size() > obstacles_.size()) spheres_.resize(obstacles_.size());
}

void World::Replace(int i, const WorldObstacle& obstacle) {
  const int id = obstacles_[i].id;
  std::string name = obstacle.name.empty() ? obstacles_[i].name : obstacle.name;
  const bool in_scene =
      obstacles_[i].kind() != ObstacleKind::kSphere || obstacle.kind() != ObstacleKind::kSphere;
  obstacles_[i] = obstacle;
  obstacles_[i].id = id;
  obstacles_[i].name = std::move(name);
  if (in_scene) BuildScene();
  scene_placed_ = false;
}

void World::SetTargetPosition(const Vec3& position) {
  TargetSpec spec;
  spec.position = position;
  target_motion_ = spec;
}

Scenario World::ToScenario(const Scenario& base, double t) const {
  Scenario sc = base;
  sc.target = target_motion_.Rebased(t);
  sc.obstacles.clear();
  for (const WorldObstacle& o : obstacles_) {
    WorldObstacle saved = o.AsOf(t);
    saved.time = 0;
    saved.dragged = false;  // a file's obstacle is not held by anyone
    sc.obstacles.push_back(saved);
  }
  return sc;
}

}  // namespace tendril
