# Fitting the robot model to tracked data: tendon routing, zero offsets, slack and the tracker's
# registration, with Ceres (docs/CALIBRATION.md).
find_package(Ceres REQUIRED)
tendril_layer(tendril_calibrate STATIC DEPS tendril_record EXTERNAL Ceres::ceres)
