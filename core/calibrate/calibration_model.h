// The calibration's forward model (docs/CALIBRATION.md, The model), on any scalar type so that
// Ceres can differentiate it (the one place Tendril templates on the scalar: automatic
// derivatives). Actuator pulls -> slack dead band -> per segment the arc-length change and bend
// vector w = s u that make every tight tendon's routed length change match its pull -> the
// constant-curvature chain -> the tip marker -> the tracker frame. For doubles it agrees with
// LengthsFromPulls and UpdateKinematics (core/model), which the tests check.
#pragma once

#include <ceres/rotation.h>

#include <array>
#include <cmath>

#include "core/calibrate/calibration_params.h"
#include "core/model/kinematics.h"

namespace tendril {

namespace calibration_detail {

template <typename T>
T DeadBand(const T& e, const T& half_width) {
  if (e > half_width) return e - half_width;
  if (e < -half_width) return e + half_width;
  return T(0);
}

// sin(theta)/theta and (1 - cos theta)/theta^2 from theta^2, smooth through 0.
template <typename T>
void ArcFactors(const T& th2, T* f1, T* f2) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (th2 < 1e-8) {
    *f1 = T(1) - th2 / 6.0 + th2 * th2 / 120.0;
    *f2 = T(0.5) - th2 / 24.0 + th2 * th2 / 720.0;
  } else {
    const T th = sqrt(th2);
    *f1 = sin(th) / th;
    *f2 = (T(1) - cos(th)) / th2;
  }
}

}  // namespace calibration_detail

// The first stage: per segment its arc-length change `ds`, bend vector (`wx`, `wy`) from
// actuator pulls `pulls` [m]; `P(i)` gives parameter i of `layout`. Segment by segment from the
// base, its three tendons' routed lengths (less their passes through the segments below) give a
// 3 x 3 linear system. Returns false when a segment's tendons do not span its shape.
template <typename T, typename Params, typename Pulls>
bool ShapesFromPullsT(const CalibrationParams& layout, const Params& P, const Pulls& pulls, T* ds,
                      T* wx, T* wy) {
  using calibration_detail::DeadBand;
  using std::cos;
  using std::sin;
  const int n = layout.num_segments();
  for (int i = 0; i < n; ++i) {
    T M[3][3], rhs[3];
    for (int j = 0; j < 3; ++j) {
      const int t = 3 * i + j;
      rhs[j] = -DeadBand(T(pulls[t]) - P(layout.offset(t)), P(layout.slack(t)));
      for (int k = 0; k < i; ++k) {
        const T& b = P(layout.angle(t, k));
        rhs[j] -= ds[k] - P(layout.distance(t, k)) * (wx[k] * cos(b) + wy[k] * sin(b));
      }
      const T& b = P(layout.angle(t, i));
      M[j][0] = T(1);
      M[j][1] = -P(layout.distance(t, i)) * cos(b);
      M[j][2] = -P(layout.distance(t, i)) * sin(b);
    }
    // Cramer's rule on the 3 x 3 system M (ds, wx, wy) = rhs.
    auto det3 = [](const T(&a)[3][3]) {
      return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
             a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
             a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    };
    const T det = det3(M);
    if (!(det > 1e-12 || det < -1e-12)) return false;
    T x[3];
    for (int c = 0; c < 3; ++c) {
      T Mc[3][3];
      for (int r = 0; r < 3; ++r) {
        for (int q = 0; q < 3; ++q) Mc[r][q] = q == c ? rhs[r] : M[r][q];
      }
      x[c] = det3(Mc) / det;
    }
    ds[i] = x[0];
    wx[i] = x[1];
    wy[i] = x[2];
  }
  return true;
}

