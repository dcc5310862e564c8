// The live world (docs/ARCHITECTURE.md, Data flow of a cycle): the obstacles and the target and
// their motion, on the simulation's clock. Built from a Scenario (which stays what was loaded),
// edited between cycles by whoever owns the simulation (the worker applies the operator's
// edits), and written back to a Scenario to save what is on screen. Advance(t) fills the
// planner's sphere proxies into a preallocated array: no allocation per cycle unless an edit
// added obstacles beyond the reserve.
#pragma once

#include <string>
#include <vector>

#include "core/planner/planner.h"
#include "core/world/obstacle.h"
#include "core/world/scenario.h"

namespace tendril {

class World {
 public:
  World() = default;
  // The scenario's obstacles and target, its t = 0 being the world's.
  explicit World(const Scenario& scenario);

  // The planner's input at time t [s]: every obstacle's proxy and the target. Obstacles the
  // plant measures itself (`measured`, world frame [m]) replace the first ones' centres.
  void Advance(double t, const Vec3* measured = nullptr, int num_measured = 0);
  const std::vector<Obstacle>& spheres() const { return spheres_; }  // as of the last Advance
  const Vec3& target() const { return target_; }                     // as of the last Advance

  // Any time, without advancing.
  Vec3 TargetAt(double t) const { return target_motion_.At(t); }
  const TargetSpec& target_motion() const { return target_motion_; }
  int num_obstacles() const { return static_cast<int>(obstacles_.size()); }
  const std::vector<WorldObstacle>& obstacles() const { return obstacles_; }
  // Obstacle i described at time t (center = where it is then).
  WorldObstacle ObstacleAt(int i, double t) const { return obstacles_[i].AsOf(t); }

  // Edits, between cycles; `now` is the simulation's time [s]. Indices must be valid.
  // Puts obstacle i at `position` now; it moves on from there with its velocity.
  void Move(int i, const Vec3& position, double now);
  // Obstacle i keeps its position now and moves on at `velocity` (zero: static).
  void SetVelocity(int i, const Vec3& velocity, double now);
  // Holds obstacle i where it is now (a drag), or lets it move on from there (the drop).
  void SetDragged(int i, bool dragged, double now);
  void SetRadius(int i, double radius) { obstacles_[i].radius = radius; }
  void SetMesh(int i, const std::string& mesh) { obstacles_[i].mesh = mesh; }
  // Adds `obstacle` as described (at its own `time`); returns its index.
  int Add(const WorldObstacle& obstacle);
  void Remove(int i);
  // The target follows `motion` on the world's clock (a scenario's own target motion).
  void SetTarget(const TargetSpec& motion) { target_motion_ = motion; }
  // The target stays at `position`.
  void SetTargetPosition(const Vec3& position);

  // A scenario whose world at t = 0 is this world at time t (re-referenced: t becomes 0); the
  // rest comes from `base`. Saving what is on screen uses t = now, a reset t = 0.
  Scenario ToScenario(const Scenario& base, double t) const;

 private:
  void Reserve();

  std::vector<WorldObstacle> obstacles_;
  TargetSpec target_motion_;
  std::vector<Obstacle> spheres_;  // capacity kept above obstacles_.size()
  Vec3 target_ = Vec3::Zero();
};

}  // namespace tendril
