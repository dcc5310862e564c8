#include "core/calibrate/calibration_fit.h"

#include <ceres/ceres.h>

#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "core/calibrate/calibration_cost.h"
#include "core/calibrate/calibration_model.h"

namespace tendril {
namespace {

struct PriorCost {
  double start, inv_sigma;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = (p[0] - start) * inv_sigma;
    return true;
  }
};

// The rigid registration (tracker -> world) that best maps the measured tips onto the start
// model's world tips (Kabsch), written into `params`' registration entries; kept only when it
// fits better than the start file's.
void RegisterRigidly(const RobotModel& robot, const CalibrationData& data,
                     CalibrationParams* params, double start_rmse) {
  CalibrationParams world = *params;
  for (int a = 0; a < 3; ++a)
    world.values()[world.rotation(a)] = world.values()[world.translation(a)] = 0;
  std::vector<Vec3> w, m;
  for (const CalibrationRow& row : data.rows) {
    Vec3 tip;
    if (!PredictTrackerTip(world, world.values(), row.pulls, robot.base_pose, &tip)) continue;
    w.push_back(tip);
    m.push_back(row.tip);
  }
  if (w.size() < 3) return;
  Vec3 wc = Vec3::Zero(), mc = Vec3::Zero();
  for (size_t i = 0; i < w.size(); ++i) {
    wc += w[i];
    mc += m[i];
  }
  wc /= static_cast<double>(w.size());
  mc /= static_cast<double>(w.size());
  Mat3 H = Mat3::Zero();
  for (size_t i = 0; i < w.size(); ++i) H += (m[i] - mc) * (w[i] - wc).transpose();
  const Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  const Mat3 R = svd.matrixV() * D * svd.matrixU().transpose();
  const Vec3 t = wc - R * mc;
  CalibrationParams trial = *params;
  const Eigen::AngleAxisd aa(R);
  const Vec3 rv = aa.angle() * aa.axis();
  for (int a = 0; a < 3; ++a) {
    trial.values()[trial.rotation(a)] = rv[a];
    trial.values()[trial.translation(a)] = t[a];
  }
  if (EvaluateResiduals(trial, robot, data).rmse < start_rmse) *params = trial;
}

// The order in which parameters claim what the data can tell: registration and marker, then
// zero offsets, angles, distances, slack, and segment lengths last.
int Priority(ParamKind k) {
  switch (k) {
    case ParamKind::kRotation:
    case ParamKind::kTranslation:
      return 0;
    case ParamKind::kMarker:
      return 1;
    case ParamKind::kOffset:
      return 2;
    case ParamKind::kAngle:
      return 3;
    case ParamKind::kDistance:
      return 4;
    case ParamKind::kSlack:
      return 5;
    case ParamKind::kLength:
      return 6;
  }
  return 7;
}

// The data residuals' Jacobian [sigma per SI unit] over every parameter at their current values,
// the data alone (no priors, no robust loss).
Eigen::MatrixXd DataJacobian(ceres::Problem* problem,
                             const std::vector<ceres::ResidualBlockId>& data_blocks,
                             const std::vector<double*>& blocks) {
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = blocks;
  eo.residual_blocks = data_blocks;
  eo.apply_loss_function = false;
  ceres::CRSMatrix crs;
  double cost = 0;
  problem->Evaluate(eo, &cost, nullptr, nullptr, &crs);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) J(r, crs.cols[k]) = crs.values[k];
  }
  return J;
}

