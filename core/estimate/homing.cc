#include "core/estimate/homing.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/model/kinematics.h"

namespace tendril {
namespace {

constexpr int kMaxTendons = 3 * kMaxSegments;
using VecT = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxTendons, 1>;
using MatT = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxTendons,
                           kMaxTendons>;
constexpr int kMaxIterations = 60;

// The weighted least-squares problem: tip position and axis against the tracked pose, tendons
// against the prior.
struct FitProblem {
  const RobotModel& model;
  const VecQ& prior;
  const TipPose& tracked;
  double sigma_p, sigma_a, sigma_prior;
};

struct FitState {
  VecQ q;
  double cost = 0;
  double position_residual = 0;
  double axis_residual = 0;
  int iterations = 0;
};

double AxisAngle(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

// Cost, residuals and (optionally) the normal equations J^T J and J^T r at q.
double Evaluate(const FitProblem& pb, const VecQ& q, KinematicsWorkspace* ws, MatT* jtj, VecT* jtr,
                FitState* st) {
  const int n_seg = pb.model.num_segments();
  const int n = 3 * n_seg;
  UpdateKinematics(pb.model, q, ws);
  const Vec3 tip = ws->frame_o[n_seg];
  const Vec3 axis = ws->frame_R[n_seg].col(2);
  const Vec3 rp = (tip - pb.tracked.position) / pb.sigma_p;
  const Vec3 ra = (axis - pb.tracked.axis) / pb.sigma_a;
  double cost = rp.squaredNorm() + ra.squaredNorm();
  VecT rprior(n);
  for (int k = 0; k < n; ++k)
    rprior[k] = (q[kBaseDof + k] - pb.prior[kBaseDof + k]) / pb.sigma_prior;
  cost += rprior.squaredNorm();
  if (st) {
    st->position_residual = (tip - pb.tracked.position).norm();
    st->axis_residual = AxisAngle(axis, pb.tracked.axis);
  }
  if (!jtj) return cost;
  Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxTendons> J(6, n);
  for (int i = 0; i < n_seg; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Vec3& B = ws->B[i][j];
      J.col(3 * i + j).head<3>() = (ws->A[i][j] + B.cross(tip - ws->frame_o[i + 1])) / pb.sigma_p;
      J.col(3 * i + j).tail<3>() = B.cross(axis) / pb.sigma_a;
    }
  }
  Eigen::Matrix<double, 6, 1> r;
  r << rp, ra;
  *jtj = J.transpose() * J;
  jtj->diagonal().array() += 1.0 / (pb.sigma_prior * pb.sigma_prior);
  *jtr = J.transpose() * r + rprior / pb.sigma_prior;
  return cost;
}

// Keeps every tendon strictly inside its bounds (the model is defined there).
void ClampTendons(const RobotModel& model, VecQ* q) {
  for (int i = 0; i < model.num_segments(); ++i) {
    const SegmentSpec& s = model.segments[i];
    for (int j = 0; j < 3; ++j) {
      double& l = (*q)[TendonIndex(i, j)];
      l = std::clamp(l, 0.5 * s.MinLength(), 1.5 * s.MaxLength());
    }
  }
}

// Levenberg-Marquardt from `start`.
FitState Fit(const FitProblem& pb, const VecQ& start) {
  const int n = 3 * pb.model.num_segments();
  KinematicsWorkspace ws;
  MatT jtj(n, n);
  VecT jtr(n);
  FitState st;
  st.q = start;
  st.cost = Evaluate(pb, st.q, &ws, &jtj, &jtr, &st);
  double lambda = 1e-3;
  for (int it = 0; it < kMaxIterations; ++it) {
    st.iterations = it + 1;
    MatT a = jtj;
    a.diagonal() += lambda * jtj.diagonal();
    const VecT step = -a.ldlt().solve(jtr);
    VecQ trial = st.q;
    trial.segment(kBaseDof, n) += step;
    ClampTendons(pb.model, &trial);
    FitState ts;
    const double cost = Evaluate(pb, trial, &ws, nullptr, nullptr, &ts);
    if (std::isfinite(cost) && cost < st.cost) {
      const double gain = st.cost - cost;
      st.q = trial;
      st.cost = Evaluate(pb, st.q, &ws, &jtj, &jtr, &st);
      lambda = std::max(1e-9, lambda / 3);
      if (gain < 1e-12 * (1 + st.cost) || step.norm() < 1e-10) break;
    } else {
      lambda *= 4;
      if (lambda > 1e8) break;
    }
  }
  return st;
}

std::string Mm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f mm", 1e3 * m);
  return buf;
}

// The reason a fit is refused, or "" when it is accepted.
std::string RefusalReason(const RobotModel& model, const FitState& st) {
  const EstimationConfig& e = model.estimation;
  if (!st.q.allFinite()) return "the fit diverged";
  if (st.position_residual > e.homing_tolerance) {
    return "the model cannot reach the tracked tip: the best fit is " + Mm(st.position_residual) +
           " from it (tolerance " + Mm(e.homing_tolerance) + ")";
  }
  if (st.axis_residual > e.homing_axis_tolerance) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "the model cannot match the tracked tip axis: the best fit is %.1f deg off "
                  "(tolerance %.1f deg)",
                  st.axis_residual * 180 / M_PI, e.homing_axis_tolerance * 180 / M_PI);
    return buf;
  }
  for (int i = 0; i < model.num_segments(); ++i) {
    const SegmentSpec& s = model.segments[i];
    for (int j = 0; j < 3; ++j) {
      const double l = st.q[TendonIndex(i, j)];
      if (l < s.MinLength() || l > s.MaxLength()) {
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "the tracked pose needs tendon %d of segment %d at %.4f m, outside "
                      "[%.4f, %.4f] m",
                      j + 1, i + 1, l, s.MinLength(), s.MaxLength());
        return buf;
      }
    }
  }
  return "";
}

}  // namespace

