// What the planner is told about the arm's configuration (docs/USER_GUIDE.md, Homing and the
// backbone observer): by default the encoders' actuator state (the model), or an estimator's state
// (the backbone observer in core/estimate) that the Simulation asks every cycle. The interface
// lives here so that the loop does not depend on core/estimate (docs/ARCHITECTURE.md, Layers).
#pragma once

#include "core/base/types.h"
#include "core/loop/plant.h"
#include "core/model/kinematics.h"

namespace tendril {

// What an estimator reports of its last cycle (recordings, run summaries).
struct EstimateReport {
  Vec3 innovation = Vec3::Zero();  // the last tracker frame's tip position innovation, world [m]
  double disagreement = 0;         // the last frame's distance from the model's tip [m]
  double sigma = 0;                // sqrt of the mean variance of the estimated offsets [m]
};

class StateEstimator {
 public:
  virtual ~StateEstimator() = default;
  virtual const char* Name() const = 0;
  // Starts over at `reading` (after the plant started or switched, and at every re-arm); clears
  // a latched mismatch.
  virtual void Reset(const PlantReading& reading) = 0;
  // One cycle on the plant's reading; returns the actuator state the planner uses for its PSPs
  // and Jacobians. No allocation.
  virtual const VecQ& Update(const PlantReading& reading) = 0;
  // The state the last Update returned, and its kinematics.
  virtual const VecQ& estimate() const = 0;
  virtual const KinematicsWorkspace& kinematics() const = 0;
  // True once the measurements have disagreed with the model beyond tolerance for long enough
  // (latched until Reset); the Simulation then HOLDs with "model-mismatch" and this reason.
  virtual bool mismatch() const = 0;
  virtual const char* mismatch_reason() const = 0;
  virtual EstimateReport report() const = 0;
};

}  // namespace tendril
