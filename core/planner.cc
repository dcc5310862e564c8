#include "core/planner.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

namespace tendril {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Repulsive velocity of eq. 8 for distance rho (floored) along unit direction n.
Vec3 Repulsion(const PlannerParams& p, double rho, const Vec3& n) {
  const double r = std::max(rho, p.rho_floor);
  return p.eta * (1.0 / r - 1.0 / p.rho0) / (r * r) * n;
}

void ZeroLockedColumns(const RobotModel& model, Jac3* J) {
  for (int i = 0; i < kBaseDof; ++i) {
    if (model.base_locked[i]) J->col(i).setZero();
  }
}

// Distance of x from obstacle b's surface, and the unit direction from its centre to x.
double ObstacleDistance(const Vec3& x, const Obstacle& b, double body_radius, Vec3* n) {
  const Vec3 d = x - b.center;
  const double len = d.norm();
  *n = len > 0 ? Vec3(d / len) : Vec3::UnitZ();
  return len - b.radius - body_radius;
}

}  // namespace

const char* PlannerMethodName(PlannerMethod m) {
  switch (m) {
    case PlannerMethod::kPotentialField:
      return "pf";
    case PlannerMethod::kHardLimit:
      return "hardlimit";
    case PlannerMethod::kNullSpace:
      return "nullspace";
  }
  return "?";
}

bool ParsePlannerMethod(const std::string& name, PlannerMethod* m) {
  if (name == "pf")
    *m = PlannerMethod::kPotentialField;
  else if (name == "hardlimit")
    *m = PlannerMethod::kHardLimit;
  else if (name == "nullspace")
    *m = PlannerMethod::kNullSpace;
  else
    return false;
  return true;
}

double StrainLimit(const RobotModel& model, const PlannerParams& params, int segment) {
  return params.zeta > 0 ? params.zeta : model.segments[segment].max_strain;
}

PlannerWorkspace::PlannerWorkspace(const RobotModel& model, int max_obstacles)
    : dof_(model.dof()), max_obstacles_(0) {
  out.qdot = VecQ::Zero(dof_);
  out.qdot_limit = VecQ::Zero(dof_);
  Reserve(max_obstacles);
}

void PlannerWorkspace::Reserve(int max_obstacles) {
  if (max_obstacles <= max_obstacles_) return;
  max_obstacles_ = max_obstacles;
  out.rho.assign(static_cast<size_t>(kMaxFixedPsps) * max_obstacles_, kInf);
}

double PseudoInverseApply(const Jac3& J, const Vec3& v, const PlannerParams& params, VecQ* out,
                          double* condition) {
  const Mat3 JJt = J * J.transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> eig;
  eig.computeDirect(JJt, Eigen::EigenvaluesOnly);
  const double lmin = std::max(eig.eigenvalues()[0], 0.0);
  const double lmax = eig.eigenvalues()[2];
  if (condition) *condition = lmin > 0 ? lmax / lmin : kInf;
  // Variable damping: zero while the smallest singular value is above the threshold, rising
  // smoothly to `damping` as it goes to zero.
  double lambda2 = 0;
  const double smin = std::sqrt(lmin);
  if (smin < params.damping_threshold) {
    const double r = smin / params.damping_threshold;
    lambda2 = params.damping * params.damping * (1 - r * r);
  }
  const Vec3 y = (JJt + lambda2 * Mat3::Identity()).ldlt().solve(v);
  out->noalias() = J.transpose() * y;
  return std::sqrt(lambda2);
}

