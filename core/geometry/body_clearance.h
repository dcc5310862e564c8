// The exact distance of the arm's whole body (every segment's tube) to one obstacle of a
// GeometryScene, as the GUI's obstacle list shows it (docs/ARCHITECTURE.md, Distances:
// coherence). The plain search bounds it by kClearanceFar; the coherent one by the last value
// plus how far the body and the obstacle can have moved since, so that a mesh around the arm
// is searched only near its wall.
#pragma once

#include <cstdint>
#include <limits>

#include "core/geometry/geometry_scene.h"
#include "core/model/robot_model.h"

namespace tendril {

// Farther than this the clearance is not searched: +infinity [m].
inline constexpr double kClearanceFar = 1.0;
// Above the bound on the new value, so that rounding never hides the nearest pair [m].
inline constexpr double kClearanceMargin = 1e-4;

// What one obstacle's last clearance search found, for the next one.
struct BodyClearanceMemo {
  std::uint64_t layout = 0;  // GeometryScene::layout() it holds for; 0: nothing known
  int num_segments = 0;
  double value = std::numeric_limits<double>::infinity();  // the clearance found [m]
  int nearest_segment = 0;                                 // the segment that had it
  GeometryHit nearest;                                     // the closest pair found
  ObstaclePlacement placement;                             // where the obstacle was
  Arc arcs[kMaxSegments];                                  // where the body was
  ArcMemo body[kMaxSegments];                              // the same as samples (MemoDisplacement)
};

// How a coherent search went: for the benchmarks and tests.
enum class ClearanceSearch {
  kReused,   // nothing moved: the memo's value
  kBounded,  // searched up to the bound
  kFull,     // searched up to kClearanceFar (no memo, a point set, or the bound found nothing)
};

// The signed surface distance of the body of `kin` to scene obstacle `id` (docs/ARCHITECTURE.md,
// Distances), within kArcTolerance of the exact minimum; +infinity beyond kClearanceFar. With
// `nearest`, also the closest pair (unchanged when beyond kClearanceFar).
double ExactBodyClearance(const RobotModel& robot, const KinematicsWorkspace& kin,
                          const GeometryScene& scene, int id, GeometryScratch* scratch,
                          GeometryHit* nearest = nullptr);

// The same value (within kArcTolerance of the exact minimum), searched only up to memo->value +
// the body's and the obstacle's displacement since + kClearanceMargin, the last nearest segment
// first; the memo's value (and pair) when neither moved. Renews *memo. With `nearest`, also the
// closest pair (unchanged when beyond kClearanceFar). No allocation.
double ExactBodyClearanceCoherent(const RobotModel& robot, const KinematicsWorkspace& kin,
                                  const GeometryScene& scene, int id, GeometryScratch* scratch,
                                  BodyClearanceMemo* memo, ClearanceSearch* how = nullptr,
                                  GeometryHit* nearest = nullptr);

}  // namespace tendril
