#include "core/calibrate/calibration_data.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/base/config_error.h"
#include "core/model/kinematics.h"
#include "core/model/tendon_routing.h"
#include "core/record/recording.h"
#include "core/world/scenario.h"

namespace tendril {
namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    const size_t a = cell.find_first_not_of(" \t\r");
    const size_t b = cell.find_last_not_of(" \t\r");
    out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

// A finite number from a whole cell, or false with the reason.
bool Cell(const std::string& s, double* v, std::string* why) {
  if (s.empty()) {
    *why = "missing value";
    return false;
  }
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) {
    *why = "'" + s + "' is not a number";
    return false;
  }
  if (!std::isfinite(*v)) {
    *why = "non-finite value '" + s + "'";
    return false;
  }
  return true;
}

}  // namespace

void ReadCalibrationCsv(const std::string& path, const std::vector<std::string>& columns,
                        CalibrationData* data, bool need_tip) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw ConfigError(path + ":1: empty file, expected a header line");
  const std::vector<std::string> header = SplitCsv(line);
  auto find = [&](const std::string& name, bool required) {
    for (size_t c = 0; c < header.size(); ++c) {
      if (header[c] == name) return static_cast<int>(c);
    }
    if (required) throw ConfigError(path + ":1: no column '" + name + "' in the header");
    return -1;
  };
  std::vector<int> pull_col;
  for (const std::string& c : columns) pull_col.push_back(find(c, true));
  const std::array<int, 3> tip_col = {find("tip_x", need_tip), find("tip_y", need_tip),
                                      find("tip_z", need_tip)};
  // The coil's axis, optional: as a unit vector, or as the tracker's quaternion (the sensor's z).
  const std::array<std::string, 3> axis_names = {"axis_x", "axis_y", "axis_z"};
  const std::array<std::string, 4> quat_names = {"q0", "qx", "qy", "qz"};
  auto group = [&](const auto& names, auto* cols) {
    int present = 0;
    std::string missing;
    for (size_t k = 0; k < names.size(); ++k) {
      (*cols)[k] = find(names[k], false);
      if ((*cols)[k] >= 0) {
        ++present;
      } else {
        missing += (missing.empty() ? "'" : ", '") + names[k] + "'";
      }
    }
    if (present > 0 && present < static_cast<int>(names.size())) {
      throw ConfigError(path + ":1: the coil's " +
                        std::string(names.size() == 3 ? "axis" : "quaternion") + " lacks " +
                        missing + " in the header");
    }
    return present > 0;
  };
  std::array<int, 3> axis_col{};
  std::array<int, 4> quat_col{};
  const bool has_axis = group(axis_names, &axis_col);
  const bool has_quat = group(quat_names, &quat_col);
  if (has_axis && has_quat) {
    throw ConfigError(path +
                      ":1: both axis_x..axis_z and q0..qz in the header: give the coil's axis "
                      "one way");
  }
  const int label_col = find("pattern_label", false);
  const int time_col = find("timestamp", false);
  data->files.push_back(path);
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path + ":" + std::to_string(lineno);
    const std::vector<std::string> cells = SplitCsv(line);
    if (cells.size() != header.size()) {
      data->skipped_lines.push_back(lineno);
      data->skipped.push_back(where + ": " + std::to_string(cells.size()) +
                              " fields, the header has " + std::to_string(header.size()));
      continue;
    }
    CalibrationRow row;
    row.origin = where;
    row.line = lineno;
    row.tip.setZero();
    row.pulls.resize(static_cast<int>(columns.size()));
    std::string why;
    bool ok = true;
    for (size_t t = 0; ok && t < columns.size(); ++t) {
      double v = 0;
      ok = Cell(cells[pull_col[t]], &v, &why);
      if (!ok) why += " in column '" + columns[t] + "'";
      row.pulls[static_cast<int>(t)] = v * 1e-3;
    }
    for (int k = 0; ok && k < 3 && tip_col[k] >= 0; ++k) {
      double v = 0;
      ok = Cell(cells[tip_col[k]], &v, &why);
      if (!ok) why += " in column '" + header[tip_col[k]] + "'";
      row.tip[k] = v * 1e-3;
    }
    if (ok && (has_axis || has_quat)) {
      double v[4] = {0, 0, 0, 0};
      const int n = has_axis ? 3 : 4;
      for (int k = 0; ok && k < n; ++k) {
        const int col = has_axis ? axis_col[k] : quat_col[k];
        ok = Cell(cells[col], &v[k], &why);
        if (!ok) why += " in column '" + header[col] + "'";
      }
      if (ok && has_axis) {
        row.axis = Vec3(v[0], v[1], v[2]);
        // A unit vector to the tracker's precision; 10 % off is a wrong column, not noise.
        if (std::abs(row.axis.norm() - 1) > 0.1) {
          ok = false;
          why = "axis_x..axis_z has length " + std::to_string(row.axis.norm()) + ", not 1";
        }
      } else if (ok) {
        const double qn = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
        if (std::abs(qn - 1) > 0.01) {
          ok = false;
          why = "quaternion q0..qz has norm " + std::to_string(qn) + ", not 1";
        } else {
          row.axis = Eigen::Quaterniond(v[0], v[1], v[2], v[3]).normalized() * Vec3::UnitZ();
        }
      }
      row.axis.normalize();
      row.has_axis = ok;
    }
    if (!ok) {
      data->skipped_lines.push_back(lineno);
      data->skipped.push_back(where + ": " + why);
      continue;
    }
    if (label_col >= 0) row.label = cells[label_col];
    row.time = static_cast<double>(data->rows.size());
    if (time_col >= 0) {
      double t = 0;
      if (Cell(cells[time_col], &t, &why)) row.time = t;
    }
    data->rows.push_back(std::move(row));
  }
}

