// The backbone observer as the Simulation's StateEstimator (sim.estimate: observer;
// docs/USER_GUIDE.md, Homing and the backbone observer): every cycle the encoders' state and, when
// the plant delivered one, the tracker frame with its timestamp go to BackboneObserver::Update; the
// planner plans on its estimate. Also keeps the run's innovation and covariance statistics for the
// run summary. No allocation per cycle.
#pragma once

#include <memory>

#include "core/estimate/backbone_observer.h"
#include "core/loop/state_estimator.h"
#include "core/world/scenario.h"

namespace tendril {

// Innovation and covariance over a run (frames used since construction, across resets).
struct ObserverStats {
  long long frames = 0;
  double max_innovation = 0;    // largest |tip position innovation| [m]
  double sum_innovation2 = 0;   // sum of |innovation|^2 [m^2]
  double max_disagreement = 0;  // largest distance of a tracked tip from the model's tip [m]
  double last_sigma = 0;        // sqrt of the mean offset variance at the last cycle [m]
  double max_sigma = 0;         // the same, largest over the run [m]
  double max_nis = 0;
  int resets = 0;
  double InnovationRms() const;
};

class ObserverEstimator : public StateEstimator {
 public:
  // `model` must outlive the estimator.
  explicit ObserverEstimator(const RobotModel& model);

  const char* Name() const override { return "observer"; }
  void Reset(const PlantReading& reading) override;
  const VecQ& Update(const PlantReading& reading) override;
  const VecQ& estimate() const override { return observer_->estimate(); }
  const KinematicsWorkspace& kinematics() const override { return observer_->kinematics(); }
  EstimateReport report() const override;
  bool mismatch() const override { return observer_->mismatch(); }
  const char* mismatch_reason() const override { return observer_->mismatch_reason(); }

  const BackboneObserver& observer() const { return *observer_; }
  const ObserverStats& stats() const { return stats_; }

 private:
  std::unique_ptr<BackboneObserver> observer_;  // large: on the heap
  ObserverStats stats_;
};

// How far a kinematic belief (the planner's: the model's or the observer's) is from a plant's
// true body: the tip and the worst of three points per segment (xi = 1/3, 2/3, 1: the PSPs) [m].
struct BeliefError {
  double tip = 0;
  double backbone = 0;
};
BeliefError BeliefErrorAgainst(const RobotModel& model, const KinematicsWorkspace& belief,
                               const TrueBody& truth);

// The estimator `mode` asks for: null for kModel (the planner plans on the encoders).
std::unique_ptr<StateEstimator> MakeStateEstimator(EstimateMode mode, const RobotModel& model);

}  // namespace tendril
