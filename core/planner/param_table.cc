#include "core/planner/param_table.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace tendril {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Range {
  double min, max;
  bool min_open, max_open;
};
Range Above(double v) { return {v, kInf, true, false}; }
Range AtLeast(double v) { return {v, kInf, false, false}; }
Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
Range ClosedOpen(double lo, double hi) { return {lo, hi, false, true}; }

ParamRow Row(const char* name, const char* group, const char* key, ParamKind kind) {
  ParamRow row;
  row.name = name;
  row.group = group;
  row.key = key;
  row.kind = kind;
  return row;
}

ParamGui Drag(GuiSection section, const char* label, double speed, double lo, double hi,
              const char* format, double scale = 1) {
  return {section, label, speed, lo, hi, format, scale};
}

// A row in a map of the planner section (`group`, e.g. slowdown: {clearance: ...}).
struct Where {
  const char* group = nullptr;
  const char* key = nullptr;
};

ParamRow Real(const char* name, double PlannerParams::*field, Range r, const char* unit,
              const char* tooltip, ParamGui gui = {}, ParamWrite write = ParamWrite::kAlways,
              Where where = {}) {
  ParamRow row = Row(name, where.group, where.key ? where.key : name, ParamKind::kReal);
  row.real = field;
  row.min = r.min;
  row.max = r.max;
  row.min_open = r.min_open;
  row.max_open = r.max_open;
  row.unit = unit;
  row.tooltip = tooltip;
  row.write = write;
  row.gui = gui;
  return row;
}

ParamRow Integer(const char* name, int PlannerParams::*field, int lo, int hi, const char* tooltip,
                 ParamGui gui) {
  ParamRow row = Row(name, nullptr, name, ParamKind::kInteger);
  row.integer = field;
  row.min = lo;
  row.max = hi;
  row.tooltip = tooltip;
  row.gui = gui;
  return row;
}

ParamRow IntegerNew(const char* name, int PlannerParams::*field, int lo, int hi,
                    const char* tooltip, Where where) {
  ParamRow row = Row(name, where.group, where.key, ParamKind::kInteger);
  row.integer = field;
  row.min = lo;
  row.max = hi;
  row.tooltip = tooltip;
  row.write = ParamWrite::kUnlessDefault;
  return row;
}

ParamRow Choice(const char* name, const ParamChoice* choice, const char* tooltip, ParamGui gui,
                ParamWrite write = ParamWrite::kAlways) {
  ParamRow row = Row(name, nullptr, name, ParamKind::kChoice);
  row.choice = choice;
  row.tooltip = tooltip;
  row.gui = gui;
  row.write = write;
  return row;
}

template <typename E, E PlannerParams::*F>
int GetChoice(const PlannerParams& p) {
  return static_cast<int>(p.*F);
}
template <typename E, E PlannerParams::*F>
void SetChoice(PlannerParams* p, int index) {
  p->*F = static_cast<E>(index);
}

const ParamChoice kMethod{"planner method",
                          {"pf", "hardlimit", "nullspace"},
                          {"pf (paper)", "hardlimit", "nullspace"},
                          nullptr,
                          GetChoice<PlannerMethod, &PlannerParams::method>,
                          SetChoice<PlannerMethod, &PlannerParams::method>};
}  // namespace

const ParamChoice& PlannerMethodChoice() { return kMethod; }

