// Calibration data: actuator pulls and tracked tip positions, from CSV files or from Tendril's own
// recordings (docs/CALIBRATION.md, Data).
#pragma once

#include <string>
#include <vector>

#include "core/base/types.h"
#include "core/model/robot_model.h"

namespace tendril {

struct CalibrationRow {
  std::string origin;  // "file:line" (a recording: "file: cycle N")
  int line = 0;        // line in the CSV (1: the header), or the recorded cycle
  VecQ pulls;          // one per tendon, tendon order, positive shortens [m]
  Vec3 tip;            // tracked tip in the tracker's frame [m]
  // The tracked coil's axis (unit, tracker frame) where the data has it: a 5- or 6-DOF sensor
  // mounted along the tip's tangent (docs/CALIBRATION.md, Data).
  bool has_axis = false;
  Vec3 axis = Vec3::Zero();
  std::string label;  // pattern_label, or "" when the file has none
  double time = 0;    // timestamp column, or the row's index
};

struct CalibrationData {
  std::vector<std::string> files;
  std::vector<CalibrationRow> rows;
  std::vector<std::string> skipped;  // "file:line: why", one per row left out
  std::vector<int> skipped_lines;    // their lines
};

// Appends the rows of a CSV with a header line: `columns` name the actuator columns in tendon
// order (mm), `tip_x, tip_y, tip_z` the tracked tip (mm); `pattern_label` and `timestamp` are
// kept if present, and the coil's axis as `axis_x, axis_y, axis_z` or `q0, qx, qy, qz`
// (docs/CALIBRATION.md, Data). A row with a missing, unreadable or non-finite value is skipped and
// listed in `skipped`. Throws ConfigError "file:line: what" for a missing file, header or column.
// Without `need_tip` the tip columns may be absent (prediction); the rows' tips are then zero.
void ReadCalibrationCsv(const std::string& path, const std::vector<std::string>& columns,
                        CalibrationData* data, bool need_tip = true);

// Appends a recording of a prototype or emulated session: the encoders' q as pulls through the
// recording robot's routing, the measured tip (and coil axis, record type 12) back in the tracker
// frame, one row per `period` of session time (labels: the scenario part's name). `robot` is the
// model the session ran with. Throws ConfigError when the file cannot be read or does not match
// `robot`.
// The default `period` (`tendril calibrate --recording-period`) [s].
inline constexpr double kRecordingRowPeriod = 0.02;
void ReadCalibrationRecording(const std::string& path, const RobotModel& robot, double period,
                              CalibrationData* data);

// Refuses data a fit cannot use, with the reason (ConfigError): fewer rows than `min_rows`, or a
// tendon (named by `names[t]`) whose pulls span less than `min_range` [m].
void CheckCalibrationData(const CalibrationData& data, int num_tendons, size_t min_rows,
                          double min_range, const std::vector<std::string>& names);

}  // namespace tendril
