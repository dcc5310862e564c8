#include "core/calibrate/calibration_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/base/json_writer.h"

namespace tendril {
namespace {

// A parameter shown in its display unit: degrees for angles, mm for lengths.
double Shown(const ParamInfo& p, double v) { return p.angular() ? v * 180 / M_PI : v * 1e3; }
const char* Unit(const ParamInfo& p) { return p.angular() ? "deg" : "mm"; }

std::string Fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}

std::string HeldReason(const CalibrationResult& r, int i) {
  for (const HeldParam& h : r.held) {
    if (h.index == i) return h.reason;
  }
  return "";
}

void StatsText(const char* what, const ResidualStats& start, const ResidualStats& fit,
               std::ostream& out) {
  out << what << " (" << fit.rows << " rows): tip RMSE " << Fmt("%.3f", fit.rmse * 1e3)
      << " mm (start " << Fmt("%.3f", start.rmse * 1e3) << "), mean offset removed "
      << Fmt("%.3f", fit.rmse_mean_removed * 1e3) << " mm (start "
      << Fmt("%.3f", start.rmse_mean_removed * 1e3) << "); |r| p50 " << Fmt("%.3f", fit.p50 * 1e3)
      << ", p95 " << Fmt("%.3f", fit.p95 * 1e3) << ", max " << Fmt("%.3f", fit.max * 1e3)
      << " mm\n";
  if (fit.axis_rows > 0) {
    out << "  coil axis (" << fit.axis_rows << " rows): RMSE "
        << Fmt("%.3f", fit.axis_rmse * 180 / M_PI) << " deg (start "
        << Fmt("%.3f", start.axis_rmse * 180 / M_PI) << "), max "
        << Fmt("%.3f", fit.axis_max * 180 / M_PI) << " deg\n";
  }
  out << "  worst patterns:";
  for (const auto& w : fit.worst) {
    out << " " << (w.label.empty() ? "(unlabelled)" : w.label) << " " << Fmt("%.3f", w.rmse * 1e3)
        << " mm (" << w.rows << " rows);";
  }
  out << "\n";
}

void StatsJson(const ResidualStats& s, JsonWriter* w) {
  w->BeginObject();
  w->Field("rows", s.rows).Field("rmse_mm", s.rmse * 1e3);
  w->Field("rmse_mean_removed_mm", s.rmse_mean_removed * 1e3);
  w->Field("p50_mm", s.p50 * 1e3).Field("p95_mm", s.p95 * 1e3).Field("max_mm", s.max * 1e3);
  w->Field("axis_rows", s.axis_rows);
  if (s.axis_rows > 0) {
    w->Field("axis_rmse_deg", s.axis_rmse * 180 / M_PI)
        .Field("axis_max_deg", s.axis_max * 180 / M_PI);
  }
  w->Key("worst_patterns").BeginArray();
  for (const auto& p : s.worst) {
    w->BeginObject().Field("label", p.label).Field("rows", p.rows).Field("rmse_mm", p.rmse * 1e3);
    w->EndObject();
  }
  w->EndArray();
  w->EndObject();
}

}  // namespace

void WriteCalibrationText(const CalibrationReportInput& in, std::ostream& out) {
  const CalibrationResult& r = *in.result;
  const long identified = std::count(r.identified.begin(), r.identified.end(), true);
  out << "calibration: " << r.fitted.size() << " parameters, " << r.held.size() << " held, "
      << identified << " identified to " << Fmt("%g", r.identified_length * 1e3) << " mm / "
      << Fmt("%g", r.identified_angle * 180 / M_PI) << " deg (3 std dev); " << r.iterations
      << " iterations in " << Fmt("%.2f", r.fit_seconds) << " s"
      << (r.converged ? "" : " (NOT converged)") << "\n";
  out << "residuals " << Fmt("%.2f", r.residual_spread) << " x the tracker's noise ("
      << Fmt("%g", r.tip_sigma_mm) << " mm, " << Fmt("%g", r.axis_sigma_deg) << " deg)"
      << (r.residual_spread > 2 ? ": the model misses more than noise (docs/CALIBRATION.md, "
                                  "Reading the report)"
                                : "")
      << "\n";
  if (in.skipped_rows > 0) out << "skipped rows: " << in.skipped_rows << " (listed above)\n";
  StatsText("train", r.train_start, r.train, out);
  if (in.validate) StatsText("validate", *in.validate_start, *in.validate, out);
  out << "parameter                  start        fitted     std dev  unit\n";
  for (int i = 0; i < r.fitted.size(); ++i) {
    const ParamInfo& p = r.fitted.info()[i];
    char buf[160];
    const std::string held = HeldReason(r, i);
    std::snprintf(buf, sizeof(buf), "%-22s %10.4f  %12.4f  %10s  %s", p.name.c_str(),
                  Shown(p, r.start.values()[i]), Shown(p, r.fitted.values()[i]),
                  held.empty() ? Fmt("%.4f", Shown(p, std::abs(r.stddev[i]))).c_str() : "held",
                  Unit(p));
    out << buf;
    if (!held.empty()) {
      out << "  (" << held << ")";
    } else if (!r.identified[i]) {
      out << "  (not identified: 3 std dev beyond the target)";
    }
    out << "\n";
  }
}

