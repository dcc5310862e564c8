#include "core/geometry/body_clearance.h"

#include <algorithm>
#include <cmath>

namespace tendril {
namespace {

bool SameArc(const Arc& a, const Arc& b) {
  return a.origin == b.origin && a.axis == b.axis && a.bend == b.bend && a.kappa == b.kappa &&
         a.length == b.length && a.radius == b.radius;
}

bool SamePlacement(const ObstaclePlacement& a, const ObstaclePlacement& b) {
  return a.a == b.a && a.b == b.b && a.radius == b.radius && a.pose.matrix() == b.pose.matrix();
}

// The nearest of the segments' distances below `cutoff`, segment `first` first (its value then
// prunes the others), and its pair in *nearest; false when none is below it.
bool NearestBelow(const Arc* arcs, int num_segments, int first, const GeometryScene& scene, int id,
                  double cutoff, GeometryScratch* scratch, double* value, int* segment,
                  GeometryHit* nearest) {
  double best = cutoff;
  bool found = false;
  for (int k = 0; k < num_segments; ++k) {
    const int seg = (first + k) % num_segments;
    GeometryHit hit;
    if (scene.ArcObstacleDistance(arcs[seg], id, best, scratch, &hit)) {
      best = hit.distance;
      *segment = seg;
      *nearest = hit;
      found = true;
    }
  }
  if (found) *value = best;
  return found;
}

void BodyArcs(const RobotModel& robot, const KinematicsWorkspace& kin, Arc* arcs) {
  for (int seg = 0; seg < robot.num_segments(); ++seg) {
    arcs[seg] = SegmentArc(kin, seg, robot.segments[seg].body_radius);
  }
}

}  // namespace

double ExactBodyClearance(const RobotModel& robot, const KinematicsWorkspace& kin,
                          const GeometryScene& scene, int id, GeometryScratch* scratch,
                          GeometryHit* nearest) {
  Arc arcs[kMaxSegments];
  BodyArcs(robot, kin, arcs);
  double value = std::numeric_limits<double>::infinity();
  int segment = 0;
  GeometryHit hit;
  if (NearestBelow(arcs, robot.num_segments(), 0, scene, id, kClearanceFar, scratch, &value,
                   &segment, &hit) &&
      nearest) {
    *nearest = hit;
  }
  return value;
}

double ExactBodyClearanceCoherent(const RobotModel& robot, const KinematicsWorkspace& kin,
                                  const GeometryScene& scene, int id, GeometryScratch* scratch,
                                  BodyClearanceMemo* memo, ClearanceSearch* how,
                                  GeometryHit* nearest) {
  const int n = robot.num_segments();
  Arc arcs[kMaxSegments];
  BodyArcs(robot, kin, arcs);
  const ObstaclePlacement placement = scene.Placement(id);
  const bool known = memo->layout == scene.layout() && memo->layout != 0 &&
                     memo->num_segments == n && memo->value < kClearanceFar;
  ClearanceSearch search = ClearanceSearch::kFull;
  double value = std::numeric_limits<double>::infinity();
  int segment = 0;
  GeometryHit hit;
  if (known) {
    // The new distance is at most the old one plus how far any point of the body and of the
    // obstacle can have moved (both are 1-Lipschitz in the points): a pair within that exists.
    // A point set's points change without a placement: it is always searched.
    const double obstacle = scene.Displacement(id, memo->placement);
    bool moved = !std::isfinite(obstacle) || !SamePlacement(placement, memo->placement);
    double body = 0;
    for (int seg = 0; seg < n; ++seg) {
      if (SameArc(arcs[seg], memo->arcs[seg])) continue;
      moved = true;
      body = std::max(body, MemoDisplacement(memo->body[seg], arcs[seg]));
    }
    if (!moved) {
      search = ClearanceSearch::kReused;
      value = memo->value;
      segment = memo->nearest_segment;
      hit = memo->nearest;
    } else {
      const double cutoff = memo->value + body + obstacle + kClearanceMargin;
      if (cutoff < kClearanceFar && NearestBelow(arcs, n, memo->nearest_segment, scene, id, cutoff,
                                                 scratch, &value, &segment, &hit)) {
        search = ClearanceSearch::kBounded;
      }
    }
  }
  if (search == ClearanceSearch::kFull) {
    NearestBelow(arcs, n, known ? memo->nearest_segment : 0, scene, id, kClearanceFar, scratch,
                 &value, &segment, &hit);
  }
  if (search != ClearanceSearch::kReused) {
    memo->layout = scene.layout();
    memo->num_segments = n;
    memo->value = value;
    memo->nearest_segment = segment;
    memo->nearest = hit;
    memo->placement = placement;
    for (int seg = 0; seg < n; ++seg) {
      memo->arcs[seg] = arcs[seg];
      scene.Remember(arcs[seg], 0, std::numeric_limits<double>::infinity(), &memo->body[seg]);
    }
  }
  if (how) *how = search;
  if (nearest && value < kClearanceFar) *nearest = hit;
  return value;
}

}  // namespace tendril
