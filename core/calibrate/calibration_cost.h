// One calibration row's residual and its derivatives, for Ceres (docs/CALIBRATION.md, The
// solver): the predicted minus measured tip, then (rows with the coil's axis) axis, in the tracker
// frame, each in standard deviations of the tracker's noise (`per_m`, `per_rad`: 1 / sigma). Every
// scalar parameter of the layout is its own parameter block of size 1.
#pragma once

#include <ceres/ceres.h>

#include <array>

#include "core/calibrate/calibration_data.h"
#include "core/calibrate/calibration_params.h"

namespace tendril {

// The residual with derivatives in two stages: the segments' shapes and their derivatives with
// respect to every parameter analytically (a 3 x 3 solve per segment), then the kinematic chain
// with automatic derivatives on the 3 n shape values and 7 registration and marker parameters
// alone, and the chain rule between. Arms of up to kMaxChainSegments; longer ones get the
// reference below. The layout and row must outlive the cost.
ceres::CostFunction* MakeRowCost(const CalibrationParams* layout, const CalibrationRow* row,
                                 const std::array<double, 6>& base, double per_m, double per_rad);
inline constexpr int kMaxChainSegments = 4;

// The same residual with automatic derivatives through the whole model (every parameter a lane
// of Ceres' Jet, in strides of 8): the reference the two-stage cost is tested against.
ceres::CostFunction* MakeAutoDiffRowCost(const CalibrationParams* layout, const CalibrationRow* row,
                                         const std::array<double, 6>& base, double per_m,
                                         double per_rad);

}  // namespace tendril
