#include "core/loop/run_metrics.h"

#include <algorithm>
#include <cmath>

#include "core/geometry/arc.h"
#include "core/loop/realistic_plant.h"
#include "core/model/closest_point.h"
#include "core/planner/scene_repulsion.h"

namespace tendril {

BodyDistance BodyObstacleDistance(const RobotModel& model, const KinematicsWorkspace& kin,
                                  const Obstacle& ob) {
  BodyDistance best{1e9, 1e9};
  for (int s = 0; s < model.num_segments(); ++s) {
    const double body = model.segments[s].body_radius;
    for (int k = 0; k <= kClearanceSamplesPerSegment; ++k) {
      const Vec3 p = PointPosition(kin, s, static_cast<double>(k) / kClearanceSamplesPerSegment);
      const double d = (p - ob.center).norm() - ob.radius;
      best.backbone = std::min(best.backbone, d);
      best.surface = std::min(best.surface, d - body);
    }
  }
  return best;
}

BodyDistance BodyObstacleDistance(const RobotModel& model, const TrueBody& truth,
                                  const Obstacle& ob) {
  BodyDistance best{1e9, 1e9};
  for (int s = 0; s < model.num_segments(); ++s) {
    const double body = model.segments[s].body_radius;
    for (int k = 0; k <= kClearanceSamplesPerSegment; ++k) {
      const Vec3 p = truth.Point(s, static_cast<double>(k) / kClearanceSamplesPerSegment);
      const double d = (p - ob.center).norm() - ob.radius;
      best.backbone = std::min(best.backbone, d);
      best.surface = std::min(best.surface, d - body);
    }
  }
  return best;
}

double MaxTendonStrain(const RobotModel& model, const VecQ& q) {
  double m = 0;
  for (int s = 0; s < model.num_segments(); ++s) {
    const SegmentSpec& spec = model.segments[s];
    for (int j = 0; j < 3; ++j) {
      const double strain = std::abs(q[TendonIndex(s, j)] - spec.normal_length) /
                            (spec.max_strain * spec.normal_length);
      m = std::max(m, strain);
    }
  }
  return m;
}

CycleTimeStats SummarizeCycleTimes(std::vector<double>* v) {
  CycleTimeStats st;
  if (v->empty()) return st;
  std::sort(v->begin(), v->end());
  const size_t n = v->size();
  st.median_us = n % 2 ? (*v)[n / 2] : 0.5 * ((*v)[n / 2 - 1] + (*v)[n / 2]);
  st.p99_us = (*v)[std::min(n - 1, static_cast<size_t>(std::ceil(0.99 * n)) - 1)];
  st.max_us = v->back();
  return st;
}

bool RunMetrics::AddSphere(const KinematicsWorkspace& kin, const Obstacle& ob) {
  // The sampled distances are at least the segments' bounding-sphere bounds: a sphere that can
  // lower neither minimum nor touch is skipped (same numbers, a fraction of the cost in a
  // scene of many spheres).
  bool may_count = false;
  for (int s = 0; s < model_.num_segments() && !may_count; ++s) {
    const double lb = SegmentDistanceBound(kin, s, ob.center) - ob.radius;
    const double surface_lb = lb - model_.segments[s].body_radius;
    may_count = lb < min_backbone_distance || surface_lb < min_clearance || surface_lb < 0;
  }
  if (!may_count) return false;
  const BodyDistance d = BodyObstacleDistance(model_, kin, ob);
  min_clearance = std::min(min_clearance, d.surface);
  min_backbone_distance = std::min(min_backbone_distance, d.backbone);
  return d.surface < 0;
}

bool RunMetrics::AddScene(const KinematicsWorkspace& kin, const GeometryScene& scene,
                          SceneQueryScratch* scratch) {
  // Only an obstacle that can lower a minimum or touch is asked for.
  bool contact = false;
  for (int s = 0; s < model_.num_segments(); ++s) {
    const double body = model_.segments[s].body_radius;
    const double cutoff = std::max({min_clearance, min_backbone_distance - body, 1e-12});
    GeometryHit hit;
    if (!NearestSceneHitCoherent(scene, SegmentArc(kin, s, body), cutoff, kCoherenceMargin, scratch,
                                 &scene_memo_[s], &hit)) {
      continue;
    }
    min_clearance = std::min(min_clearance, hit.distance);
    min_backbone_distance = std::min(min_backbone_distance, hit.distance + body);
    contact = contact || hit.distance < 0;
  }
  return contact;
}

bool RunMetrics::AddSceneTrue(const TrueBody& truth, const GeometryScene& scene,
                              SceneQueryScratch* scratch) {
  bool contact = false;
  for (int s = 0; s < model_.num_segments(); ++s) {
    const double body = model_.segments[s].body_radius;
    for (int k = 0; k <= kClearanceSamplesPerSegment; ++k) {
      const Vec3 p = truth.Point(s, static_cast<double>(k) / kClearanceSamplesPerSegment);
      const double cutoff = std::max({min_clearance, min_backbone_distance - body, 1e-12});
      const int n =
          scene.QueryPoint(p, body, cutoff, &scratch->geometry, scratch->hits, kMaxSceneHits);
      for (int h = 0; h < n; ++h) {
        const double d = scratch->hits[h].distance;
        min_clearance = std::min(min_clearance, d);
        min_backbone_distance = std::min(min_backbone_distance, d + body);
        contact = contact || d < 0;
      }
    }
  }
  return contact;
}

void RunMetrics::Add(const VecQ& q, const KinematicsWorkspace& kin, const Vec3& tip,
                     const Vec3& target, const Obstacle* obstacles, int num_obstacles, double dt,
                     double cycle_us, const TrueBody* truth, const GeometryScene* scene,
                     SceneQueryScratch* scratch) {
  ++cycles;
  bool contact = false;
  if (truth) {
    for (int b = 0; b < num_obstacles; ++b) {
      const BodyDistance d = BodyObstacleDistance(model_, *truth, obstacles[b]);
      min_clearance = std::min(min_clearance, d.surface);
      min_backbone_distance = std::min(min_backbone_distance, d.backbone);
      contact = contact || d.surface < 0;
    }
    if (scene && scratch) contact |= AddSceneTrue(*truth, *scene, scratch);
  } else {
    for (int b = 0; b < num_obstacles; ++b) contact |= AddSphere(kin, obstacles[b]);
    if (scene && scratch) contact |= AddScene(kin, *scene, scratch);
  }
  if (contact) ++collision_cycles;
  if (contact && !in_contact_) ++collisions;
  in_contact_ = contact;

  final_tip_error = ((truth ? truth->tip() : tip) - target).norm();
  max_tip_error = std::max(max_tip_error, final_tip_error);
  const double strain = MaxTendonStrain(model_, q);
  max_strain = std::max(max_strain, strain);
  if (strain >= 1 - 1e-9) ++limit_violations;

  if (history_ > 0) {
    base_travel += (q.head<3>() - prev_q_.head<3>()).norm();
    const VecQ v = (q - prev_q_) / dt;
    if (history_ > 1) {
      const VecQ a = (v - prev_v_) / dt;
      if (history_ > 2) {
        const int nt = 3 * model_.num_segments();
        const double j2 = ((a - prev_a_) / dt).tail(nt).squaredNorm();
        jerk_sq_ += j2;
        jerk_n_ += nt;
      }
      prev_a_ = a;
    }
    prev_v_ = v;
  }
  prev_q_ = q;
  history_ = std::min(history_ + 1, 3);
  cycle_us_.Add(cycle_us);
}

double RunMetrics::TendonJerkRms() const {
  return jerk_n_ > 0 ? std::sqrt(jerk_sq_ / jerk_n_) : 0.0;
}

}  // namespace tendril
