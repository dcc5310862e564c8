#include "core/guide/planning_space.h"

#include <algorithm>
#include <cmath>

#include "core/planner/planner.h"

namespace tendril {
namespace {

const double kSqrt3 = std::sqrt(3.0);
const double kSqrt2Over3 = std::sqrt(2.0 / 3.0);

// Bound of |dx/dl| (per unit norm of segment i's three tendon changes) for every backbone point,
// for tendons within [L - dl_max, L + dl_max] (docs/CONVENTIONS.md, Global guide: motion bound).
// With s the arc length, u the bending vector, kappa = |u|:
//   |ds| <= |dl| / sqrt(3);  |du| <= (sqrt(2/3) / (s d) + kappa / (sqrt(3) s)) |dl|
// (u = -2 / (3 s d) C (l - s), |C| = sqrt(3/2)); the arc's end moves by <= s^2/2 |du| + |ds|
// and turns by <= s |du| + kappa |ds|, which swings the rest of the arm, at most `beyond` long,
// by that angle times `beyond`. Points inside the segment move less than its end. kappa <=
// sqrt(2) dl_max / (s_min d) because |u| <= sqrt(2/3) |l - L| / (s d).
double TendonGroupBound(const SegmentSpec& spec, double dl_max, double beyond) {
  const double d = spec.tendon_radius;
  const double s_max = spec.normal_length + dl_max;
  const double s_min = spec.normal_length - dl_max;
  const double kappa_max = std::sqrt(2.0) * dl_max / (s_min * d);
  const double s_du = kSqrt2Over3 / d + kappa_max / kSqrt3;  // s |du| / |dl|
  const double end_motion = 0.5 * s_max * s_du + 1.0 / kSqrt3;
  const double end_turn = s_du + kappa_max / kSqrt3;
  return end_motion + beyond * end_turn;
}

}  // namespace

PlanningSpace::PlanningSpace(const RobotModel& model, const PlannerParams& params,
                             const VecQ& start, const PlanningSpaceOptions& options)
    : dof_(model.dof()), weights_(VecQ::Zero(model.dof())), reference_(start) {
  const int n = model.num_segments();
  // Tendon bounds first: they fix the longest arcs, which the base rotation bound needs.
  std::array<double, kMaxSegments> dl_max{};
  std::array<double, kMaxSegments> s_max{};
  for (int i = 0; i < n; ++i) {
    const SegmentSpec& spec = model.segments[i];
    const double zeta_l = StrainLimit(model, params, i) * spec.normal_length;
    dl_max[i] = zeta_l;
    for (int j = 0; j < 3; ++j)  // a start beyond the limit widens the box to contain it
      dl_max[i] = std::max(dl_max[i], std::abs(start[TendonIndex(i, j)] - spec.normal_length));
    s_max[i] = spec.normal_length + dl_max[i];
  }
  double reach = 0;  // the longest the backbone can be [m]
  for (int i = 0; i < n; ++i) reach += s_max[i];

  num_groups_ = 2 + n;
  group_bound_[kBaseTranslationGroup] = 1.0;
  // A base angle turns every point about a unit axis through the base origin: |dx| <= reach |da|
  // per angle, sqrt(3) reach for the three together.
  group_bound_[kBaseRotationGroup] = kSqrt3 * reach;
  double beyond = reach;
  for (int i = 0; i < n; ++i) {
    beyond -= s_max[i];
    group_bound_[GroupOfSegment(i)] = TendonGroupBound(model.segments[i], dl_max[i], beyond);
  }

  for (int b = 0; b < kBaseDof; ++b) {
    group_of_[b] = b < 3 ? kBaseTranslationGroup : kBaseRotationGroup;
    if (!options.plan_base || model.base_locked[b]) continue;
    const double range = b < 3 ? options.base_translation_range : options.base_rotation_range;
    if (range <= 0) continue;
    free_[num_free_] = b;
    lower_[num_free_] = start[b] - range;
    upper_[num_free_] = start[b] + range;
    ++num_free_;
  }
  for (int i = 0; i < n; ++i) {
    const SegmentSpec& spec = model.segments[i];
    const double zeta_l = StrainLimit(model, params, i) * spec.normal_length;
    for (int j = 0; j < 3; ++j) {
      const int idx = TendonIndex(i, j);
      group_of_[idx] = GroupOfSegment(i);
      free_[num_free_] = idx;
      lower_[num_free_] = std::min(spec.normal_length - zeta_l, start[idx]);
      upper_[num_free_] = std::max(spec.normal_length + zeta_l, start[idx]);
      ++num_free_;
    }
  }
  for (int k = 0; k < num_free_; ++k) weights_[free_[k]] = group_bound_[group_of_[free_[k]]];
}

double PlanningSpace::MotionBound(const VecQ& qa, const VecQ& qb) const {
  std::array<double, kMaxGroups> sq{};
  for (int k = 0; k < num_free_; ++k) {
    const int i = free_[k];
    const double d = qb[i] - qa[i];
    sq[group_of_[i]] += d * d;
  }
  double bound = 0;
  for (int g = 0; g < num_groups_; ++g) bound += group_bound_[g] * std::sqrt(sq[g]);
  return bound;
}

void PlanningSpace::Clamp(VecQ* q) const {
  for (int k = 0; k < num_free_; ++k) {
    const int i = free_[k];
    (*q)[i] = std::clamp((*q)[i], lower_[k], upper_[k]);
  }
}

bool PlanningSpace::Contains(const VecQ& q) const {
  for (int k = 0; k < num_free_; ++k) {
    const double v = q[free_[k]];
    if (v < lower_[k] || v > upper_[k]) return false;
  }
  return true;
}

}  // namespace tendril