VecQ SingleSegmentFromPose(const RobotModel& model, const VecQ& base_q, const TipPose& tracked,
                           double* position_residual) {
  const Mat3 R0 = BaseRotation(base_q[3], base_q[4], base_q[5]);
  const Vec3 p = R0.transpose() * (tracked.position - base_q.head<3>());
  const Vec3 t = (R0.transpose() * tracked.axis).normalized();
  // t = (cos phi sin theta, sin phi sin theta, cos theta).
  const double theta = std::atan2(std::hypot(t.x(), t.y()), t.z());
  const double phi = std::atan2(t.y(), t.x());
  // p = s g(theta, phi), g = (cos phi theta f2, sin phi theta f2, f1): least squares for s.
  Vec3 unit_arc, tangent;
  ArcPointTangent(theta, 0, 1, &unit_arc, &tangent);
  const Vec3 g(std::cos(phi) * unit_arc.x(), std::sin(phi) * unit_arc.x(), unit_arc.z());
  const double s = std::max(1e-6, p.dot(g) / g.squaredNorm());
  if (position_residual) *position_residual = (p - s * g).norm();
  const SegmentSpec& spec = model.segments[0];
  const SegmentShape shape{s, theta / s * std::cos(phi), theta / s * std::sin(phi)};
  VecQ q = base_q;
  q.segment<3>(TendonIndex(0, 0)) = TendonsFromShape(spec, shape);
  return q;
}

HomingResult HomeFromTracker(const RobotModel& model, const VecQ& prior_q, const TipPose& tracked) {
  HomingResult res;
  res.q = prior_q;
  if (prior_q.size() != model.dof() || !prior_q.allFinite() || !tracked.position.allFinite() ||
      !tracked.axis.allFinite() || tracked.axis.norm() < 0.5) {
    res.reason = "homing needs a finite prior state and a tracked tip with a unit axis";
    return res;
  }
  TipPose pose = tracked;
  pose.axis.normalize();
  res.prior_tip_error = (TipPosition(model, prior_q) - pose.position).norm();
  const EstimationConfig& e = model.estimation;
  // One segment is fixed by the pose: the prior only regularises noise.
  const double sigma_prior = model.num_segments() == 1 ? 1.0 : e.homing_prior_sigma;
  const FitProblem pb{model, prior_q, pose, e.tracker_sigma, e.axis_sigma, sigma_prior};

  VecQ straight = model.NeutralQ();
  straight.head<kBaseDof>() = prior_q.head<kBaseDof>();
  FitState best;
  best.cost = INFINITY;
  auto consider = [&](const VecQ& start) {
    const FitState st = Fit(pb, start);
    // Prefer fits that reach the tracked tip; among those the lowest cost.
    const bool reach = st.position_residual <= e.homing_tolerance;
    const bool best_reach = best.position_residual <= e.homing_tolerance && best.cost < INFINITY;
    if ((reach && !best_reach) || (reach == best_reach && st.cost < best.cost)) best = st;
  };
  if (model.num_segments() == 1) consider(SingleSegmentFromPose(model, prior_q, pose));
  consider(prior_q);
  consider(straight);

  res.q = best.q;
  res.position_residual = best.position_residual;
  res.axis_residual = best.axis_residual;
  res.iterations = best.iterations;
  res.max_tendon_change =
      (best.q.tail(model.dof() - kBaseDof) - prior_q.tail(model.dof() - kBaseDof))
          .cwiseAbs()
          .maxCoeff();
  res.reason = RefusalReason(model, best);
  res.ok = res.reason.empty();
  if (!res.ok) res.reason = "homing refused: " + res.reason;
  return res;
}

}  // namespace tendril