void WriteCalibrationJson(const CalibrationReportInput& in, std::ostream& out) {
  const CalibrationResult& r = *in.result;
  JsonWriter w(out);
  w.BeginObject();
  w.Field("date", in.date).Field("fit_seconds", r.fit_seconds).Field("iterations", r.iterations);
  w.Field("converged", r.converged).Field("skipped_rows", in.skipped_rows);
  w.Field("residual_spread", r.residual_spread).Field("tip_noise_mm", r.tip_sigma_mm);
  w.Field("axis_noise_deg", r.axis_sigma_deg);
  w.Key("train_files").BeginArray();
  for (const auto& f : in.train_files) w.Value(f);
  w.EndArray();
  w.Key("validate_files").BeginArray();
  for (const auto& f : in.validate_files) w.Value(f);
  w.EndArray();
  w.Key("train_start");
  StatsJson(r.train_start, &w);
  w.Key("train");
  StatsJson(r.train, &w);
  if (in.validate) {
    w.Key("validate_start");
    StatsJson(*in.validate_start, &w);
    w.Key("validate");
    StatsJson(*in.validate, &w);
  }
  w.Key("parameters").BeginArray();
  for (int i = 0; i < r.fitted.size(); ++i) {
    const ParamInfo& p = r.fitted.info()[i];
    const std::string held = HeldReason(r, i);
    w.BeginObject().Field("name", p.name).Field("unit", std::string(Unit(p)));
    w.Field("start", Shown(p, r.start.values()[i])).Field("fitted", Shown(p, r.fitted.values()[i]));
    if (held.empty()) {
      if (std::isfinite(r.stddev[i])) {
        w.Field("stddev", Shown(p, r.stddev[i]));
      } else {
        w.Key("stddev").Null();
      }
      w.Field("identified", static_cast<bool>(r.identified[i]));
    } else {
      w.Key("stddev").Null();
      w.Field("held", held);
    }
    w.EndObject();
  }
  w.EndArray();
  w.EndObject();
  out << "\n";
}

std::string CalibrationYamlBlock(const CalibrationReportInput& in) {
  const CalibrationResult& r = *in.result;
  std::ostringstream y;
  auto list = [&](const std::vector<std::string>& files) {
    y << "[";
    for (size_t i = 0; i < files.size(); ++i) y << (i ? ", " : "") << "\"" << files[i] << "\"";
    y << "]";
  };
  y << "# Written by tendril calibrate (docs/CALIBRATION.md); figures in mm.\ncalibration:\n";
  y << "  date: \"" << in.date << "\"\n  train_data: ";
  list(in.train_files);
  y << "\n  validate_data: ";
  list(in.validate_files);
  y << "\n  fit_seconds: " << Fmt("%.3f", r.fit_seconds) << "\n";
  y << "  residual_spread: " << Fmt("%.3f", r.residual_spread) << "  # x the tracker's noise ("
    << Fmt("%g", r.tip_sigma_mm) << " mm, " << Fmt("%g", r.axis_sigma_deg) << " deg)\n";
  auto stats = [&](const char* key, const ResidualStats& s) {
    y << "  " << key << ": {rows: " << s.rows << ", rmse_mm: " << Fmt("%.4f", s.rmse * 1e3)
      << ", rmse_mean_removed_mm: " << Fmt("%.4f", s.rmse_mean_removed * 1e3)
      << ", p50_mm: " << Fmt("%.4f", s.p50 * 1e3) << ", p95_mm: " << Fmt("%.4f", s.p95 * 1e3)
      << ", max_mm: " << Fmt("%.4f", s.max * 1e3);
    if (s.axis_rows > 0) {
      y << ", axis_rows: " << s.axis_rows
        << ", axis_rmse_deg: " << Fmt("%.4f", s.axis_rmse * 180 / M_PI);
    }
    y << "}\n";
  };
  stats("train", r.train);
  if (in.validate) stats("validate", *in.validate);
  y << "  held: [";
  for (size_t i = 0; i < r.held.size(); ++i) {
    y << (i ? ", " : "") << r.fitted.info()[r.held[i].index].name;
  }
  y << "]\n  not_identified: [";  // fitted, but 3 std dev beyond the target
  bool first = true;
  for (int i = 0; i < r.fitted.size(); ++i) {
    if (r.identified[i] || !HeldReason(r, i).empty()) continue;
    y << (first ? "" : ", ") << r.fitted.info()[i].name;
    first = false;
  }
  y << "]\n";
  return y.str();
}

}  // namespace tendril