// The second stage: the constant-curvature chain of `n` segments of arc lengths `s` and bend
// vectors (`wx`, `wy`) from the base pose `base` [x, y, z, roll, pitch, yaw], the tip marker
// `marker` [m] beyond its end along the tangent, and world -> tracker through the registration
// (rotation vector `rv`, translation `tr`): the marker in the tracker frame [m] and, with `axis`,
// the tip's tangent there (unit).
template <typename T>
void TrackerTipFromShapesT(int n, const T* s, const T* wx, const T* wy, const T& marker,
                           const T rv[3], const T tr[3], const std::array<double, 6>& base,
                           T tip[3], T* axis = nullptr) {
  using calibration_detail::ArcFactors;
  // The chain: frame k's rotation R (row-major) and origin o, from the base pose.
  const Mat3 RB = BaseRotation(base[3], base[4], base[5]);
  T R[3][3], o[3];
  for (int r = 0; r < 3; ++r) {
    o[r] = T(base[r]);
    for (int c = 0; c < 3; ++c) R[r][c] = T(RB(r, c));
  }
  for (int i = 0; i < n; ++i) {
    T f1, f2;
    ArcFactors(wx[i] * wx[i] + wy[i] * wy[i], &f1, &f2);
    // Arc end p = s (wx f2, wy f2, f1); rotation exp([v]) with v = (-wy, wx, 0):
    // I + f1 [v] + f2 [v]^2 (docs/CONVENTIONS.md, Kinematics: segment transform).
    const T p[3] = {s[i] * wx[i] * f2, s[i] * wy[i] * f2, s[i] * f1};
    const T v[3] = {-wy[i], wx[i], T(0)};
    const T K[3][3] = {{T(0), -v[2], v[1]}, {v[2], T(0), -v[0]}, {-v[1], v[0], T(0)}};
    T A[3][3];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        T k2 = T(0);
        for (int q = 0; q < 3; ++q) k2 += K[r][q] * K[q][c];
        A[r][c] = (r == c ? T(1) : T(0)) + f1 * K[r][c] + f2 * k2;
      }
    }
    T Rn[3][3];
    for (int r = 0; r < 3; ++r) {
      o[r] += R[r][0] * p[0] + R[r][1] * p[1] + R[r][2] * p[2];
      for (int c = 0; c < 3; ++c)
        Rn[r][c] = R[r][0] * A[0][c] + R[r][1] * A[1][c] + R[r][2] * A[2][c];
    }
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) R[r][c] = Rn[r][c];
    }
  }
  // Marker along the tip tangent, then world -> tracker: x_tr = R_reg^T (x_w - t_reg).
  T world[3];
  for (int r = 0; r < 3; ++r) world[r] = o[r] + marker * R[r][2] - tr[r];
  const T minus_rv[3] = {-rv[0], -rv[1], -rv[2]};
  ceres::AngleAxisRotatePoint(minus_rv, world, tip);
  if (axis != nullptr) {
    const T tangent[3] = {R[0][2], R[1][2], R[2][2]};
    ceres::AngleAxisRotatePoint(minus_rv, tangent, axis);
  }
}

// Tip marker in the tracker frame [m] for actuator pulls `pulls` [m]: both stages. `P(i)` gives
// parameter i of `layout`; `base` is the robot's fixed base pose. With `axis`, also the tip's
// tangent (the tracker coil's axis, unit) in the tracker frame. Returns false when a segment's
// tendons do not span its shape.
template <typename T, typename Params, typename Pulls>
bool PredictTrackerTipT(const CalibrationParams& layout, const Params& P, const Pulls& pulls,
                        const std::array<double, 6>& base, T tip[3], T* axis = nullptr) {
  const int n = layout.num_segments();
  std::array<T, kMaxSegments> ds, wx, wy, s;
  if (!ShapesFromPullsT<T>(layout, P, pulls, ds.data(), wx.data(), wy.data())) return false;
  for (int i = 0; i < n; ++i) s[i] = P(layout.length(i)) + ds[i];
  const T rv[3] = {P(layout.rotation(0)), P(layout.rotation(1)), P(layout.rotation(2))};
  const T tr[3] = {P(layout.translation(0)), P(layout.translation(1)), P(layout.translation(2))};
  TrackerTipFromShapesT<T>(n, s.data(), wx.data(), wy.data(), P(layout.marker()), rv, tr, base, tip,
                           axis);
  return true;
}

// The same for plain values (prediction and the report).
inline bool PredictTrackerTip(const CalibrationParams& layout, const std::vector<double>& values,
                              const VecQ& pulls, const std::array<double, 6>& base, Vec3* tip,
                              Vec3* axis = nullptr) {
  double out[3], ax[3];
  auto P = [&](int i) -> const double& { return values[i]; };
  if (!PredictTrackerTipT<double>(layout, P, pulls, base, out, axis ? ax : nullptr)) return false;
  *tip = Vec3(out[0], out[1], out[2]);
  if (axis != nullptr) *axis = Vec3(ax[0], ax[1], ax[2]);
  return true;
}

}  // namespace tendril
