// Fitting the calibration parameters to data with Ceres (docs/CALIBRATION.md, The solver):
// identifiability analysis at the start, a rigid registration to start from, Levenberg-Marquardt
// with a Huber loss, bounds and weak priors from the start file, standard deviations from the
// data's covariance and which parameters the data identifies.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/calibrate/calibration_data.h"
#include "core/calibrate/calibration_params.h"

namespace tendril {

struct CalibrationOptions {
  double huber_mm = 1.0;  // Huber loss scale on a row's tip residual (and axis residual) [mm]
  // The tracker's noise, 1 sigma per component: the tip [mm] and the coil's axis across itself
  // [deg]. Their ratio weighs a row's axis residual against its tip residual (an axis off by
  // axis_sigma_deg counts as much as a tip off by tip_sigma_mm); the defaults are about the
  // Aurora's (docs/CALIBRATION.md, The solver).
  double tip_sigma_mm = 0.3;
  double axis_sigma_deg = 0.2;
  int max_iterations = 200;  // Levenberg-Marquardt iterations
  // A parameter whose Jacobian column, normalised, lies within this distance of the span of the
  // columns kept before it is held at its start (not identifiable from this data).
  double identifiability = 1e-4;
  bool fit_slack = true;  // false: slack held at the start
  // Scale of the priors around the start (1: as docs/CALIBRATION.md, Parameters; 0: none).
  double prior_weight = 1.0;
  // A fitted parameter counts as identified by the data when three of its standard deviations
  // (from the data alone) are within these [m, rad]: the recovery target.
  double identified_length = 0.0001;
  double identified_angle = 0.5 * M_PI / 180;
};

struct HeldParam {
  int index = 0;
  std::string reason;
};

// Tip residuals of a data set under a model: per row |measured - predicted| [m] and the vector.
struct ResidualStats {
  size_t rows = 0;
  double rmse = 0;                   // sqrt(mean |r|^2) [m]
  double rmse_mean_removed = 0;      // the same after subtracting the mean residual vector [m]
  double p50 = 0, p95 = 0, max = 0;  // of |r| [m]
  struct Pattern {
    std::string label;
    size_t rows = 0;
    double rmse = 0;  // [m]
  };
  std::vector<Pattern> worst;   // patterns by label, worst first (at most 5)
  std::vector<Vec3> residual;   // measured - predicted per row, tracker frame [m]
  std::vector<Vec3> predicted;  // model tip per row, tracker frame [m]
  // measured - predicted coil axis per row (unit vectors, tracker frame); zero without one
  std::vector<Vec3> axis_residual;
  // The coil's axis, over the rows that have it: the angle between measured and predicted.
  size_t axis_rows = 0;
  double axis_rmse = 0, axis_max = 0;  // [rad]
};

struct CalibrationResult {
  // Both parameter sets at `start`'s values, `model` start itself; the rest empty.
  explicit CalibrationResult(const RobotModel& start_robot)
      : start(start_robot), fitted(start_robot), model(start_robot) {}

  CalibrationParams start;
  CalibrationParams fitted;
  // Per parameter, from the data alone (the priors left out), scaled by the residuals'
  // variance; NaN when held or not estimable.
  std::vector<double> stddev;
  std::vector<bool> identified;  // fitted, and 3 stddev within the options' target
  double identified_length = 0, identified_angle = 0;  // that target [m, rad]
  std::vector<HeldParam> held;
  // The fitted residuals' spread in the tracker's noise (--tip-noise, --axis-noise): about 1
  // when the model explains the data; well above, it misses more than the noise (compliance,
  // sag, a wrong noise figure). The standard deviations are scaled by it.
  double residual_spread = 0;
  double tip_sigma_mm = 0, axis_sigma_deg = 0;  // the noise figures the fit was weighed by
  int iterations = 0;
  double fit_seconds = 0;
  std::string solver_report;  // Ceres' one-line summary
  bool converged = false;
  ResidualStats train_start;  // the start model on the training data
  ResidualStats train;
  RobotModel model;  // the start robot with the fitted values
};

// Fits `start`'s parameters to `data` (at least one row per ... checked by CheckCalibrationData).
CalibrationResult FitCalibration(const RobotModel& start, const CalibrationData& data,
                                 const CalibrationOptions& options = {});

// The residuals of `data` under `params` (rows the model cannot evaluate count as NaN-free zeros
// and are not expected: tendons that span every segment's shape).
ResidualStats EvaluateResiduals(const CalibrationParams& params, const RobotModel& robot,
                                const CalibrationData& data);

}  // namespace tendril
