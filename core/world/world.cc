#include "core/world/world.h"

namespace tendril {

namespace {
// Spare capacity for obstacles the operator adds, so that adding one does not allocate in
// the cycle (docs/ARCHITECTURE.md, Threads: what runs at 1 kHz).
constexpr size_t kSpareObstacles = 8;
}  // namespace

World::World(const Scenario& scenario)
    : obstacles_(scenario.obstacles), target_motion_(scenario.target) {
  Reserve();
}

void World::Reserve() {
  if (spheres_.capacity() < obstacles_.size() + 1) {
    spheres_.reserve(obstacles_.size() + kSpareObstacles);
  }
}

void World::Advance(double t, const Vec3* measured, int num_measured) {
  const size_t n = obstacles_.size();
  spheres_.resize(n);  // within the reserve
  for (size_t b = 0; b < n; ++b) spheres_[b] = obstacles_[b].PlanningSphere(t);
  for (int b = 0; b < num_measured && b < static_cast<int>(n); ++b) {
    spheres_[b].center = measured[b];
  }
  target_ = target_motion_.At(t);
}

void World::Move(int i, const Vec3& position, double now) {
  WorldObstacle& o = obstacles_[i];
  o.center = position;
  o.time = now;
}

void World::SetVelocity(int i, const Vec3& velocity, double now) {
  WorldObstacle& o = obstacles_[i];
  o = o.AsOf(now);
  o.velocity = velocity;
}

void World::SetDragged(int i, bool dragged, double now) {
  WorldObstacle& o = obstacles_[i];
  if (o.dragged == dragged) return;
  o = o.AsOf(now);  // held (or released) where it is now
  o.dragged = dragged;
}

int World::Add(const WorldObstacle& obstacle) {
  obstacles_.push_back(obstacle);
  Reserve();
  return static_cast<int>(obstacles_.size()) - 1;
}

void World::Remove(int i) {
  obstacles_.erase(obstacles_.begin() + i);
  if (spheres_.size() > obstacles_.size()) spheres_.resize(obstacles_.size());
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
