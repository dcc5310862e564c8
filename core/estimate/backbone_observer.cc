#include "core/estimate/backbone_observer.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tendril {
namespace {

constexpr int kModelSteps = 4;  // integration steps per segment of the model's sag
constexpr int kMaxRows = 5;     // tip position (3) + axis (2)
using MatHT = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                            BackboneObserver::kMaxTendons, kMaxRows>;
using MatH = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxRows,
                           BackboneObserver::kMaxTendons>;
using MatS =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxRows, kMaxRows>;
using VecR = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxRows, 1>;

// Two unit vectors normal to unit t.
void NormalBasis(const Vec3& t, Vec3* e1, Vec3* e2) {
  const Vec3 helper = std::abs(t.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  *e1 = t.cross(helper).normalized();
  *e2 = t.cross(*e1);
}

}  // namespace

bool FrameFromReading(const PlantReading& r, TrackerFrame* f) {
  if (!r.tip_measured) return false;
  f->time_s = r.tip_time_s >= 0 ? r.tip_time_s : r.time_s;
  f->position = r.tip;
  f->has_axis = r.tip_axis_measured;
  f->axis = r.tip_axis;
  return true;
}

BackboneObserver::BackboneObserver(const RobotModel& model)
    : model_(model), n_(3 * model.num_segments()) {
  Reset(0, model.NeutralQ());
}

void BackboneObserver::ModelMean(const VecQ& motor_q, VecQ* q) {
  if (model_.plant_model.Ideal()) {
    *q = motor_q;
    return;
  }
  ModelEquivalentTendons(model_, motor_q, kModelSteps, &model_body_, &model_kin_, q);
}

void BackboneObserver::Reset(double time_s, const VecQ& motor_q, const VecQ* effective_q) {
  const double s0 = model_.estimation.offset_sigma;
  delta_.setZero(n_);
  play_ = motor_q;
  ModelMean(play_, &mean_);
  if (effective_q) delta_ = (*effective_q - mean_).tail(n_);
  P_.setZero(n_, n_);
  P_.diagonal().setConstant(s0 * s0);
  hist_count_ = 0;
  time_ = time_s;
  hist_time_[0] = time_s;
  hist_q_[0] = play_;
  hist_count_ = 1;
  last_frame_time_ = -1e300;
  disagree_since_ = -1;
  innovation_p_.setZero();
  innovation_a_.setZero();
  nis_ = 0;
  disagreement_ = 0;
  mismatch_ = false;
  mismatch_reason_[0] = '\0';
  frames_used_ = frames_rejected_ = 0;
  ClampOffsets();
  estimate_ = mean_;
  estimate_.tail(n_) += delta_;
  UpdateKinematics(model_, estimate_, &kin_);
}

bool BackboneObserver::MotorAt(double t, VecQ* q) const {
  const long long newest = hist_count_ - 1;
  const long long oldest = std::max(0LL, hist_count_ - kHistory);
  if (t >= hist_time_[newest % kHistory]) {
    *q = hist_q_[newest % kHistory];
    return true;
  }
  for (long long k = newest - 1; k >= oldest; --k) {
    const double tk = hist_time_[k % kHistory];
    if (tk <= t) {
      const double t1 = hist_time_[(k + 1) % kHistory];
      const double a = t1 > tk ? (t - tk) / (t1 - tk) : 1.0;
      *q = (1 - a) * hist_q_[k % kHistory] + a * hist_q_[(k + 1) % kHistory];
      return true;
    }
  }
  return false;
}

void BackboneObserver::Predict(const VecQ& motor_q, double dt) {
  const EstimationConfig& e = model_.estimation;
  const VecQ& prev = hist_q_[(hist_count_ - 1) % kHistory];
  const double cap = e.max_offset * e.max_offset;
  for (int k = 0; k < n_; ++k) {
    const double travel = std::abs(motor_q[kBaseDof + k] - prev[kBaseDof + k]);
    double& p = P_(k, k);
    p = std::min(cap, p + e.offset_walk * e.offset_walk * dt + e.offset_per_motion * travel);
  }
}

void BackboneObserver::Correct(const TrackerFrame& frame, const VecQ& motor_at_frame) {
  const EstimationConfig& e = model_.estimation;
  const int n_seg = model_.num_segments();
  VecQ q;
  ModelMean(motor_at_frame, &q);
  UpdateKinematics(model_, q, &frame_kin_);
  disagreement_ = (frame.position - frame_kin_.frame_o[n_seg]).norm();
  q.tail(n_) += delta_;
  UpdateKinematics(model_, q, &frame_kin_);
  const Vec3 tip = frame_kin_.frame_o[n_seg];
  const Vec3 axis = frame_kin_.frame_R[n_seg].col(2);
  const int m = frame.has_axis ? 5 : 3;
  Vec3 e1, e2;
  NormalBasis(axis, &e1, &e2);

  VecR r(m);
  MatH H(m, n_);
  r.head<3>() = frame.position - tip;
  for (int i = 0; i < n_seg; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Vec3& B = frame_kin_.B[i][j];
      H.col(3 * i + j).head<3>() = frame_kin_.A[i][j] + B.cross(tip - frame_kin_.frame_o[i + 1]);
      if (m == 5) {
        const Vec3 dt = B.cross(axis);
        H(3, 3 * i + j) = e1.dot(dt);
        H(4, 3 * i + j) = e2.dot(dt);
      }
    }
  }
  if (m == 5) {
    const Vec3 a = frame.axis.normalized();
    r[3] = e1.dot(a);
    r[4] = e2.dot(a);
  }
  MatS S(m, m);
  const MatHT PHt = P_ * H.transpose();
  S.noalias() = H * PHt;
  for (int k = 0; k < m; ++k) {
    S(k, k) += k < 3 ? e.tracker_sigma * e.tracker_sigma : e.axis_sigma * e.axis_sigma;
  }
  const Eigen::LDLT<MatS> ldlt(S);
  const VecR Sinv_r = ldlt.solve(r);
  nis_ = r.dot(Sinv_r);
  innovation_p_ = r.head<3>();
  innovation_a_ = m == 5 ? Eigen::Vector2d(r[3], r[4]) : Eigen::Vector2d::Zero();
  // K = P H^T S^-1; delta += K r; P -= K S K^T = P H^T S^-1 H P.
  delta_.noalias() += PHt * Sinv_r;
  const MatH SinvHP = ldlt.solve(PHt.transpose());
  P_.noalias() -= PHt * SinvHP;
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  ClampOffsets();
  ++frames_used_;
}

