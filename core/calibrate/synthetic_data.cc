#include "core/calibrate/synthetic_data.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <random>
#include <stdexcept>

#include "core/calibrate/excitation_plan.h"
#include "core/loop/realistic_plant.h"
#include "core/model/tendon_routing.h"

namespace tendril {

CalibrationData GenerateCalibrationData(const RobotModel& robot, const SyntheticOptions& o) {
  const int n = 3 * robot.num_segments();
  VecQ zero = VecQ::Zero(n);
  VecQ q0;
  if (!LengthsFromPulls(robot, robot.routing, zero, false, robot.NeutralQ(), &q0)) {
    throw std::invalid_argument("synthetic data: the model's routing is degenerate");
  }
  RealisticPlant plant(robot, q0);
  std::string error;
  if (!plant.Start(&error)) throw std::invalid_argument("synthetic data: " + error);
  const Iso3 to_tracker = robot.tracker.tracker_to_base.inverse();
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> noise(0, 1);
  CalibrationData data;
  data.files.push_back("synthetic:" + o.patterns);
  const int steps = static_cast<int>(std::round(o.pattern_seconds / o.step));
  const int every = std::max(1, static_cast<int>(std::round(o.sample_period / o.step)));
  double time = 0;
  VecQ target, q_target, qdot;
  if (o.patterns != "train" && o.patterns != "validate") {
    throw std::invalid_argument("synthetic data: unknown pattern set '" + o.patterns +
                                "' (train, validate)");
  }
  for (const ExcitationPattern& p : ExcitationPatterns(o.patterns, robot.num_segments(),
                                                       o.amplitude, o.random_patterns, o.seed)) {
    for (int k = 1; k <= steps; ++k) {
      target = VecQ::Zero(n);
      p.add(static_cast<double>(k) / steps, &target);
      LengthsFromPulls(robot, robot.routing, target, false, q0, &q_target);
      qdot = (q_target - plant.motor_q()) / o.step;
      plant.Command(qdot, o.step);
      time += o.step;
      if (k % every != 0) continue;
      CalibrationRow row;
      row.origin = "synthetic:" + p.label + ":" + std::to_string(k);
      PullsFromLengths(robot, robot.routing, plant.motor_q(), &row.pulls);
      const Vec3 marker =
          plant.body().tip() + robot.tracker.tip_marker_offset * plant.body().tip_axis();
      row.tip = to_tracker * marker;
      for (int a = 0; a < 3; ++a) row.tip[a] += o.noise * noise(rng);
      if (o.axis) {
        const Vec3 axis = to_tracker.linear() * plant.body().tip_axis();
        const Vec3 across = axis.unitOrthogonal();
        row.axis = (axis + o.axis_noise * noise(rng) * across +
                    o.axis_noise * noise(rng) * axis.cross(across))
                       .normalized();
        row.has_axis = true;
      }
      row.label = p.label;
      row.time = time;
      data.rows.push_back(std::move(row));
    }
  }
  return data;
}

void WriteCalibrationCsv(const CalibrationData& data, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::invalid_argument(path + ": cannot write");
  const int n = data.rows.empty() ? 0 : static_cast<int>(data.rows[0].pulls.size());
  out << "timestamp,pattern_label";
  for (int t = 0; t < n; ++t) out << ",a" << t + 1;
  const bool axis = !data.rows.empty() && data.rows[0].has_axis;
  out << ",tip_x,tip_y,tip_z" << (axis ? ",axis_x,axis_y,axis_z" : "") << "\n";
  char buf[64];
  for (const CalibrationRow& r : data.rows) {
    std::snprintf(buf, sizeof(buf), "%.4f", r.time);
    out << buf << "," << r.label;
    for (int t = 0; t < n; ++t) {
      std::snprintf(buf, sizeof(buf), ",%.6f", r.pulls[t] * 1e3);
      out << buf;
    }
    for (int a = 0; a < 3; ++a) {
      std::snprintf(buf, sizeof(buf), ",%.6f", r.tip[a] * 1e3);
      out << buf;
    }
    for (int a = 0; axis && a < 3; ++a) {
      std::snprintf(buf, sizeof(buf), ",%.7f", r.axis[a]);
      out << buf;
    }
    out << "\n";
  }
}

}  // namespace tendril