void ReadCalibrationRecording(const std::string& path, const RobotModel& robot, double period,
                              CalibrationData* data) {
  const Recording rec = LoadRecording(path);
  if (rec.header.dof != robot.dof()) {
    throw ConfigError(path + ": recorded with " + std::to_string(rec.header.dof) +
                      " actuators, robot '" + robot.name + "' has " + std::to_string(robot.dof()));
  }
  data->files.push_back(path);
  const Iso3 to_tracker = robot.tracker.tracker_to_base.inverse();
  double next = -1e300;
  size_t part = 0;
  // A part run from an excitation plan labels its rows with the script's patterns
  // (docs/CALIBRATION.md, An excitation plan); other parts with the scenario's name.
  auto script_of = [&](size_t k) {
    ActuatorScript script;
    if (k >= rec.scenarios.size()) return script;
    try {
      script = LoadScenarioFromYaml(rec.scenarios[k].yaml, path, ScenarioText::kRecorded).script;
    } catch (const std::exception&) {
      // Not loadable here (e.g. its robot file is elsewhere): named by the scenario.
    }
    return script;
  };
  ActuatorScript script = script_of(0);
  // A recording with the tracker coil's axis (record type 12) gives each cycle's tracker frame
  // time: a row is taken at each new frame (device plants: about 40 Hz, docs/DEVICES.md), its
  // tip and axis with the encoders of the cycle nearest the frame, so that all are of one
  // instant, not a tip up to a frame old.
  bool frames = false;
  for (const RecordedCycle& cy : rec.cycles) frames = frames || cy.tip_axis_measured;
  double last_frame = -1e300;
  for (size_t c = 0; c < rec.cycles.size(); ++c) {
    const RecordedCycle& cy = rec.cycles[c];
    while (part + 1 < rec.scenarios.size() && rec.scenarios[part + 1].first_cycle <= c) {
      script = script_of(++part);
    }
    size_t at = c;  // the cycle whose encoders go with this tip
    if (frames) {
      if (!cy.tip_axis_measured || !(cy.tip_frame_time > last_frame)) continue;
      last_frame = cy.tip_frame_time;
      // Within the cycle's part: another scenario's encoders never go with this tip.
      const size_t first = part < rec.scenarios.size() ? rec.scenarios[part].first_cycle : 0;
      while (at > first && rec.cycles[at - 1].time >= cy.tip_frame_time) --at;
      if (at > first &&
          cy.tip_frame_time - rec.cycles[at - 1].time < rec.cycles[at].time - cy.tip_frame_time) {
        --at;
      }
    }
    const RecordedCycle& enc = rec.cycles[at];
    if (enc.time < next) continue;
    next = enc.time + period;
    const std::string where = path + ": cycle " + std::to_string(c);
    const bool axis = cy.tip_axis_measured && std::abs(cy.tip_axis.norm() - 1) < 0.1;
    if (!enc.q.allFinite() || !cy.tip.allFinite() || (cy.tip_axis_measured && !axis)) {
      data->skipped_lines.push_back(static_cast<int>(c));
      data->skipped.push_back(where + ": non-finite encoder, tip or coil axis value");
      continue;
    }
    CalibrationRow row;
    row.origin = where;
    row.line = static_cast<int>(c);
    PullsFromLengths(robot, robot.routing, enc.q, &row.pulls);
    // A device plant records the backbone's end (the coil less `tip_marker_offset` along the
    // measured axis); the coil is put back along that axis, or without one along the model's
    // tangent at the recorded q.
    Vec3 coil = cy.tip;
    if (axis) {
      coil += robot.tracker.tip_marker_offset * cy.tip_axis;
    } else if (robot.tracker.tip_marker_offset != 0) {
      KinematicsWorkspace ws;
      UpdateKinematics(robot, enc.q, &ws);
      coil += robot.tracker.tip_marker_offset *
              PointFrame(ws, robot.num_segments() - 1, 1.0).linear().col(2);
    }
    row.tip = to_tracker * coil;
    if (axis) {
      row.has_axis = true;
      row.axis = (to_tracker.linear() * cy.tip_axis).normalized();
    }
    row.label = part < rec.scenarios.size() ? rec.scenarios[part].name : "";
    if (!script.empty() && !script.LabelAt(enc.time - rec.scenarios[part].time).empty()) {
      row.label = script.LabelAt(enc.time - rec.scenarios[part].time);
    }
    row.time = enc.time;
    data->rows.push_back(std::move(row));
  }
}

void CheckCalibrationData(const CalibrationData& data, int num_tendons, size_t min_rows,
                          double min_range, const std::vector<std::string>& names) {
  std::string files;
  for (const std::string& f : data.files) files += (files.empty() ? "" : ", ") + f;
  if (data.rows.size() < min_rows) {
    throw ConfigError(files + ": " + std::to_string(data.rows.size()) +
                      " usable rows; a fit of this model needs at least " +
                      std::to_string(min_rows));
  }
  for (int t = 0; t < num_tendons; ++t) {
    double lo = 1e300, hi = -1e300;
    for (const CalibrationRow& r : data.rows) {
      lo = std::min(lo, r.pulls[t]);
      hi = std::max(hi, r.pulls[t]);
    }
    if (hi - lo < min_range) {
      std::ostringstream m;
      m << files << ": tendon " << t + 1 << " ('" << names[t] << "') moves only " << (hi - lo) * 1e3
        << " mm; each tendon must move at least " << min_range * 1e3
        << " mm, or its angle, distance, offset and slack cannot be fitted";
      throw ConfigError(m.str());
    }
  }
}

}  // namespace tendril