void BackboneObserver::ClampOffsets() {
  const double b = model_.estimation.max_offset;
  for (int k = 0; k < n_; ++k) delta_[k] = std::clamp(delta_[k], -b, b);
}

void BackboneObserver::TrackMismatch(const TrackerFrame& frame) {
  const EstimationConfig& e = model_.estimation;
  const double off = std::max(innovation_p_.norm(), disagreement_);
  if (off <= e.mismatch_tolerance) {
    disagree_since_ = -1;
    return;
  }
  if (disagree_since_ < 0) disagree_since_ = frame.time_s;
  if (!mismatch_ && frame.time_s - disagree_since_ >= e.mismatch_time) {
    mismatch_ = true;
    std::snprintf(mismatch_reason_.data(), mismatch_reason_.size(),
                  "model mismatch: tracked tip %.1f mm from the model's tip for %.2f s "
                  "(tolerance %.1f mm)",
                  1e3 * off, frame.time_s - disagree_since_, 1e3 * e.mismatch_tolerance);
  }
}

void BackboneObserver::Update(double time_s, const VecQ& motor_q, const TrackerFrame* frame) {
  const double dt = std::max(0.0, time_s - time_);
  // The plant model's friction play on the encoder stream (it has memory, so it runs here).
  const double b = model_.plant_model.backlash;
  play_.head<kBaseDof>() = motor_q.head<kBaseDof>();
  for (int k = kBaseDof; k < kBaseDof + n_; ++k) {
    play_[k] = std::clamp(play_[k], motor_q[k] - b, motor_q[k] + b);
  }
  Predict(play_, dt);
  time_ = time_s;
  hist_time_[hist_count_ % kHistory] = time_s;
  hist_q_[hist_count_ % kHistory] = play_;
  ++hist_count_;

  if (frame && frame->time_s > last_frame_time_ && frame->position.allFinite()) {
    last_frame_time_ = frame->time_s;
    VecQ at_frame;
    if (MotorAt(frame->time_s, &at_frame)) {
      Correct(*frame, at_frame);
      TrackMismatch(*frame);
    } else {
      ++frames_rejected_;
    }
  }
  ModelMean(play_, &mean_);
  estimate_ = mean_;
  estimate_.tail(n_) += delta_;
  UpdateKinematics(model_, estimate_, &kin_);
}

}  // namespace tendril
