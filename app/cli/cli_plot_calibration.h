// `tendril plot --calibration CAL.yaml --data DATA.csv --columns C1,...,Cn --out F.png` (or
// `--data SESSION.trec`, a recording, read through the robot it ran with): the
// calibrated model's tip against the measured one per row (F.png) and the residual per row, one
// series per pattern label (F-residuals.png) (docs/CALIBRATION.md, Reading the report).
#pragma once

#include <string>

namespace tendril::app {

struct CalibrationPlotOptions {
  std::string robot;    // the calibrated robot file
  std::string data;     // a calibration CSV with tips, or a recording
  std::string columns;  // the CSV's actuator columns
  std::string out;      // F.png; the residuals go to F-residuals.png
  std::string csv;      // also the series as CSV (optional)
  int width = 1200, height = 800;
};

// Exit code (core/base/exit_codes.h); errors on stderr as "tendril plot: ...".
int PlotCalibration(const CalibrationPlotOptions& options);

}  // namespace tendril::app
