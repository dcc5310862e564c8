# Fitting the robot model to tracked data: tendon routing, zero offsets, slack and the tracker's
# registration, with Ceres (docs/CALIBRATION.md).
find_package(Ceres REQUIRED)
tendril_layer(tendril_calibrate STATIC DEPS tendril_record EXTERNAL Ceres::ceres)
# Ceres' autodiff (Jet arithmetic in the cost functors) runs several times slower unless it is
# inlined: a sanitizer build compiles this library at -O2 over its -O1 (docs/ARCHITECTURE.md,
# Test stages).
if(TENDRIL_SANITIZE)
  target_compile_options(tendril_calibrate PRIVATE -O2)
endif()