// Standard deviations of the free parameters from the data alone: s2 (J^T J)^-1 over the free
// columns, by SVD; a parameter in a direction the data does not see at all gets +inf.
std::vector<double> DataStddev(const Eigen::MatrixXd& J, const std::vector<bool>& held, double s2) {
  std::vector<int> cols;
  for (int i = 0; i < static_cast<int>(held.size()); ++i) {
    if (!held[i]) cols.push_back(i);
  }
  std::vector<double> sd(held.size(), std::nan(""));
  if (cols.empty()) return sd;
  Eigen::MatrixXd Jf(J.rows(), static_cast<Eigen::Index>(cols.size()));
  for (size_t c = 0; c < cols.size(); ++c) Jf.col(static_cast<Eigen::Index>(c)) = J.col(cols[c]);
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(Jf, Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = svd.singularValues();
  const Eigen::MatrixXd& V = svd.matrixV();
  const double cut = 1e-12 * (sv.size() > 0 ? sv[0] : 0.0);
  for (size_t c = 0; c < cols.size(); ++c) {
    double var = 0;
    bool blind = false;
    for (Eigen::Index k = 0; k < sv.size(); ++k) {
      const double v = V(static_cast<Eigen::Index>(c), k);
      if (sv[k] > cut) {
        var += v * v / (sv[k] * sv[k]);
      } else if (std::abs(v) > 1e-9) {
        blind = true;
      }
    }
    sd[cols[c]] = blind ? std::numeric_limits<double>::infinity() : std::sqrt(var * s2);
  }
  return sd;
}

// Parameters the data cannot identify at the start: a Jacobian column with no effect, or one in
// the span (within `tol`, columns normalised) of those claimed before it (Gram-Schmidt in
// Priority order).
std::vector<HeldParam> Unidentifiable(ceres::Problem* problem,
                                      const std::vector<ceres::ResidualBlockId>& data_blocks,
                                      const std::vector<double*>& blocks,
                                      const CalibrationParams& params, double tol,
                                      const std::vector<bool>& held_already) {
  const Eigen::MatrixXd J = DataJacobian(problem, data_blocks, blocks);
  std::vector<int> order(params.size());
  for (int i = 0; i < params.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return Priority(params.info()[a].kind) < Priority(params.info()[b].kind);
  });
  std::vector<Eigen::VectorXd> basis;
  std::vector<HeldParam> held;
  for (int i : order) {
    if (held_already[i]) continue;
    Eigen::VectorXd v = J.col(i);
    const double norm = v.norm();
    if (!(norm > 1e-12)) {
      held.push_back({i, "no effect on the tip in this data"});
      continue;
    }
    v /= norm;
    for (int pass = 0; pass < 2; ++pass) {
      for (const Eigen::VectorXd& b : basis) v -= b.dot(v) * b;
    }
    if (v.norm() < tol) {
      held.push_back({i, "not separable from the parameters fitted before it in this data"});
      continue;
    }
    basis.push_back(v / v.norm());
  }
  return held;
}

}  // namespace

ResidualStats EvaluateResiduals(const CalibrationParams& params, const RobotModel& robot,
                                const CalibrationData& data) {
  ResidualStats s;
  std::map<std::string, std::pair<double, size_t>> by_label;
  Vec3 mean = Vec3::Zero();
  std::vector<double> norms;
  double sum2 = 0, axis_sum2 = 0;
  for (const CalibrationRow& row : data.rows) {
    Vec3 tip = Vec3::Constant(std::nan("")), axis = tip;
    PredictTrackerTip(params, params.values(), row.pulls, robot.base_pose, &tip, &axis);
    s.axis_residual.push_back(row.has_axis ? Vec3(row.axis - axis) : Vec3::Zero());
    if (row.has_axis) {
      const double angle = std::atan2(axis.cross(row.axis).norm(), axis.dot(row.axis));
      ++s.axis_rows;
      axis_sum2 += angle * angle;
      s.axis_max = std::max(s.axis_max, angle);
    }
    const Vec3 r = row.tip - tip;
    s.predicted.push_back(tip);
    s.residual.push_back(r);
    mean += r;
    norms.push_back(r.norm());
    sum2 += r.squaredNorm();
    auto& l = by_label[row.label];
    l.first += r.squaredNorm();
    ++l.second;
  }
  s.rows = data.rows.size();
  if (s.rows == 0) return s;
  const double n = static_cast<double>(s.rows);
  mean /= n;
  s.rmse = std::sqrt(sum2 / n);
  if (s.axis_rows > 0) s.axis_rmse = std::sqrt(axis_sum2 / static_cast<double>(s.axis_rows));
  double centred = 0;
  for (const Vec3& r : s.residual) centred += (r - mean).squaredNorm();
  s.rmse_mean_removed = std::sqrt(centred / n);
  std::sort(norms.begin(), norms.end());
  auto pct = [&](double f) { return norms[static_cast<size_t>(std::round(f * (n - 1)))]; };
  s.p50 = pct(0.5);
  s.p95 = pct(0.95);
  s.max = norms.back();
  for (const auto& [label, v] : by_label) {
    s.worst.push_back({label, v.second, std::sqrt(v.first / static_cast<double>(v.second))});
  }
  std::sort(s.worst.begin(), s.worst.end(),
            [](const auto& a, const auto& b) { return a.rmse > b.rmse; });
  if (s.worst.size() > 5) s.worst.resize(5);
  return s;
}

