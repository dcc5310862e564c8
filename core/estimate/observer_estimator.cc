#include "core/estimate/observer_estimator.h"

#include <algorithm>
#include <cmath>

namespace tendril {

double ObserverStats::InnovationRms() const {
  return frames > 0 ? std::sqrt(sum_innovation2 / static_cast<double>(frames)) : 0.0;
}

ObserverEstimator::ObserverEstimator(const RobotModel& model)
    : observer_(std::make_unique<BackboneObserver>(model)) {}

void ObserverEstimator::Reset(const PlantReading& reading) {
  observer_->Reset(reading.time_s, reading.q);
  ++stats_.resets;
}

const VecQ& ObserverEstimator::Update(const PlantReading& reading) {
  TrackerFrame frame;
  const bool has_frame = FrameFromReading(reading, &frame);
  const long long used = observer_->frames_used();
  observer_->Update(reading.time_s, reading.q, has_frame ? &frame : nullptr);
  if (observer_->frames_used() != used) {
    const double e = observer_->position_innovation().norm();
    ++stats_.frames;
    stats_.max_innovation = std::max(stats_.max_innovation, e);
    stats_.sum_innovation2 += e * e;
    stats_.max_disagreement = std::max(stats_.max_disagreement, observer_->model_disagreement());
    stats_.max_nis = std::max(stats_.max_nis, observer_->nis());
  }
  const auto& P = observer_->covariance();
  stats_.last_sigma = P.rows() > 0 ? std::sqrt(P.diagonal().mean()) : 0.0;
  stats_.max_sigma = std::max(stats_.max_sigma, stats_.last_sigma);
  return observer_->estimate();
}

BeliefError BeliefErrorAgainst(const RobotModel& model, const KinematicsWorkspace& belief,
                               const TrueBody& truth) {
  BeliefError e;
  for (int s = 0; s < model.num_segments(); ++s) {
    for (int k = 1; k <= 3; ++k) {
      const double xi = k / 3.0;
      const double d = (PointPosition(belief, s, xi) - truth.Point(s, xi)).norm();
      e.backbone = std::max(e.backbone, d);
    }
  }
  e.tip = (PointPosition(belief, model.num_segments() - 1, 1.0) - truth.tip()).norm();
  return e;
}

EstimateReport ObserverEstimator::report() const {
  EstimateReport r;
  r.innovation = observer_->position_innovation();
  r.disagreement = observer_->model_disagreement();
  r.sigma = stats_.last_sigma;
  return r;
}

std::unique_ptr<StateEstimator> MakeStateEstimator(EstimateMode mode, const RobotModel& model) {
  if (mode == EstimateMode::kModel) return nullptr;
  return std::make_unique<ObserverEstimator>(model);
}

}  // namespace tendril
