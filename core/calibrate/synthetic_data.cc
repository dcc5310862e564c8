#include "core/calibrate/synthetic_data.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <random>
#include <stdexcept>

#include "core/loop/realistic_plant.h"
#include "core/model/tendon_routing.h"

namespace tendril {
namespace {

struct Pattern {
  std::string label;
  std::function<void(double tau, VecQ* pulls)> at;  // tau in [0, 1]
};

// Segment i's three tendons pulled as a bend turning around the backbone, `turns` times,
// growing from and shrinking back to straight.
void Circle(int segment, double amplitude, double turns, double phase, double tau, VecQ* a) {
  const double env = std::sin(M_PI * tau);
  for (int j = 0; j < 3; ++j) {
    (*a)[3 * segment + j] +=
        amplitude * env * std::cos(2 * M_PI * turns * tau + phase - 2 * M_PI * j / 3);
  }
}

std::vector<Pattern> Patterns(const SyntheticOptions& o, int num_segments) {
  std::vector<Pattern> out;
  const double A = o.amplitude;
  const int n = 3 * num_segments;
  if (o.patterns == "train") {
    for (int t = 0; t < n; ++t) {
      out.push_back({"tendon-" + std::to_string(t + 1),
                     [t, A](double tau, VecQ* a) { (*a)[t] += A * std::sin(2 * M_PI * tau); }});
    }
    for (int i = 0; i < num_segments; ++i) {
      out.push_back({"circle-s" + std::to_string(i + 1),
                     [i, A](double tau, VecQ* a) { Circle(i, A, 2, 0, tau, a); }});
    }
    for (int i = 0; i < num_segments; ++i) {
      for (int k = i + 1; k < num_segments; ++k) {
        out.push_back({"pair-s" + std::to_string(i + 1) + "s" + std::to_string(k + 1),
                       [i, k, A](double tau, VecQ* a) {
                         Circle(i, 0.7 * A, 1, 0, tau, a);
                         Circle(k, 0.7 * A, 2, 1.0, tau, a);
                       }});
      }
    }
  } else if (o.patterns == "validate") {
    std::mt19937_64 rng(o.seed * 7919 + 17);
    std::uniform_real_distribution<double> u(0, 1);
    for (int m = 0; m < o.random_patterns; ++m) {
      std::vector<std::array<double, 3>> terms;  // per tendon: amplitude, frequency, phase
      for (int t = 0; t < n; ++t) {
        terms.push_back(
            {A * (0.3 + 0.5 * u(rng)), 1.0 + std::floor(3 * u(rng)), 2 * M_PI * u(rng)});
      }
      out.push_back({"mix-" + std::to_string(m + 1), [terms](double tau, VecQ* a) {
                       const double env = std::sin(M_PI * tau);
                       for (size_t t = 0; t < terms.size(); ++t) {
                         (*a)[static_cast<int>(t)] +=
                             terms[t][0] * env *
                             std::sin(2 * M_PI * terms[t][1] * tau + terms[t][2]);
                       }
                     }});
    }
  } else {
    throw std::invalid_argument("synthetic data: unknown pattern set '" + o.patterns +
                                "' (train, validate)");
  }
  return out;
}

}  // namespace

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
  for (const Pattern& p : Patterns(o, robot.num_segments())) {
    for (int k = 1; k <= steps; ++k) {
      target = VecQ::Zero(n);
      p.at(static_cast<double>(k) / steps, &target);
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
  out << ",tip_x,tip_y,tip_z\n";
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
    out << "\n";
  }
}

}  // namespace tendril
