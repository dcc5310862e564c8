#include "core/planner/planner.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/planner/closest_psps.h"
#include "core/planner/limit_projection.h"
#include "core/planner/local_minimum.h"
#include "core/planner/param_table.h"
#include "core/planner/psp_terms.h"
#include "core/planner/scene_repulsion.h"
#include "core/planner/sphere_candidates.h"

namespace tendril {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

const char* PlannerMethodName(PlannerMethod m) {
  const std::vector<const char*>& names = PlannerMethodChoice().names;
  const size_t i = static_cast<size_t>(m);
  return i < names.size() ? names[i] : "?";
}

void SetPaperMode(PlannerParams* p) {
  p->distance_from = DistanceFrom::kBackbone;
  p->psp_mode = PspMode::kFixed;
  p->slowdown_clearance = 0;
  p->escape = EscapeMode::kNone;
}

void SetWholeBodyMode(PlannerParams* p) {
  p->distance_from = DistanceFrom::kSurface;
  p->psp_mode = PspMode::kClosest;
  p->slowdown_clearance = 0.02;
  p->slowdown_min_scale = 0.1;
  p->escape = EscapeMode::kCirculate;
}

std::string DescribeParamChanges(const PlannerParams& a, const PlannerParams& b) {
  std::string out;
  for (const ParamRow& row : PlannerParamTable()) {
    if (row.Same(a, b)) continue;
    out += (out.empty() ? "" : ", ") + std::string(row.name) + " " + row.Short(a) + " -> " +
           row.Short(b);
  }
  return out.empty() ? "no change" : out;
}

bool ParsePlannerMethod(const std::string& name, PlannerMethod* m) {
  const std::vector<const char*>& names = PlannerMethodChoice().names;
  for (size_t i = 0; i < names.size(); ++i) {
    if (name == names[i]) {
      *m = static_cast<PlannerMethod>(i);
      return true;
    }
  }
  return false;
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
  const size_t rows = static_cast<size_t>(kMaxSegments) * max_obstacles_;
  spheres.capacity = max_obstacles_;
  spheres.near.assign(rows, 0);
  spheres.near_bound.assign(rows, kInf);
  spheres.far.assign(rows, 0);
  spheres.near_point_distance.assign(rows, kInf);
  spheres.psp_rho.assign(max_obstacles_, kInf);
}

double PseudoInverseApply(const Jac3& J, const Vec3& v, const PlannerParams& params, VecQ* out,
                          double* condition, int used_cols) {
  const int cols = used_cols >= 0 ? std::min<int>(used_cols, J.cols()) : J.cols();
  // J J^T by columns: a 3 x 3 symmetric sum of outer products (Eigen's product of a dynamic
  // inner size would take its general matrix-matrix kernel, several times slower here).
  double a00 = 0, a01 = 0, a02 = 0, a11 = 0, a12 = 0, a22 = 0;
  for (int c = 0; c < cols; ++c) {
    const double x = J(0, c), y = J(1, c), z = J(2, c);
    a00 += x * x;
    a01 += x * y;
    a02 += x * z;
    a11 += y * y;
    a12 += y * z;
    a22 += z * z;
  }
  Mat3 JJt;
  JJt << a00, a01, a02, a01, a11, a12, a02, a12, a22;
  // Variable damping: zero while the smallest singular value is above the threshold, rising
  // smoothly to `damping` as it goes to zero. The eigenvalues are needed only when asked for
  // the condition number or when the cheap bound lambda_min >= 4 det / trace^2 (from
  // lambda_mid lambda_max <= (trace / 2)^2) does not already clear the threshold.
  const double thr2 = params.damping_threshold * params.damping_threshold;
  const double trace = a00 + a11 + a22;
  const double det = JJt.determinant();
  double lambda2 = 0;
  if (condition || !(4 * det >= thr2 * trace * trace)) {
    Eigen::SelfAdjointEigenSolver<Mat3> eig;
    eig.computeDirect(JJt, Eigen::EigenvaluesOnly);
    const double lmin = std::max(eig.eigenvalues()[0], 0.0);
    const double lmax = eig.eigenvalues()[2];
    if (condition) *condition = lmin > 0 ? lmax / lmin : kInf;
    if (lmin < thr2) lambda2 = params.damping * params.damping * (1 - lmin / thr2);
  }
  // The 3 x 3 system is symmetric positive (semi)definite and, with the damping, well
  // conditioned: its closed-form inverse is exact enough and several times cheaper than LDLT.
  JJt.diagonal().array() += lambda2;
  const Vec3 y = JJt.inverse() * v;
  out->resize(J.cols());
  out->head(cols).noalias() = J.leftCols(cols).transpose() * y;
  out->tail(J.cols() - cols).setZero();
  return std::sqrt(lambda2);
}

namespace {

// Per-cycle accumulators shared by the fixed and the closest-point PSPs.
struct CycleSums {
  VecQ q_att;  // J_e^+ v_att
  VecQ q_rep;  // sum_a J_a^+ v_a
  VecQ tmp;
  Jac3 J;
  double slowdown = 1;  // smallest slowdown factor over (point, obstacle) pairs
};

// What the PSP stages derive from the parameters once per cycle.
struct PspSetup {
  explicit PspSetup(const PlannerParams& p)
      : surface(p.distance_from == DistanceFrom::kSurface),
        slowdown(p.slowdown_clearance > 0),
        per_segment(std::max(1, p.psp_per_segment)),
        // Points whose Jacobian is needed: within rho0 (repulsion) or the slowdown clearance.
        reach(std::max(p.rho0, slowdown ? p.slowdown_clearance : 0.0)) {}
  // Distances are from the backbone, or from the body's surface.
  double BodyRadius(const RobotModel& model, int segment) const {
    return surface ? model.segments[segment].body_radius : 0.0;
  }
  bool surface;
  bool slowdown;
  int per_segment;
  double reach;
};

void ResetOutput(int n, int num_obstacles, PlannerOutput* out) {
  out->qdot.setZero(n);
  out->qdot_limit.setZero(n);
  out->num_obstacles = num_obstacles;
  out->active_repulsions = 0;
  out->penetrating = 0;
  out->min_rho = kInf;
  out->num_psps = 0;
  out->num_closest_psps = 0;
  out->num_closest_diag = 0;
  out->slowdown_scale = 1;
  out->local_minimum = false;
  out->escaping = false;
  out->v_escape.setZero();
}

// The spheres' terms at the fixed PSP d of segment s (body radius `body`): rho to every near
// sphere (into spheres->psp_rho, in their order), its min_rho, penetrations and the repulsion
// of those within rho0 (eq. 8). The far spheres are beyond reach, so they can only be its
// nearest when nothing near is within reach; only then are they measured.
void SphereTermsAtPsp(const PlannerParams& params, const PlannerInput& in, int s, double body,
                      double reach, SphereCandidates* spheres, PspDiagnostics* d_ptr,
                      int* penetrating) {
  PspDiagnostics& d = *d_ptr;
  const size_t row = static_cast<size_t>(s) * spheres->capacity;
  const int* near = spheres->near.data() + row;
  double* point_distance = spheres->near_point_distance.data() + row;
  double* rho_k = spheres->psp_rho.data();
  ++spheres->psps_measured[s];
  for (int k = 0; k < spheres->near_count[s]; ++k) {
    const Obstacle& ob = in.obstacles[near[k]];
    // One square root per pair; the direction only for pairs within rho0.
    const Vec3 diff = d.position - ob.center;
    const double len = diff.norm();
    const double rho = len - ob.radius - body;
    point_distance[k] = std::min(point_distance[k], len);
    rho_k[k] = rho;
    d.min_rho = std::min(d.min_rho, rho);
    if (rho <= 0) ++*penetrating;
    if (rho < params.rho0) {
      d.v_rep += Repulsion(params, rho, len > 0 ? Vec3(diff / len) : Vec3(Vec3::UnitZ()));
      ++d.active;
    }
  }
  if (d.min_rho <= reach) return;
  const int* far = spheres->far.data() + row;
  for (int k = 0; k < spheres->far_count[s]; ++k) {
    const Obstacle& ob = in.obstacles[far[k]];
    d.min_rho = std::min(d.min_rho, (d.position - ob.center).norm() - ob.radius - body);
  }
}

// 2-3. Repulsion at every fixed PSP from every obstacle within rho0 (eqs. 8-9), and the
// slowdown of the points within the slowdown clearance; the spheres are each segment's near
// and far candidates (docs/ARCHITECTURE.md, Distances: the sphere broad phase).
void AddFixedPsps(const RobotModel& model, const PlannerParams& params, const PlannerInput& in,
                  const KinematicsWorkspace& kin, const Jac3& Je, const PspSetup& setup,
                  SphereCandidates* spheres, CycleSums* sums_ptr, PlannerOutput* out_ptr) {
  CycleSums& sums = *sums_ptr;
  PlannerOutput& out = *out_ptr;
  const double reach = setup.reach;
  const bool slowdown = setup.slowdown;
  const int m = setup.per_segment;
  const int nseg = model.num_segments();
  for (int s = 0; s < nseg; ++s) {
    const double body = setup.BodyRadius(model, s);
    for (int k = 1; k <= m && out.num_psps < kMaxFixedPsps; ++k) {
      PspDiagnostics& d = out.psps[out.num_psps];
      d.segment = s;
      d.xi = static_cast<double>(k) / m;
      d.position = PointPosition(kin, s, d.xi);
      d.min_rho = kInf;
      d.active = 0;
      d.v_rep.setZero();
      d.damping = 0;
      SphereTermsAtPsp(params, in, s, body, reach, spheres, &d, &out.penetrating);
      const int scene_hits = AddSceneRepulsionAtPsp(params, in, body, reach, &d, &out.penetrating);
      out.min_rho = std::min(out.min_rho, d.min_rho);
      ++out.num_psps;
      if (d.min_rho >= reach) continue;  // nothing near: skip the Jacobian
      out.active_repulsions += d.active;
      const bool is_tip = (s == nseg - 1 && k == m);
      const Jac3* J = &Je;
      if (!is_tip) {
        PointJacobian(model, kin, s, d.xi, nullptr, &sums.J);
        ZeroLockedColumns(model, &sums.J);
        J = &sums.J;
      }
      if (d.active > 0) {
        d.damping =
            PseudoInverseApply(*J, d.v_rep, params, &sums.tmp, nullptr, kBaseDof + 3 * (s + 1));
        sums.q_rep += sums.tmp;
      }
      if (slowdown) {
        const Vec3 v_a = is_tip ? out.v_att : Vec3(*J * sums.q_att);
        const int* near = spheres->near.data() + static_cast<size_t>(s) * spheres->capacity;
        const double* rho_k = spheres->psp_rho.data();
        for (int k = 0; k < spheres->near_count[s]; ++k) {
          if (rho_k[k] >= params.slowdown_clearance) continue;
          Vec3 nrm;
          SphereDistance(d.position, in.obstacles[near[k]], body, &nrm);
          sums.slowdown = std::min(sums.slowdown, SlowdownFactor(params, rho_k[k], nrm, v_a));
        }
        if (scene_hits > 0) {
          sums.slowdown = std::min(sums.slowdown, SceneSlowdownAtPsp(params, in, scene_hits, v_a));
        }
      }
    }
  }
}

// 4. Mechanical-limit field on tendon entries (eq. 12), weighted by `weight` (w(x), eq. 13).
// The field is stiff (2 sigma / (zeta L)^2 is about 6,430 1/s for Table I's L), so its velocity
// is the exact solution of l' = -g (l - L) over one cycle, which equals -g (l - L) when
// g dt << 1.
void LimitField(const RobotModel& model, const PlannerParams& params, const VecQ& q, double dt,
                double weight, VecQ* qdot_limit) {
  for (int s = 0; s < model.num_segments(); ++s) {
    const double L = model.segments[s].normal_length;
    const double zeta = StrainLimit(model, params, s);
    const double g = weight * 2 * params.sigma / (zeta * zeta * L * L);
    const double factor = g * dt > 1e-9 ? -(1 - std::exp(-g * dt)) / dt : -g;
    for (int j = 0; j < 3; ++j) {
      const int i = TendonIndex(s, j);
      (*qdot_limit)[i] = factor * (q[i] - L);
    }
  }
}

// Local minimum: detection on the commanded tip speed; circulation joins the tip task.
void Escape(const RobotModel& model, const PlannerParams& params, const PlannerInput& in,
            const KinematicsWorkspace& kin, const Jac3& Je, PlannerMemory* memory,
            CycleSums* sums_ptr, PlannerOutput* out_ptr) {
  CycleSums& sums = *sums_ptr;
  PlannerOutput& out = *out_ptr;
  EscapeInput e;
  e.tip = in.tip_measured;
  e.target = in.target;
  e.tip_speed = (Je * (sums.q_att + sums.q_rep + out.qdot_limit)).norm();
  e.repulsion_active = out.active_repulsions > 0;
  e.num_obstacles = in.num_obstacles;
  e.num_scene_obstacles = in.scene ? in.scene->size() : 0;
  e.dt = in.dt;
  FindEscapeObstacle(in, memory);
  const EscapeState st = UpdateEscape(params, e, memory);
  if (st.start) StartEscape(model, kin, in, sums.q_att, memory);
  int seg = 0;
  double xi = 0;
  Vec3 nrm;
  if (st.escaping &&
      EscapeVelocity(params, model, kin, in, memory, &seg, &xi, &out.v_escape, &nrm)) {
    // While escaping, the attraction no longer presses into the obstacle (its component along
    // -n is dropped), so the circulation slides the arm instead of fighting a balance of two
    // large terms.
    out.escaping = true;
    const double press = out.v_att.dot(nrm);
    if (press < 0) {
      PseudoInverseApply(Je, press * nrm, params, &sums.tmp);
      sums.q_att -= sums.tmp;
      out.v_att -= press * nrm;
    }
    // A flat face or edge does not turn its normal as the point slides, so the attraction never
    // gains the pull along the surface that a sphere's curvature gives it: alone, escape_speed
    // was held by the limit field within a box's face. Around the scene's kinds, the attraction
    // that presses into the obstacle or pulls back against the circulation is turned along it
    // (docs/CONVENTIONS.md, Planner: Local minimum).
    if (memory->escape_in_scene && out.v_escape.norm() > 0) {
      const Vec3 u = out.v_escape.normalized();
      const double back = std::min(out.v_att.dot(u), 0.0);  // [m/s], <= 0
      const double pressed = std::max(-press, 0.0);         // dropped above [m/s]
      // Less the pull back, plus both along u.
      const Vec3 turned = (pressed - 2 * back) * u;
      PseudoInverseApply(Je, turned, params, &sums.tmp);
      sums.q_att += sums.tmp;
      out.v_att += turned;
    }
    PointJacobian(model, kin, seg, xi, nullptr, &sums.J);
    ZeroLockedColumns(model, &sums.J);
    PseudoInverseApply(sums.J, out.v_escape, params, &sums.tmp);
    sums.q_att += sums.tmp;
  }
  out.local_minimum = memory->local_minimum;
}

// The method's combination of the terms into qdot.
void Combine(const RobotModel& model, const PlannerParams& params, const VecQ& q, double dt,
             const Jac3& Je, CycleSums* sums, PlannerOutput* out) {
  const VecQ& q_att = sums->q_att;
  const VecQ& q_rep = sums->q_rep;
  switch (params.method) {
    case PlannerMethod::kPotentialField:  // eq. 15
      out->qdot = q_att + q_rep + out->qdot_limit;
      break;
    case PlannerMethod::kHardLimit: {
      out->qdot_limit.setZero(model.dof());
      out->qdot = q_att + q_rep;
      // Hard clamp: no tendon may pass (1 +- zeta) L within this cycle.
      for (int s = 0; s < model.num_segments(); ++s) {
        const double L = model.segments[s].normal_length;
        const double zeta = StrainLimit(model, params, s);
        for (int j = 0; j < 3; ++j) {
          const int i = TendonIndex(s, j);
          const double next = q[i] + out->qdot[i] * dt;
          const double clamped = std::min(std::max(next, (1 - zeta) * L), (1 + zeta) * L);
          out->qdot[i] = (clamped - q[i]) / dt;
        }
      }
      break;
    }
    case PlannerMethod::kNullSpace: {
      // Tip task first; obstacle and limit avoidance in the null space of J_e.
      const VecQ z = q_rep + out->qdot_limit;
      const Vec3 Jz = Je * z;
      PseudoInverseApply(Je, Jz, params, &sums->tmp);
      out->qdot = q_att + z - sums->tmp;
      break;
    }
  }
}

}  // namespace

void PlanStep(const RobotModel& model, const PlannerParams& params, const PlannerInput& in,
              PlannerWorkspace* ws, PlannerMemory* memory) {
  const VecQ& q = *in.q;
  const int n = model.dof();
  PlannerOutput& out = ws->out;
  KinematicsWorkspace& kin = ws->kin;
  UpdateKinematics(model, q, &kin);
  ResetOutput(n, in.num_obstacles, &out);

  // 1. Attractive tip velocity through J_e^+ (eq. 7).
  Jac3 Je;
  Vec3 tip_model;
  PointJacobian(model, kin, model.num_segments() - 1, 1.0, &tip_model, &Je);
  ZeroLockedColumns(model, &Je);
  const Vec3 err = in.tip_measured - in.target;
  out.v_att = -params.k * err;
  CycleSums sums;
  sums.q_att.resize(n);
  sums.q_rep.setZero(n);
  sums.tmp.resize(n);
  out.tip_damping = PseudoInverseApply(Je, out.v_att, params, &sums.q_att, &out.tip_condition);
  if (in.guide && params.guide == GuideMode::kGlobal) {
    GuidedAttraction(model, params, q, in.tip_measured, *in.guide, Je, &out.v_att, &sums.q_att,
                     &sums.tmp);
  }

  // 2-3. Repulsion, at the fixed PSPs and (psp_mode closest) the closest points, from the
  // spheres near each segment (docs/ARCHITECTURE.md, Distances: the sphere broad phase).
  const PspSetup setup(params);
  FindSphereCandidates(model, kin, setup.surface, setup.reach, in.obstacles, in.num_obstacles,
                       ws->sphere_broad_phase, &ws->spheres);
  AddFixedPsps(model, params, in, kin, Je, setup, &ws->spheres, &sums, &out);
  if (params.psp_mode == PspMode::kClosest) {
    AddClosestPsps(model, params, in, kin, ws->spheres,
                   {setup.per_segment, setup.surface, setup.reach},
                   {&sums.q_att, &sums.q_rep, &sums.tmp, &sums.J, &sums.slowdown}, &out);
  }

  // Slowdown: the attractive term shrinks as the body closes on an obstacle it moves toward.
  out.slowdown_scale = sums.slowdown;
  if (sums.slowdown < 1) {
    sums.q_att *= sums.slowdown;
    out.v_att *= sums.slowdown;
  }

  // 4. Mechanical-limit field, weighted by w(x) (eq. 13); the null-space method keeps it whole.
  out.w = 1 - std::exp(-params.mu * err.norm());
  const double limit_weight = params.method == PlannerMethod::kNullSpace ? 1.0 : out.w;
  LimitField(model, params, q, in.dt, limit_weight, &out.qdot_limit);
  ProjectLimitField(model, params, q, Je, &out.qdot_limit, &sums.tmp,
                    in.guide && params.guide == GuideMode::kGlobal);

  if (memory) Escape(model, params, in, kin, Je, memory, &sums, &out);
  Combine(model, params, q, in.dt, Je, &sums, &out);

  out.valid = out.qdot.allFinite();
  if (!out.valid) out.qdot.setZero(n);
}

double WorkspacePotential(const PlannerParams& p, const Vec3& x, const Vec3& target,
                          const Obstacle* obstacles, int num_obstacles) {
  double u = 0.5 * p.k * (x - target).squaredNorm();
  for (int b = 0; b < num_obstacles; ++b) {
    Vec3 nrm;
    const double rho = std::max(SphereDistance(x, obstacles[b], 0, &nrm), p.rho_floor);
    if (rho < p.rho0) u += 0.5 * p.eta * std::pow(1 / rho - 1 / p.rho0, 2);
  }
  return u;
}

Vec3 WorkspaceVelocity(const PlannerParams& p, const Vec3& x, const Vec3& target,
                       const Obstacle* obstacles, int num_obstacles) {
  Vec3 v = -p.k * (x - target);
  for (int b = 0; b < num_obstacles; ++b) {
    Vec3 nrm;
    const double rho = SphereDistance(x, obstacles[b], 0, &nrm);
    if (rho < p.rho0) v += Repulsion(p, rho, nrm);
  }
  return v;
}

}  // namespace tendril