namespace {

const ParamChoice kDistanceFrom{nullptr,
                                {"backbone", "surface"},
                                {"backbone (paper)", "surface"},
                                nullptr,
                                GetChoice<DistanceFrom, &PlannerParams::distance_from>,
                                SetChoice<DistanceFrom, &PlannerParams::distance_from>};
const ParamChoice kPspMode{nullptr,
                           {"fixed", "closest"},
                           {},
                           "closest-point PSPs",
                           GetChoice<PspMode, &PlannerParams::psp_mode>,
                           SetChoice<PspMode, &PlannerParams::psp_mode>};
const ParamChoice kEscape{nullptr,
                          {"none", "circulate"},
                          {},
                          "escape local minima (circulate)",
                          GetChoice<EscapeMode, &PlannerParams::escape>,
                          SetChoice<EscapeMode, &PlannerParams::escape>};

const ParamChoice kGuide{"guide",
                         {"none", "global"},
                         {},
                         "global guide (follow a planned path)",
                         GetChoice<GuideMode, &PlannerParams::guide>,
                         SetChoice<GuideMode, &PlannerParams::guide>};

constexpr GuiSection kPaper = GuiSection::kPaper;
constexpr GuiSection kBody = GuiSection::kWholeBody;
constexpr ParamWrite kNew = ParamWrite::kUnlessDefault;
using P = PlannerParams;

std::vector<ParamRow> MakeTable() {
  const ParamGui combo_paper{kPaper, "planner"};
  return {
      Choice("method", &kMethod,
             "pf: the paper's potential fields with the actuator-space limit field (eqs. 7-15).\n"
             "hardlimit: eqs. 7-10 with tendon lengths clamped at (1 +- zeta) L.\n"
             "nullspace: obstacle and limit avoidance in the null space of the tip task (ref. "
             "[16]).",
             combo_paper),
      Real("k", &P::k, Above(0), "1/s",
           "Attractive gain k [1/s], eq. 7: v_att = -k (x_e - x_d).\n"
           "Table I: 5.0 (simulation), 0.1 (experiment).",
           Drag(kPaper, "k", 0.01, 0.0, 50.0, "%.3f")),
      Real("eta", &P::eta, AtLeast(0), "m^3/s",
           "Repulsive gain eta [m^3/s], eq. 8: v_ab = eta (1/rho - 1/rho0) / rho^2 n.\n"
           "Table I: 3e-7 (simulation), 2e-9 (experiment).",
           Drag(kPaper, "eta x1e-7", 0.01, 0.0, 100.0, "%.3f", 1e7)),
      Real("rho0", &P::rho0, Above(0), "m",
           "Influence distance rho0 of an obstacle, eq. 8: no repulsion beyond it.\n"
           "Table I: 0.025 m.",
           Drag(kPaper, "rho0 [m]", 0.0005, 0.001, 0.2, "%.4f")),
      Real("sigma", &P::sigma, AtLeast(0), "",
           "Gain sigma of the mechanical-limit field in actuator space, eq. 11:\n"
           "qdot_lim = -2 sigma / (zeta^2 L^2) (l - L). Table I: 0.04167.",
           Drag(kPaper, "sigma", 0.001, 0.0, 1.0, "%.5f")),
      Real("mu", &P::mu, Above(0), "1/m",
           "Weight constant mu of w(x) = 1 - exp(-mu |x_e - x_d|), eq. 13: the limit\n"
           "field fades out as the tip reaches the target. Table I: 2.5.",
           Drag(kPaper, "mu [1/m]", 0.01, 0.0, 100.0, "%.3f")),
      Integer("psp_per_segment", &P::psp_per_segment, 1, 10,
              "Points subjected to potential per segment, at xi = 1/m, ..., 1 (the tip is one).\n"
              "Table I: 3 per segment (simulation), tip only (experiment).",
              {kPaper, "PSPs/segment", 1, 1, 10}),
      Real("damping", &P::damping, AtLeast(0), "",
           "Largest damping lambda of the damped least-squares J^+ used near\n"
           "singular J J^T (eqs. 9-10 use the plain pseudo-inverse).",
           Drag(kPaper, "damping", 0.0005, 0.0, 0.5, "%.4f")),
      Real("damping_threshold", &P::damping_threshold, Above(0), "",
           "Smallest singular value of J below which the damping of J^+ starts\n"
           "(eqs. 9-10 use the plain pseudo-inverse)."),
      Choice("distance_from", &kDistanceFrom,
             "rho measured from the backbone (the paper) or from the arm's surface\n"
             "(backbone distance minus the body radius) to the obstacle's surface.",
             {kBody, "distance from"}),
      Choice("psp_mode", &kPspMode,
             "Adds, per segment and obstacle in reach, the closest point of the segment's arc\n"
             "as an extra PSP, so obstacles cannot slip between the fixed PSPs.",
             {kBody}),
      Choice("escape", &kEscape,
             "When the tip stalls against an obstacle (a local minimum of the field), slide\n"
             "around the obstacle's surface instead of waiting.",
             {kBody}),
      Real("escape_speed", &P::escape_speed, Above(0), "m/s",
           "Bound of the circulation velocity around the obstacle when escaping a local "
           "minimum."),
      Real("zeta", &P::zeta, ClosedOpen(0, 1), "",
           "Tendon strain limit zeta: tendons stay inside (1 +- zeta) L (eqs. 11-12).\n"
           "0 uses the robot file's max_strain. Table I: 0.3.",
           Drag(kPaper, "zeta", 0.005, 0.0, 0.9, "%.3f"), kNew),
      Real("slowdown_clearance", &P::slowdown_clearance, AtLeast(0), "m",
           "Below this surface clearance, in the direction of motion, the goal\n"
           "velocity is scaled down (never when moving away). 0 = off.",
           Drag(kBody, "slowdown clearance [m]", 0.0005, 0.0, 0.1, "%.4f"), kNew,
           {"slowdown", "clearance"}),
      Real("slowdown_min_scale", &P::slowdown_min_scale, Closed(0, 1), "",
           "Smallest scale of the goal velocity, reached at zero clearance.", {}, kNew,
           {"slowdown", "min_scale"}),
      Real("rho_floor", &P::rho_floor, Above(0), "m",
           "rho is clamped to this in eq. 8, so a point inside an obstacle gets a large but\n"
           "finite repulsion.",
           {}, kNew),
      Real("escape_window", &P::escape_window, Above(0), "s",
           "Local-minimum detection: the window over which the tip error's progress is "
           "measured.",
           {}, kNew),
      Real("escape_progress", &P::escape_progress, AtLeast(0), "m/s",
           "Local minimum when the tip error changed by less than this rate over the window.", {},
           kNew),
      Real("escape_stall_ratio", &P::escape_stall_ratio, AtLeast(0), "",
           "... and the commanded tip speed stayed below this times the attractive speed\n"
           "k |x_e - x_d| of eq. 7.",
           {}, kNew),
      Real("escape_goal_tolerance", &P::escape_goal_tolerance, AtLeast(0), "m",
           "Tip errors below this are at the target: never a local minimum.", {}, kNew),
      Real("escape_timeout", &P::escape_timeout, Above(0), "s",
           "Circulating around an obstacle gives up after this long.", {}, kNew),
      Real("limit_nullspace_below", &P::limit_nullspace_below, ClosedOpen(0, 1), "",
           "While every tendon's strain |l - L| / (zeta L) is below this fraction, the limit\n"
           "field of eq. 11 acts only in the null space of the tip task, so it cannot hold the\n"
           "tip off the target (eq. 15's equilibrium); beyond it, whole. 0 = off (the paper).",
           Drag(kBody, "limit in null space below", 0.01, 0.0, 0.99, "%.2f"), kNew),
      Choice("guide", &kGuide,
             "global: a path planned around the obstacles in the actuator space (OMPL\n"
             "RRTConnect) that the attraction follows: the tip toward a carrot ahead on the\n"
             "path, the body toward its configuration in the null space of the tip task;\n"
             "repulsion and the limit field act as without it. none: the paper's attraction.",
             {kBody}, kNew),
      Real("guide_margin", &P::guide_margin, Above(0), "m",
           "Global guide: every state on the planned path keeps this clearance from every\n"
           "obstacle's surface.",
           Drag(kBody, "guide margin [m]", 0.0005, 0.001, 0.05, "%.4f"), kNew,
           {"guide_path", "margin"}),
      Real("guide_lookahead", &P::guide_lookahead, Above(0), "m",
           "Global guide: the carrot the attraction pulls toward is this far ahead along the\n"
           "path (in the path's metric, about metres of body motion).",
           Drag(kBody, "guide lookahead [m]", 0.0005, 0.001, 0.2, "%.4f"), kNew,
           {"guide_path", "lookahead"}),
      Real("guide_gain", &P::guide_gain, AtLeast(0), "1/s",
           "Global guide: gain of the actuator-space pull toward the carrot configuration,\n"
           "in the null space of the tip task.",
           Drag(kBody, "guide gain [1/s]", 0.01, 0.0, 50.0, "%.3f"), kNew, {"guide_path", "gain"}),
      Real("guide_replan_distance", &P::guide_replan_distance, Above(0), "m",
           "Global guide: a new path is planned when the target moved this far from the\n"
           "one the path was planned for.",
           {}, kNew, {"guide_path", "replan_distance"}),
      Real("guide_latency", &P::guide_latency, AtLeast(0), "s",
           "Global guide, headless runs: a plan is applied this long after it was requested\n"
           "(its time budget), so runs are deterministic and honest about planning time.",
           {}, kNew, {"guide_path", "latency"}),
      IntegerNew("guide_iterations", &P::guide_iterations, 1, 1000000,
                 "Global guide: search iterations per plan at most.", {"guide_path", "iterations"}),
  };
}

std::string Number(const char* format, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

const std::vector<ParamRow>& PlannerParamTable() {
  static const std::vector<ParamRow> table = MakeTable();
  return table;
}

std::string ParamRow::Exact(const PlannerParams& p) const {
  switch (kind) {
    case ParamKind::kReal: {
      // The shortest decimal that reads back to the same double.
      const double v = p.*real;
      char buf[32];
      for (int digits = 15; digits <= 17; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, v);
        if (std::strtod(buf, nullptr) == v) break;
      }
      return buf;
    }
    case ParamKind::kInteger:
      return std::to_string(p.*integer);
    case ParamKind::kChoice:
      return choice->names[choice->get(p)];
  }
  return "";
}

std::string ParamRow::Short(const PlannerParams& p) const {
  return kind == ParamKind::kReal ? Number("%.6g", p.*real) : Exact(p);
}

bool ParamRow::Same(const PlannerParams& a, const PlannerParams& b) const {
  switch (kind) {
    case ParamKind::kReal:
      return a.*real == b.*real;
    case ParamKind::kInteger:
      return a.*integer == b.*integer;
    case ParamKind::kChoice:
      return choice->get(a) == choice->get(b);
  }
  return true;
}

bool ParamRow::IsDefault(const PlannerParams& p) const {
  static const PlannerParams kDefault;
  if (kind != ParamKind::kReal) return Same(p, kDefault);
  // Bit for bit: -0 is written, so that it reads back as -0.
  return std::memcmp(&(p.*real), &(kDefault.*real), sizeof(double)) == 0;
}

bool ParamRow::InRange(double v) const {
  const bool above = min_open ? v > min : v >= min;
  const bool below = max_open ? v < max : v <= max;
  return above && below;
}

std::string ParamRow::RangeMessage() const {
  const std::string name = "'" + std::string(key) + "' must be ";
  if (kind == ParamKind::kInteger)
    return name + "in " + Number("%g", min) + ".." + Number("%g", max);
  if (std::isinf(max)) return name + (min_open ? "> " : ">= ") + Number("%g", min);
  return name + "in " + (min_open ? "(" : "[") + Number("%g", min) + ", " + Number("%g", max) +
         (max_open ? ")" : "]");
}

std::string ParamRow::ChoiceList() const {
  std::string out;
  const size_t n = choice->names.size();
  for (size_t i = 0; i < n; ++i) {
    out += (i == 0 ? "" : i + 1 == n ? " or " : ", ") + std::string(choice->names[i]);
  }
  return out;
}

bool ParamRow::SetChoice(const std::string& name, PlannerParams* p) const {
  for (size_t i = 0; i < choice->names.size(); ++i) {
    if (name == choice->names[i]) {
      choice->set(p, static_cast<int>(i));
      return true;
    }
  }
  return false;
}

}  // namespace tendril
