// Excitation patterns for calibration data (docs/CALIBRATION.md, An excitation plan): each
// tendon alone, each segment around a circle, pairs of segments; and the scenario that plays
// them on an arm (`tendril calibrate --plan`) through an actuator script (core/world).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/base/types.h"
#include "core/model/robot_model.h"

namespace tendril {

struct ExcitationPattern {
  std::string label;                                 // "tendon-1", "circle-s2", "pair-s1s3"
  std::function<void(double tau, VecQ* pulls)> add;  // adds its pulls [m] at tau in [0, 1]
};

// "train": each tendon alone (a full sine of `amplitude`), each segment's circle (two turns),
// pairs of segments (one and two turns, 0.7 of it), and every segment leaning (its distal
// tendons following, so the arm above stays straight) while each other segment circles;
// "validate": `random_patterns` smooth random
// mixtures of every tendon from `seed`. Every pattern starts and ends at zero pull. Throws
// std::invalid_argument for another set name.
std::vector<ExcitationPattern> ExcitationPatterns(const std::string& set, int num_segments,
                                                  double amplitude, int random_patterns = 6,
                                                  unsigned long long seed = 1);

struct ExcitationPlanOptions {
  double amplitude = 0.012;    // peak pull [m]; lowered to fit the arm's strain limits
  double pattern_seconds = 6;  // per pattern [s]; raised so no pull outruns the tendon speed
  double period = 0.05;        // time between script rows [s]
};

struct ExcitationPlan {
  std::string yaml;            // the scenario file's text
  double amplitude = 0;        // as used [m]
  double pattern_seconds = 0;  // as used [s]
  int patterns = 0;
  double duration = 0;  // of the script [s]
};

// The scenario for `robot` (named in the file as `robot_ref`): the straight arm, no obstacles,
// the train patterns as a script, a duration one second past its end. The text is loaded back
// before it is returned, so a plan that the scenario reader refuses throws its ConfigError.
ExcitationPlan MakeExcitationPlan(const RobotModel& robot, const std::string& robot_ref,
                                  const ExcitationPlanOptions& options);

}  // namespace tendril
