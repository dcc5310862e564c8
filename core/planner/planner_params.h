// Parameters of the potential-field planner (docs/CONVENTIONS.md, Planner); defaults are Table I's
// simulation column. Shared by scenario files, the GUI and the planner.
#pragma once

#include <string>

namespace tendril {

enum class PlannerMethod { kPotentialField, kHardLimit, kNullSpace };
enum class DistanceFrom { kBackbone, kSurface };
enum class PspMode { kFixed, kClosest };
enum class EscapeMode { kNone, kCirculate };
// The global guide (docs/CONVENTIONS.md, Global guide): none, or an actuator-space path that the
// attraction follows.
enum class GuideMode { kNone, kGlobal };

const char* PlannerMethodName(PlannerMethod m);
// Parses "pf" | "hardlimit" | "nullspace"; false if unknown.
bool ParsePlannerMethod(const std::string& name, PlannerMethod* m);

struct PlannerParams {
  PlannerMethod method = PlannerMethod::kPotentialField;
  double k = 5.0;           // attractive gain [1/s] (eq. 7)
  double eta = 3e-7;        // repulsive gain [m^3/s] (eq. 8)
  double rho0 = 0.025;      // influence distance of an obstacle [m]
  double sigma = 0.04167;   // mechanical-limit field gain (eq. 11)
  double mu = 2.5;          // weight constant of w(x) = 1 - exp(-mu |x_e - x_d|) [1/m] (eq. 13)
  double zeta = 0;          // tendon strain limit override; 0 = the robot's max_strain
  int psp_per_segment = 3;  // PSPs at xi = 1/m, ..., 1 on every segment
  double damping = 0.01;    // maximum damping of the damped least-squares pseudo-inverse
  double damping_threshold = 0.05;  // smallest singular value of J below which damping starts
  double rho_floor = 1e-4;  // rho is clamped to this so a penetrating point stays finite [m]
  // Whole-body options; the defaults reproduce the paper.
  DistanceFrom distance_from = DistanceFrom::kBackbone;
  PspMode psp_mode = PspMode::kFixed;
  double slowdown_clearance = 0;  // 0 = off [m]
  double slowdown_min_scale = 0.1;
  EscapeMode escape = EscapeMode::kNone;
  double escape_speed = 0.01;  // bound of the circulation velocity [m/s]
  // Local-minimum detection (escape none reports, circulate also escapes): the tip error changed
  // by less than escape_progress * escape_window over escape_window while the commanded tip
  // speed stayed below escape_stall_ratio * k |x_e - x_d| and a repulsion was active.
  double escape_window = 1.0;            // [s]
  double escape_progress = 0.002;        // [m/s]
  double escape_stall_ratio = 0.1;       // commanded / attractive tip speed
  double escape_goal_tolerance = 0.003;  // errors below this are "at the target" [m]
  double escape_timeout = 20.0;          // give up circulating after this long [s]
  // Limit field in the null space of the tip task while every strain is below this fraction of
  // its limit (docs/CONVENTIONS.md, Planner: limit field in the null space); 0 = off (eq. 15).
  double limit_nullspace_below = 0;
  // Global guide (docs/CONVENTIONS.md, Global guide: follower); the defaults leave it off.
  GuideMode guide = GuideMode::kNone;
  double guide_margin = 0.01;           // body clearance of every state on the path [m]
  double guide_lookahead = 0.02;        // carrot this far ahead along the path (path metric) [m]
  double guide_gain = 100.0;            // actuator-space pull toward the carrot [1/s]
  double guide_replan_distance = 0.01;  // replan when the target moved this far [m]
  double guide_latency = 0.05;  // headless runs apply a plan this long after its request [s]
  int guide_iterations = 4000;  // search iterations per plan (headless: the only bound)
};

// The paper's mode (backbone distances, fixed PSPs, no slowdown, no escape) and the whole-body
// mode of wholebody-demo.yaml (surface distances, closest-point PSPs, slowdown at 2 cm down to
// x0.1, escape by circulation); the other parameters are left as they are.
void SetPaperMode(PlannerParams* params);
void SetWholeBodyMode(PlannerParams* params);

// "k 5 -> 2.5, psp_mode fixed -> closest": every field that differs from `before` to `after`,
// or "no change". The GUI's parameter events carry it, so a recording says what changed.
std::string DescribeParamChanges(const PlannerParams& before, const PlannerParams& after);

}  // namespace tendril
