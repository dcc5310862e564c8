#include "core/calibrate/excitation_plan.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "core/world/actuator_script.h"
#include "core/world/scenario.h"

namespace tendril {
namespace {

// Segment i's three tendons pulled as a bend turning around the backbone, `turns` times,
// growing from and shrinking back to straight.
void Circle(int segment, double amplitude, double turns, double phase, double tau, VecQ* a) {
  const double env = std::sin(M_PI * tau);
  for (int j = 0; j < 3; ++j) {
    (*a)[3 * segment + j] +=
        amplitude * env * std::cos(2 * M_PI * turns * tau + phase - 2 * M_PI * j / 3);
  }
}

// Segment i bent toward `phase` under the envelope, its distal tendons pulled with its own so
// the segments above it stay straight (tendon j of every segment sits at the same angle in the
// default routing): the arm above turns as one, not an S.
void Lean(int segment, int num_segments, double amplitude, double phase, double tau, VecQ* a) {
  const double env = std::sin(M_PI * tau);
  for (int j = 0; j < 3; ++j) {
    const double pull = amplitude * env * std::cos(phase - 2 * M_PI * j / 3);
    for (int k = segment; k < num_segments; ++k) (*a)[3 * k + j] += pull;
  }
}

}  // namespace

std::vector<ExcitationPattern> ExcitationPatterns(const std::string& set, int num_segments,
                                                  double A, int random_patterns,
                                                  unsigned long long seed) {
  std::vector<ExcitationPattern> out;
  const int n = 3 * num_segments;
  if (set == "train") {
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
    // Combined bends: one segment leaning while another goes around. On the straight arm the
    // tip sees only three combinations of the nine segment shapes, so routing errors that those
    // combinations do not show (a tendon's angle against its neighbours' distances) appear only
    // through the bends of the other segments (docs/CALIBRATION.md, An excitation plan).
    for (int i = 0; i < num_segments; ++i) {
      for (int k = 0; k < num_segments; ++k) {
        if (k == i) continue;
        const double phase = 2 * M_PI * (0.37 * i + 0.71 * k);
        out.push_back({"lean-s" + std::to_string(i + 1) + "-circle-s" + std::to_string(k + 1),
                       [i, k, A, phase, num_segments](double tau, VecQ* a) {
                         Lean(i, num_segments, A, phase, tau, a);
                         Circle(k, A, 2, 0, tau, a);
                       }});
      }
    }
  } else if (set == "validate") {
    std::mt19937_64 rng(seed * 7919 + 17);
    std::uniform_real_distribution<double> u(0, 1);
    for (int m = 0; m < random_patterns; ++m) {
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
    throw std::invalid_argument("unknown excitation pattern set '" + set + "' (train, validate)");
  }
  return out;
}

ExcitationPlan MakeExcitationPlan(const RobotModel& robot, const std::string& robot_ref,
                                  const ExcitationPlanOptions& o) {
  if (!(o.amplitude > 0 && o.pattern_seconds > 0 && o.period > 0)) {
    throw std::invalid_argument("excitation plan: amplitude, pattern time and period must be > 0");
  }
  ExcitationPlan plan;
  // A pull of A changes its own segment's length by about A (the distal tendons' also pass the
  // proximal segments, which the pattern keeps straight or bends less): keep it within 0.6 of
  // the smallest strain band, so the script's lengths stay inside the limits.
  double band = 1e9;
  for (const SegmentSpec& s : robot.segments) band = std::min(band, s.max_strain * s.normal_length);
  plan.amplitude = std::min(o.amplitude, 0.6 * band);
  // The fastest pull (a circle of two turns under its envelope, A (4 pi + pi) / T, on a distal
  // tendon that also follows a leaning segment, A pi / T) moves at most 0.8 of the tendon
  // speed limit.
  const double speed = robot.limits.tendon_speed;
  plan.pattern_seconds = std::max(o.pattern_seconds, plan.amplitude * 6 * M_PI / (0.8 * speed));
  plan.pattern_seconds = std::ceil(plan.pattern_seconds / o.period) * o.period;
  const std::vector<ExcitationPattern> patterns =
      ExcitationPatterns("train", robot.num_segments(), plan.amplitude);
  plan.patterns = static_cast<int>(patterns.size());
  const int n = 3 * robot.num_segments();
  const int per = static_cast<int>(std::lround(plan.pattern_seconds / o.period));

  // The script: the straight arm, then each pattern's rows. A row's label names the motion
  // that starts from it (the script's LabelAt gives the row in effect, whose motion to the next
  // row is under way), so the straight first row carries the first pattern's name and the last
  // row, from which nothing starts, none.
  ActuatorScript script;
  script.period = o.period;
  script.pulls.push_back(VecQ::Zero(n));
  for (const ExcitationPattern& p : patterns) {
    for (int k = 1; k <= per; ++k) {
      VecQ pulls = VecQ::Zero(n);
      p.add(static_cast<double>(k) / per, &pulls);
      script.pulls.push_back(pulls);
      script.labels.push_back(p.label);
    }
  }
  script.labels.push_back("");
  plan.duration = script.duration();

  std::ostringstream os;
  os.precision(10);
  os << "# An excitation plan for calibration data (docs/CALIBRATION.md, An excitation plan),\n"
     << "# written by tendril calibrate --plan: each tendon alone, each segment around a circle,\n"
     << "# pairs of segments, one segment leaning while another circles; amplitude "
     << plan.amplitude * 1e3 << " mm, " << plan.pattern_seconds << " s per pattern.\n"
     << "# Record it (--record) with the tracker on and calibrate from the file.\n";
  os << "name: excitation-" << robot.name << "\n";
  os << "description: calibration excitation plan for " << robot.name << "\n";
  os << "robot: " << robot_ref << "\n";
  os << "sim: {duration: " << plan.duration + 1 << "}\n";
  os << "target: {at_tip: true}\n";
  os << "obstacles: []\n";
  os << ActuatorScriptToYaml(script);
  plan.yaml = os.str();
  LoadScenarioFromYaml(plan.yaml, "calibrate --plan");  // throws what the reader refuses
  return plan;
}

}  // namespace tendril
