#include "core/calibrate/calibration_cost.h"

#include <ceres/dynamic_autodiff_cost_function.h>
#include <ceres/jet.h>

#include <Eigen/Dense>
#include <cmath>

#include "core/calibrate/calibration_model.h"

namespace tendril {
namespace {

// The residual of one row from its prediction (tip, and axis where the row has one).
template <typename T>
void RowResidual(const CalibrationRow& row, double per_m, double per_rad, const T tip[3],
                 const T axis[3], T* r) {
  for (int k = 0; k < 3; ++k) r[k] = (tip[k] - row.tip[k]) * per_m;
  if (row.has_axis) {
    for (int k = 0; k < 3; ++k) r[3 + k] = (axis[k] - row.axis[k]) * per_rad;
  }
}

// The whole model on Ceres' Jet (MakeAutoDiffRowCost).
struct RowCost {
  const CalibrationParams* layout;
  const CalibrationRow* row;
  std::array<double, 6> base;
  double per_m, per_rad;
  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    auto P = [&](int i) -> const T& { return p[i][0]; };
    T tip[3], axis[3];
    if (!PredictTrackerTipT<T>(*layout, P, row->pulls, base, tip, row->has_axis ? axis : nullptr)) {
      return false;
    }
    RowResidual(*row, per_m, per_rad, tip, axis, r);
    return true;
  }
};

// d(ds_i, wx_i, wy_i) / d(parameter): row 3 i + c of `D` for segment i, a column per parameter,
// at the bend vectors `wx`, `wy` that ShapesFromPullsT gave (the arc-length changes do not enter).
// Differentiating segment i's system M x_i = rhs (calibration_model.h) gives M dx_i = d rhs - (dM)
// x_i, where rhs holds the dead band of each tendon's pull and its passes through the segments
// below (through their dx_k).
template <typename Params>
void ShapeJacobian(const CalibrationParams& L, const Params& P, const VecQ& pulls, const double* wx,
                   const double* wy, Eigen::MatrixXd* D) {
  const int n = L.num_segments();
  D->setZero(3 * n, L.size());
  for (int i = 0; i < n; ++i) {
    Eigen::Matrix3d M;
    for (int j = 0; j < 3; ++j) {
      const int t = 3 * i + j;
      auto g = D->row(3 * i + j);
      // rhs_j = -DeadBand(pull - offset, slack): outside the band its slope is 1.
      const double e = pulls[t] - P(L.offset(t)), h = P(L.slack(t));
      if (e > h || e < -h) {
        g(L.offset(t)) += 1;
        g(L.slack(t)) += e > h ? 1 : -1;
      }
      // A pass through segment k (k < i) or its own segment (k = i): the length there is
      // ds_k - d (wx_k cos b + wy_k sin b); a pass sits on the right-hand side, the own segment's
      // in M, whose derivative moves to the right with the opposite sign: the same terms.
      for (int k = 0; k <= i; ++k) {
        const double b = P(L.angle(t, k)), d = P(L.distance(t, k));
        const double c = std::cos(b), s = std::sin(b);
        if (k < i) {
          g += -D->row(3 * k) + d * c * D->row(3 * k + 1) + d * s * D->row(3 * k + 2);
        } else {
          M.row(j) << 1, -d * c, -d * s;
        }
        g(L.distance(t, k)) += wx[k] * c + wy[k] * s;
        g(L.angle(t, k)) += d * (wy[k] * c - wx[k] * s);
      }
    }
    const Eigen::Matrix3d Minv = M.inverse();
    for (int col = 0; col < L.size(); ++col) {
      const Eigen::Vector3d g = D->block<3, 1>(3 * i, col);
      D->block<3, 1>(3 * i, col) = Minv * g;
    }
  }
}

// N = 3 n + 7 lanes: each segment's arc length and bend vector, the marker, the registration's
// rotation vector and translation (MakeRowCost).
template <int N>
class TwoStageRowCost final : public ceres::CostFunction {
 public:
  TwoStageRowCost(const CalibrationParams* layout, const CalibrationRow* row,
                  const std::array<double, 6>& base, double per_m, double per_rad)
      : layout_(layout), row_(row), base_(base), per_m_(per_m), per_rad_(per_rad) {
    set_num_residuals(row->has_axis ? 6 : 3);
    for (int i = 0; i < layout->size(); ++i) mutable_parameter_block_sizes()->push_back(1);
  }

  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    using J = ceres::Jet<double, N>;
    const CalibrationParams& L = *layout_;
    const int n = L.num_segments();
    auto P = [&](int i) -> const double& { return p[i][0]; };
    if (jacobians == nullptr) {  // the residual alone (the solver's trial steps): on doubles
      double tip[3], axis[3];
      if (!PredictTrackerTipT<double>(L, P, row_->pulls, base_, tip,
                                      row_->has_axis ? axis : nullptr)) {
        return false;
      }
      RowResidual(*row_, per_m_, per_rad_, tip, axis, residuals);
      return true;
    }
    double ds[kMaxChainSegments], wx[kMaxChainSegments], wy[kMaxChainSegments];
    if (!ShapesFromPullsT<double>(L, P, row_->pulls, ds, wx, wy)) return false;
    J s[kMaxChainSegments], jwx[kMaxChainSegments], jwy[kMaxChainSegments];
    for (int i = 0; i < n; ++i) {
      s[i] = J(P(L.length(i)) + ds[i], 3 * i);
      jwx[i] = J(wx[i], 3 * i + 1);
      jwy[i] = J(wy[i], 3 * i + 2);
    }
    const int m = 3 * n;  // the first direct lane
    const J marker(P(L.marker()), m);
    J rv[3], tr[3];
    for (int a = 0; a < 3; ++a) {
      rv[a] = J(P(L.rotation(a)), m + 1 + a);
      tr[a] = J(P(L.translation(a)), m + 4 + a);
    }
    J tip[3], axis[3], r[6];
    TrackerTipFromShapesT<J>(n, s, jwx, jwy, marker, rv, tr, base_, tip,
                             row_->has_axis ? axis : nullptr);
    RowResidual(*row_, per_m_, per_rad_, tip, axis, r);
    const int nr = num_residuals();
    for (int k = 0; k < nr; ++k) residuals[k] = r[k].a;

