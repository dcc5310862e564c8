// Synthetic calibration data (docs/CALIBRATION.md, Synthetic data): a RealisticPlant whose
// plant_model carries the arm's true routing, zero offsets and slack is driven through labelled
// excitation patterns in actuator space; each sample is the motors' pulls (through the model's
// routing, as the encoders report them), the true tip marker in the tracker frame (the robot
// file's registration and marker offset taken as the truth) and the tip's tangent there, both
// with Gaussian noise.
#pragma once

#include <cmath>
#include <string>

#include "core/calibrate/calibration_data.h"
#include "core/model/robot_model.h"

namespace tendril {

struct SyntheticOptions {
  // "train": each tendon alone, each segment around a circle, pairs of segments;
  // "validate": smooth random mixtures of every tendon, labelled mix-1, mix-2, ...
  std::string patterns = "train";
  int random_patterns = 6;      // number of mixtures for "validate"
  double amplitude = 0.006;     // peak pull of a pattern per tendon [m]
  double pattern_seconds = 6;   // duration of each pattern [s]
  double sample_period = 0.05;  // time between rows [s]
  double step = 0.005;          // plant integration step [s]
  double noise = 0.0003;        // tracker noise, 1 sigma per axis [m]
  // The coil's axis with each row (a 5- or 6-DOF sensor along the tip's tangent), tilted by
  // `axis_noise` [rad, 1 sigma] about each of two axes across it; false: positions only.
  bool axis = true;
  double axis_noise = 0.2 * M_PI / 180;
  unsigned long long seed = 1;
};

// Drives `plant_robot`'s RealisticPlant (motors start at zero pull) and samples it. Throws
// std::invalid_argument for an unknown pattern set or a plant that does not start.
CalibrationData GenerateCalibrationData(const RobotModel& plant_robot,
                                        const SyntheticOptions& options);

// Writes `data` as a calibration CSV: timestamp, pattern_label, a1..an (mm), tip_x..tip_z (mm),
// and axis_x..axis_z when the rows have the coil's axis.
void WriteCalibrationCsv(const CalibrationData& data, const std::string& path);

}  // namespace tendril
