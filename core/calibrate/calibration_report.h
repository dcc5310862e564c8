// The calibration report (docs/CALIBRATION.md, Reading the report): as text, as JSON, and as the
// `calibration` block of the written robot file.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "core/calibrate/calibration_fit.h"

namespace tendril {

struct CalibrationReportInput {
  const CalibrationResult* result = nullptr;
  std::vector<std::string> train_files;
  std::vector<std::string> validate_files;
  const ResidualStats* validate_start = nullptr;  // null: no validation data
  const ResidualStats* validate = nullptr;
  size_t skipped_rows = 0;
  std::string date;  // UTC, ISO 8601
};

void WriteCalibrationText(const CalibrationReportInput& in, std::ostream& out);
void WriteCalibrationJson(const CalibrationReportInput& in, std::ostream& out);
// The robot file's `calibration:` block (YAML, figures in mm and degrees).
std::string CalibrationYamlBlock(const CalibrationReportInput& in);

}  // namespace tendril