    // The chain rule: d r / d parameter = (d r / d shapes) (d shapes / d parameter), plus the
    // direct lanes (a segment's length is its arc length's lane).
    Eigen::MatrixXd D;
    ShapeJacobian(L, P, row_->pulls, wx, wy, &D);
    for (int i = 0; i < L.size(); ++i) {
      if (jacobians[i] == nullptr) continue;
      const ParamInfo& info = L.info()[i];
      int lane = -1;
      switch (info.kind) {
        case ParamKind::kLength:
          lane = 3 * info.segment;
          break;
        case ParamKind::kMarker:
          lane = m;
          break;
        case ParamKind::kRotation:
          lane = m + 1 + (i - L.rotation(0));
          break;
        case ParamKind::kTranslation:
          lane = m + 4 + (i - L.translation(0));
          break;
        default:
          break;
      }
      for (int k = 0; k < nr; ++k) {
        double v = lane >= 0 ? r[k].v[lane] : 0.0;
        for (int c = 0; c < m; ++c) v += r[k].v[c] * D(c, i);
        jacobians[i][k] = v;
      }
    }
    return true;
  }

 private:
  const CalibrationParams* layout_;
  const CalibrationRow* row_;
  std::array<double, 6> base_;
  double per_m_, per_rad_;
};

}  // namespace

ceres::CostFunction* MakeAutoDiffRowCost(const CalibrationParams* layout, const CalibrationRow* row,
                                         const std::array<double, 6>& base, double per_m,
                                         double per_rad) {
  auto* cost = new ceres::DynamicAutoDiffCostFunction<RowCost, 8>(
      new RowCost{layout, row, base, per_m, per_rad});
  for (int i = 0; i < layout->size(); ++i) cost->AddParameterBlock(1);
  cost->SetNumResiduals(row->has_axis ? 6 : 3);
  return cost;
}

ceres::CostFunction* MakeRowCost(const CalibrationParams* layout, const CalibrationRow* row,
                                 const std::array<double, 6>& base, double per_m, double per_rad) {
  static_assert(kMaxChainSegments == 4, "one instantiation per arm length below");
  switch (layout->num_segments()) {
    case 1:
      return new TwoStageRowCost<10>(layout, row, base, per_m, per_rad);
    case 2:
      return new TwoStageRowCost<13>(layout, row, base, per_m, per_rad);
    case 3:
      return new TwoStageRowCost<16>(layout, row, base, per_m, per_rad);
    case 4:
      return new TwoStageRowCost<19>(layout, row, base, per_m, per_rad);
    default:
      return MakeAutoDiffRowCost(layout, row, base, per_m, per_rad);
  }
}

}  // namespace tendril