CalibrationResult FitCalibration(const RobotModel& start, const CalibrationData& data,
                                 const CalibrationOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  CalibrationResult res(start);
  res.train_start = EvaluateResiduals(res.start, start, data);
  CalibrationParams& p = res.fitted;
  RegisterRigidly(start, data, &p, res.train_start.rmse);

  ceres::Problem::Options po;
  ceres::Problem problem(po);
  std::vector<double*> blocks;
  for (int i = 0; i < p.size(); ++i) {
    blocks.push_back(&p.values()[i]);
    problem.AddParameterBlock(blocks.back(), 1);
  }
  std::vector<ceres::ResidualBlockId> data_blocks;
  const double per_m = 1e3 / options.tip_sigma_mm;
  const double per_rad = 180 / (M_PI * options.axis_sigma_deg);
  // The Huber loss's corner, from mm into the residuals' standard deviations.
  const double huber = options.huber_mm / options.tip_sigma_mm;
  size_t axis_rows = 0;
  for (const CalibrationRow& row : data.rows) {
    ceres::CostFunction* cost = MakeRowCost(&p, &row, start.base_pose, per_m, per_rad);
    data_blocks.push_back(problem.AddResidualBlock(cost, new ceres::HuberLoss(huber), blocks));
    axis_rows += row.has_axis;
  }
  std::vector<bool> held(p.size(), false);
  // The gauge: turning every tendon about the backbone is turning the arm in the registration,
  // so tendon 1's angle in segment 1 defines the base frame's x-axis.
  res.held.push_back({p.angle(0, 0), "defines the base frame's x-axis (the registration turns)"});
  held[p.angle(0, 0)] = true;
  // Segment lengths: outside the slack bands a longer segment and a larger mean zero offset of
  // its tendons give the same tips, and the last one's length moves the tip like the marker
  // offset (they differ only at third order in its bend), so no tip data separates them well:
  // the drawing's lengths are kept (docs/CALIBRATION.md, Parameters).
  for (int k = 0; k < p.num_segments(); ++k) {
    res.held.push_back({p.length(k), k + 1 == p.num_segments()
                                         ? "confounded with the mean zero offset of its tendons "
                                           "and with the tip marker offset"
                                         : "confounded with the mean zero offset of its tendons"});
    held[p.length(k)] = true;
  }
  if (!options.fit_slack) {
    for (int t = 0; t < 3 * p.num_segments(); ++t) {
      res.held.push_back({p.slack(t), "slack held (--no-slack)"});
      held[p.slack(t)] = true;
    }
  }
  for (const HeldParam& h :
       Unidentifiable(&problem, data_blocks, blocks, p, options.identifiability, held)) {
    res.held.push_back(h);
    held[h.index] = true;
  }
  for (int i = 0; i < p.size(); ++i) {
    const ParamInfo& info = p.info()[i];
    if (held[i]) {
      problem.SetParameterBlockConstant(blocks[i]);
      continue;
    }
    problem.SetParameterLowerBound(blocks[i], 0, info.lower);
    problem.SetParameterUpperBound(blocks[i], 0, info.upper);
    p.values()[i] = std::clamp(p.values()[i], info.lower, info.upper);
    if (options.prior_weight > 0) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorCost, 1, 1>(new PriorCost{
                                   res.start.values()[i], options.prior_weight / info.prior_sigma}),
                               nullptr, blocks[i]);
    }
  }

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.num_threads = 1;
  // A relative decrease of the cost below 1e-6 per iteration: on data the model does not
  // explain to the noise the last tens of iterations gain nothing in the figures (measured on
  // the excitation plan's recording, docs/CALIBRATION.md); the parameter tolerance stays tight
  // for data it explains.
  so.function_tolerance = 1e-6;
  so.parameter_tolerance = 1e-10;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  res.iterations = static_cast<int>(summary.iterations.size());
  res.converged = summary.termination_type == ceres::CONVERGENCE;
  res.solver_report = summary.BriefReport();

  // Standard deviations: the data's covariance of the free parameters (the priors only keep
  // what the data does not see from wandering; they are no evidence), scaled by the residuals'
  // variance. A parameter is identified when three of them are within the target.
  res.train = EvaluateResiduals(p, start, data);
  // The data's degrees of freedom (a unit vector's residual has two, across itself).
  const int free = static_cast<int>(std::count(held.begin(), held.end(), false));
  const double dof =
      3.0 * static_cast<double>(data.rows.size()) + 2.0 * static_cast<double>(axis_rows) - free;
  res.stddev.assign(p.size(), std::nan(""));
  res.identified.assign(p.size(), false);
  res.identified_length = options.identified_length;
  res.identified_angle = options.identified_angle;
  res.tip_sigma_mm = options.tip_sigma_mm;
  res.axis_sigma_deg = options.axis_sigma_deg;
  if (dof > 0) {
    // The squared residuals in the tracker's standard deviations.
    double sum2 = 0;
    for (size_t k = 0; k < data.rows.size(); ++k) {
      sum2 += res.train.residual[k].squaredNorm() * per_m * per_m +
              res.train.axis_residual[k].squaredNorm() * per_rad * per_rad;
    }
    const double s2 = sum2 / dof;
    res.residual_spread = std::sqrt(s2);
    res.stddev = DataStddev(DataJacobian(&problem, data_blocks, blocks), held, s2);
    for (int i = 0; i < p.size(); ++i) {
      const double target =
          p.info()[i].angular() ? options.identified_angle : options.identified_length;
      res.identified[i] = !held[i] && 3 * res.stddev[i] <= target;
    }
  }
  res.model = p.ToModel(start);
  res.fit_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace tendril
