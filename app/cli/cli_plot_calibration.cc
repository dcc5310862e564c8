#include "app/cli/cli_plot_calibration.h"

#include <iostream>
#include <map>

#include "app/cli/cli_parse.h"
#include "app/cli/recording_load.h"
#include "app/headless/plot_render.h"
#include "core/base/config_error.h"
#include "core/base/exit_codes.h"
#include "core/calibrate/calibration_data.h"
#include "core/calibrate/calibration_fit.h"
#include "core/record/figures.h"

namespace tendril::app {
namespace {

std::string ResidualsPath(const std::string& out) {
  const size_t dot = out.rfind(".png");
  return (dot == std::string::npos ? out : out.substr(0, dot)) + "-residuals.png";
}

}  // namespace

int PlotCalibration(const CalibrationPlotOptions& o) {
  if (o.data.empty() || o.out.empty()) {
    std::cerr
        << "tendril plot: --calibration needs --data DATA.csv (or a recording) and --out F.png\n";
    return kExitUsage;
  }
  RobotModel robot;
  CalibrationData data;
  try {
    const std::string& d = o.data;
    robot = LoadRobotModel(o.robot);
    if (d.size() < 4 || d.compare(d.size() - 4, 4, ".csv") != 0) {
      // A recording: its encoders are pulls through the routing of the robot the session ran
      // with (its first part's scenario), not the calibrated one; read as `calibrate` reads it.
      if (!o.columns.empty()) throw ConfigError("--columns: a recording names its actuators");
      Recording rec;
      std::vector<Scenario> scenarios;
      if (!LoadRecordingForCommand("plot", d, &rec, &scenarios)) return kExitUsage;
      const RobotModel& session = scenarios.front().robot;
      if (session.num_segments() != robot.num_segments()) {
        throw ConfigError("--data " + d + ": recorded with robot '" + session.name + "' (" +
                          std::to_string(3 * session.num_segments()) +
                          " tendons), the calibrated file has " +
                          std::to_string(3 * robot.num_segments()));
      }
      ReadCalibrationRecording(d, session, kRecordingRowPeriod, &data);
    } else {
      std::vector<std::string> columns;
      std::string error;
      if (!ParseTendonColumns(robot, o.columns, &columns, &error)) throw ConfigError(error);
      ReadCalibrationCsv(o.data, columns, &data);
    }
  } catch (const ConfigError& e) {
    std::cerr << "tendril plot: " << e.what() << "\n";
    return kExitUsage;
  }
  for (const std::string& s : data.skipped) std::cerr << "tendril plot: skipped " << s << "\n";
  if (data.rows.empty()) {
    std::cerr << "tendril plot: " << o.data << ": no usable rows\n";
    return kExitUsage;
  }
  const CalibrationParams params(robot);
  const ResidualStats stats = EvaluateResiduals(params, robot, data);

  PlotSpec tips;
  tips.title = "Tip: measured (solid) and calibrated model (dashed), tracker frame";
  tips.x_label = "row";
  tips.y_label = "tip [mm]";
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    PlotSeries measured{std::string("measured ") + axes[a], {}, {}, PlotColor(a), false};
    PlotSeries model{std::string("model ") + axes[a], {}, {}, PlotColor(a), true};
    for (size_t i = 0; i < data.rows.size(); ++i) {
      measured.x.push_back(static_cast<double>(i));
      measured.y.push_back(data.rows[i].tip[a] * 1e3);
      model.x.push_back(static_cast<double>(i));
      model.y.push_back(stats.predicted[i][a] * 1e3);
    }
    tips.series.push_back(std::move(measured));
    tips.series.push_back(std::move(model));
  }
  PlotSpec res;
  res.title = "Tip residual |measured - model| per row, by pattern";
  res.x_label = "row";
  res.y_label = "residual [mm]";
  std::map<std::string, size_t> series_of;
  for (size_t i = 0; i < data.rows.size(); ++i) {
    const std::string label = data.rows[i].label.empty() ? "(unlabelled)" : data.rows[i].label;
    auto it = series_of.find(label);
    if (it == series_of.end()) {
      it = series_of.emplace(label, res.series.size()).first;
      res.series.push_back({label, {}, {}, PlotColor(res.series.size()), false});
    }
    res.series[it->second].x.push_back(static_cast<double>(i));
    res.series[it->second].y.push_back(stats.residual[i].norm() * 1e3);
  }
  res.references.push_back({stats.rmse * 1e3, "RMSE"});
  res.references.push_back({stats.p95 * 1e3, "95th percentile"});
  std::string error;
  if (!o.csv.empty() && !WritePlotCsv(res, o.csv, &error)) {
    std::cerr << "tendril plot: " << error << "\n";
    return kExitFault;
  }
  const std::string res_path = ResidualsPath(o.out);
  if (!RenderPlotPng(tips, o.width, o.height, o.out, &error) ||
      !RenderPlotPng(res, o.width, o.height, res_path, &error)) {
    std::cerr << "tendril plot: " << error << "\n";
    return kExitFault;
  }
  std::cout << "{\"figure\": \"calibration\", \"out\": [\"" << o.out << "\", \"" << res_path
            << "\"], \"rows\": " << data.rows.size() << ", \"rmse_mm\": " << stats.rmse * 1e3
            << ", \"patterns\": " << res.series.size() << "}\n";
  return kExitOk;
}

}  // namespace tendril::app
