#include "core/record/figures.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "core/base/overloaded.h"
#include "core/loop/run_metrics.h"
#include "core/model/kinematics.h"

namespace tendril {
namespace {

constexpr unsigned kPalette[] = {0xFF2828D6, 0xFFB4771F, 0xFF2CA02C, 0xFF0E7FFF, 0xFFBD6794,
                                 0xFF4B568C, 0xFFC27FE3, 0xFF7F7F7F, 0xFF22BDBC};

}  // namespace

unsigned PlotColor(size_t i) {
  constexpr size_t n = sizeof(kPalette) / sizeof(kPalette[0]);
  if (i < n) return kPalette[i];
  // HSV (value 0.62, saturation 0.85) to RGB: channel k from (k + 6 h) mod 6.
  const double h = std::fmod(static_cast<double>(i - n) * 0.618034, 1.0) * 6;
  const double v = 0.62, s = 0.85;
  unsigned c = 0xFF000000u;
  for (int ch = 0; ch < 3; ++ch) {  // R, G, B: offsets 5, 3, 1
    const double k = std::fmod(5 - 2 * ch + h, 6.0);
    const double x = v - v * s * std::max(0.0, std::min({k, 4 - k, 1.0}));
    c |= static_cast<unsigned>(std::lround(x * 255)) << (8 * ch);
  }
  return c;
}

namespace {

size_t Stride(size_t n, int max_points) {
  return std::max<size_t>(1, (n + max_points - 1) / std::max(1, max_points));
}

}  // namespace

bool ParseFigure(const std::string& name, Figure* f) {
  if (name == "distances")
    *f = Figure::kDistances;
  else if (name == "strains")
    *f = Figure::kStrains;
  else if (name == "tip")
    *f = Figure::kTip;
  else
    return false;
  return true;
}

namespace {

// Every obstacle id of the recording, increasing, and the obstacles of the sampled cycles.
std::vector<int> ObstacleIds(const Recording& rec, size_t stride,
                             std::vector<std::vector<WorldObstacle>>* sampled) {
  std::vector<int> ids;
  for (size_t i = 0; i < rec.cycles.size(); i += stride) {
    sampled->push_back(rec.ObstaclesAt(i));
    for (const WorldObstacle& o : sampled->back()) {
      if (std::find(ids.begin(), ids.end(), o.id) == ids.end()) ids.push_back(o.id);
    }
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

// Fig. 6b: closest distance from each obstacle to the arm's body (backbone) and to the target,
// centre distances as in the paper (a non-sphere's from its frame's origin), with the
// influence distance rho0 marked. Every obstacle of every kind, named by its id as the GUI
// names it ("obstacle <id + 1>").
PlotSpec DistancesFigure(const Recording& rec, const RobotModel& robot, size_t stride) {
  PlotSpec p;
  const size_t n = rec.cycles.size();
  KinematicsWorkspace kin;
  p.title = "Obstacle distances (Fig. 6b)";
  p.x_label = "time [s]";
  p.y_label = "distance [m]";
  std::vector<std::vector<WorldObstacle>> sampled;
  const std::vector<int> ids = ObstacleIds(rec, stride, &sampled);
  const size_t nobs = ids.size();
  for (size_t b = 0; b < nobs; ++b) {
    const std::string tag = nobs > 1 ? " " + std::to_string(ids[b] + 1) : "";
    PlotSeries body{"obstacle" + tag + " to body", {}, {}, PlotColor(2 * b), false};
    PlotSeries target{"obstacle" + tag + " to target", {}, {}, PlotColor(2 * b + 1), true};
    for (size_t i = 0, k = 0; i < n; i += stride, ++k) {
      const RecordedCycle& c = rec.cycles[i];
      const auto o = std::find_if(sampled[k].begin(), sampled[k].end(),
                                  [&](const WorldObstacle& w) { return w.id == ids[b]; });
      if (o == sampled[k].end()) continue;
      UpdateKinematics(robot, c.q, &kin);
      const Obstacle centre{o->center, 0, o->id};
      body.x.push_back(c.time);
      body.y.push_back(BodyObstacleDistance(robot, kin, centre).backbone);
      target.x.push_back(c.time);
      target.y.push_back((o->center - c.target).norm());
    }
    p.series.push_back(std::move(body));
    p.series.push_back(std::move(target));
  }
  return p;
}

// Every tendon's strain (l - L) / (zeta L) with the limits at +-1.
PlotSpec StrainsFigure(const Recording& rec, const RobotModel& robot, size_t stride) {
  PlotSpec p;
  const size_t n = rec.cycles.size();
  p.title = "Tendon strain against the limits";
  p.x_label = "time [s]";
  p.y_label = "(l - L) / (zeta L)";
  for (int s = 0; s < robot.num_segments(); ++s) {
    const SegmentSpec& spec = robot.segments[s];
    for (int j = 0; j < 3; ++j) {
      PlotSeries ser{"l" + std::to_string(s + 1) + std::to_string(j + 1),
                     {},
                     {},
                     PlotColor(3 * s + j),
                     j == 2};
      for (size_t i = 0; i < n; i += stride) {
        const RecordedCycle& c = rec.cycles[i];
        ser.x.push_back(c.time);
        ser.y.push_back((c.q[TendonIndex(s, j)] - spec.normal_length) /
                        (spec.max_strain * spec.normal_length));
      }
      p.series.push_back(std::move(ser));
    }
  }
  p.references = {{1.0, "limit +"}, {-1.0, "limit -"}};
  return p;
}

// Fig. 6a seen from above: the tip's path against the target's, in the horizontal plane, with
// the obstacles where they started.
PlotSpec TipFigure(const Recording& rec, size_t stride) {
  PlotSpec p;
  const size_t n = rec.cycles.size();
  p.title = "Tip path against the target path (top view)";
  p.x_label = "x [m]";
  p.y_label = "y [m]";
  p.equal_aspect = true;
  PlotSeries target{"target", {}, {}, 0xFFB4771F, true};
  PlotSeries tip{"tip", {}, {}, 0xFF2828D6, false};
  for (size_t i = 0; i < n; i += stride) {
    const RecordedCycle& c = rec.cycles[i];
    target.x.push_back(c.target.x());
    target.y.push_back(c.target.y());
    tip.x.push_back(c.tip.x());
    tip.y.push_back(c.tip.y());
  }
  p.series = {std::move(target), std::move(tip)};
  if (n) {
    // Where each obstacle started, seen from above: a sphere's outline, another kind's
    // planning sphere when its shape is known, else a cross at its frame's origin.
    const std::vector<WorldObstacle> start = rec.ObstaclesAt(0);
    for (size_t b = 0; b < start.size(); ++b) {
      const WorldObstacle& w = start[b];
      // Known when the record holds the whole shape (not a mesh's or point set's file).
      const bool known = std::visit(
          Overloaded{[](const SphereShape&) { return true; },
                     [](const CapsuleShape&) { return true; }, [](const BoxShape&) { return true; },
                     [](const MeshShape&) { return false; },
                     [](const PointSetShape&) { return false; }},
          w.shape);
      const Obstacle o = known ? w.PlanningSphere(w.time) : Obstacle{w.center, 0.005, w.id};
      PlotSeries ring{b == 0 ? "obstacle (start)" : "", {}, {}, 0xFF202020, false};
      if (known) {
        for (int k = 0; k <= 48; ++k) {
          const double a = 2 * M_PI * k / 48;
          ring.x.push_back(o.center.x() + o.radius * std::cos(a));
          ring.y.push_back(o.center.y() + o.radius * std::sin(a));
        }
      } else {
        for (const double s : {-1.0, 1.0, 0.0, 0.0, 0.0}) {
          ring.x.push_back(o.center.x() + s * o.radius);
          ring.y.push_back(o.center.y());
        }
        ring.y.back() += o.radius;
        ring.y[ring.y.size() - 2] -= o.radius;
      }
      p.series.push_back(std::move(ring));
    }
  }
  return p;
}

}  // namespace

PlotSpec MakeFigure(const Recording& rec, const RobotModel& robot, Figure figure, int max_points) {
  const size_t stride = Stride(rec.cycles.size(), max_points);
  switch (figure) {
    case Figure::kDistances:
      return DistancesFigure(rec, robot, stride);
    case Figure::kStrains:
      return StrainsFigure(rec, robot, stride);
    case Figure::kTip:
      return TipFigure(rec, stride);
  }
  return PlotSpec();
}

bool WritePlotCsv(const PlotSpec& plot, const std::string& path, std::string* error) {
  std::ofstream out(path);
  if (!out) {
    if (error) *error = path + ": cannot write CSV";
    return false;
  }
  size_t rows = 0;
  for (size_t i = 0; i < plot.series.size(); ++i) {
    const std::string name =
        plot.series[i].label.empty() ? "series" + std::to_string(i + 1) : plot.series[i].label;
    out << (i ? "," : "") << '"' << name << " x\",\"" << name << " y\"";
    rows = std::max(rows, plot.series[i].x.size());
  }
  out << "\n";
  out.precision(9);
  for (size_t r = 0; r < rows; ++r) {
    for (size_t i = 0; i < plot.series.size(); ++i) {
      const PlotSeries& s = plot.series[i];
      if (i) out << ",";
      if (r < s.x.size())
        out << s.x[r] << "," << s.y[r];
      else
        out << ",";
    }
    out << "\n";
  }
  return static_cast<bool>(out);
}

std::vector<double> NiceTicks(double lo, double hi, int target_count) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double raw = (hi - lo) / std::max(1, target_count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step) {
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  }
  return ticks;
}

}  // namespace tendril