void PlanStep(const RobotModel& model, const PlannerParams& params, const PlannerInput& in,
              PlannerWorkspace* ws) {
  const VecQ& q = *in.q;
  const int n = model.dof();
  const int nseg = model.num_segments();
  PlannerOutput& out = ws->out;
  KinematicsWorkspace& kin = ws->kin;
  UpdateKinematics(model, q, &kin);

  out.qdot.setZero(n);
  out.qdot_limit.setZero(n);
  out.num_obstacles = in.num_obstacles;
  out.active_repulsions = 0;
  out.penetrating = 0;
  out.min_rho = kInf;

  // 1. Attractive tip velocity through J_e^+ (eq. 7).
  Jac3 Je;
  Vec3 tip_model;
  PointJacobian(model, kin, nseg - 1, 1.0, &tip_model, &Je);
  ZeroLockedColumns(model, &Je);
  const Vec3 err = in.tip_measured - in.target;
  out.v_att = -params.k * err;
  VecQ q_att(n);
  out.tip_damping = PseudoInverseApply(Je, out.v_att, params, &q_att, &out.tip_condition);

  // 2-3. Repulsion at every PSP from every obstacle within rho0 (eqs. 8-9).
  VecQ q_rep = VecQ::Zero(n);
  VecQ tmp(n);
  Jac3 Ja;
  const int m = std::max(1, params.psp_per_segment);
  out.num_psps = 0;
  for (int s = 0; s < nseg; ++s) {
    const double body =
        params.distance_from == DistanceFrom::kSurface ? model.segments[s].body_radius : 0.0;
    for (int k = 1; k <= m && out.num_psps < kMaxFixedPsps; ++k) {
      PspDiagnostics& d = out.psps[out.num_psps];
      d.segment = s;
      d.xi = static_cast<double>(k) / m;
      d.position = PointPosition(kin, s, d.xi);
      d.min_rho = kInf;
      d.active = 0;
      d.v_rep.setZero();
      d.damping = 0;
      double* rho_row = out.rho.data() + static_cast<size_t>(out.num_psps) * ws->max_obstacles();
      for (int b = 0; b < in.num_obstacles; ++b) {
        Vec3 nrm;
        const double rho = ObstacleDistance(d.position, in.obstacles[b], body, &nrm);
        rho_row[b] = rho;
        d.min_rho = std::min(d.min_rho, rho);
        if (rho <= 0) ++out.penetrating;
        if (rho < params.rho0) {
          d.v_rep += Repulsion(params, rho, nrm);
          ++d.active;
        }
      }
      out.min_rho = std::min(out.min_rho, d.min_rho);
      ++out.num_psps;
      if (d.active == 0) continue;  // no obstacle within rho0: skip the Jacobian
      out.active_repulsions += d.active;
      const bool is_tip = (s == nseg - 1 && k == m);
      if (is_tip) {
        d.damping = PseudoInverseApply(Je, d.v_rep, params, &tmp);
      } else {
        PointJacobian(model, kin, s, d.xi, nullptr, &Ja);
        ZeroLockedColumns(model, &Ja);
        d.damping = PseudoInverseApply(Ja, d.v_rep, params, &tmp);
      }
      q_rep += tmp;
    }
  }

  // 4. Mechanical-limit field on tendon entries (eq. 12), weighted by w(x) (eq. 13). The field
  // is stiff (2 sigma / (zeta L)^2 is about 6,430 1/s for Table I's L), so its velocity is the
  // exact solution of l' = -g (l - L) over one cycle, which equals -g (l - L) when g dt << 1.
  out.w = 1 - std::exp(-params.mu * err.norm());
  const double limit_weight = params.method == PlannerMethod::kNullSpace ? 1.0 : out.w;
  for (int s = 0; s < nseg; ++s) {
    const double L = model.segments[s].normal_length;
    const double zeta = StrainLimit(model, params, s);
    const double g = limit_weight * 2 * params.sigma / (zeta * zeta * L * L);
    const double factor = g * in.dt > 1e-9 ? -(1 - std::exp(-g * in.dt)) / in.dt : -g;
    for (int j = 0; j < 3; ++j) {
      const int i = TendonIndex(s, j);
      out.qdot_limit[i] = factor * (q[i] - L);
    }
  }

  switch (params.method) {
    case PlannerMethod::kPotentialField:  // eq. 15
      out.qdot = q_att + q_rep + out.qdot_limit;
      break;
    case PlannerMethod::kHardLimit: {
      out.qdot_limit.setZero(n);
      out.qdot = q_att + q_rep;
      // Hard clamp: no tendon may pass (1 +- zeta) L within this cycle.
      for (int s = 0; s < nseg; ++s) {
        const double L = model.segments[s].normal_length;
        const double zeta = StrainLimit(model, params, s);
        for (int j = 0; j < 3; ++j) {
          const int i = TendonIndex(s, j);
          const double next = q[i] + out.qdot[i] * in.dt;
          const double clamped = std::min(std::max(next, (1 - zeta) * L), (1 + zeta) * L);
          out.qdot[i] = (clamped - q[i]) / in.dt;
        }
      }
      break;
    }
    case PlannerMethod::kNullSpace: {
      // Tip task first; obstacle and limit avoidance in the null space of J_e.
      const VecQ z = q_rep + out.qdot_limit;
      const Vec3 Jz = Je * z;
      PseudoInverseApply(Je, Jz, params, &tmp);
      out.qdot = q_att + z - tmp;
      break;
    }
  }

  out.valid = out.qdot.allFinite();
  if (!out.valid) out.qdot.setZero(n);
}

double WorkspacePotential(const PlannerParams& p, const Vec3& x, const Vec3& target,
                          const Obstacle* obstacles, int num_obstacles) {
  double u = 0.5 * p.k * (x - target).squaredNorm();
  for (int b = 0; b < num_obstacles; ++b) {
    Vec3 nrm;
    const double rho = std::max(ObstacleDistance(x, obstacles[b], 0, &nrm), p.rho_floor);
    if (rho < p.rho0) u += 0.5 * p.eta * std::pow(1 / rho - 1 / p.rho0, 2);
  }
  return u;
}

Vec3 WorkspaceVelocity(const PlannerParams& p, const Vec3& x, const Vec3& target,
                       const Obstacle* obstacles, int num_obstacles) {
  Vec3 v = -p.k * (x - target);
  for (int b = 0; b < num_obstacles; ++b) {
    Vec3 nrm;
    const double rho = ObstacleDistance(x, obstacles[b], 0, &nrm);
    if (rho < p.rho0) v += Repulsion(p, rho, nrm);
  }
  return v;
}

}  // namespace tendril
