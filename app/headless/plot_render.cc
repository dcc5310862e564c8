#include "app/headless/plot_render.h"

#include <imgui.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/headless/headless_renderer.h"
#include "platform/png_io.h"

namespace tendril::app {
namespace {

constexpr const char* kFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

struct Fonts {
  ImFont* label = nullptr;
  ImFont* title = nullptr;
};

Fonts LoadFonts(float scale) {
  Fonts f;
  struct stat st;
  ImGuiIO& io = ImGui::GetIO();
  if (stat(kFontPath, &st) == 0) {
    f.label = io.Fonts->AddFontFromFileTTF(kFontPath, 17.0f * scale);
    f.title = io.Fonts->AddFontFromFileTTF(kFontPath, 21.0f * scale);
  }
  if (!f.label) f.label = f.title = io.Fonts->AddFontDefault();
  return f;
}

std::string TickLabel(double v, double step) {
  char buf[32];
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 6), v);
  return buf;
}

void DrawDashed(ImDrawList* dl, ImVec2 a, ImVec2 b, ImU32 col, float th, float* phase) {
  const float dx = b.x - a.x, dy = b.y - a.y;
  const float len = std::sqrt(dx * dx + dy * dy);
  if (len <= 0) return;
  const float dash = 9, gap = 6;
  float t = 0;
  while (t < len) {
    const float cycle = std::fmod(*phase, dash + gap);
    const float run =
        cycle < dash ? std::min(dash - cycle, len - t) : std::min(dash + gap - cycle, len - t);
    if (cycle < dash) {
      dl->AddLine(ImVec2(a.x + dx * t / len, a.y + dy * t / len),
                  ImVec2(a.x + dx * (t + run) / len, a.y + dy * (t + run) / len), col, th);
    }
    t += run;
    *phase += run;
  }
}

constexpr ImU32 kBlack = IM_COL32(20, 20, 20, 255);
constexpr ImU32 kGrey = IM_COL32(225, 225, 225, 255);

// The axes box in pixels and the data range it shows.
struct PlotFrame {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  float left = 0, right = 0, top = 0, bottom = 0;
  bool legend_outside = false;  // many series: the legend right of the axes, not over the data
  float X(double x) const {
    return static_cast<float>(left + (x - x0) / (x1 - x0) * (right - left));
  }
  float Y(double y) const {
    return static_cast<float>(bottom - (y - y0) / (y1 - y0) * (bottom - top));
  }
};

// Data range over every series and reference line, with a margin; equal_aspect keeps the same
// metres per pixel on both axes.
PlotFrame FitFrame(const PlotSpec& p, int w, int h) {
  PlotFrame f;
  for (const PlotSeries& s : p.series) {
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      f.x0 = std::min(f.x0, s.x[i]), f.x1 = std::max(f.x1, s.x[i]);
      f.y0 = std::min(f.y0, s.y[i]), f.y1 = std::max(f.y1, s.y[i]);
    }
  }
  for (const PlotReference& r : p.references)
    f.y0 = std::min(f.y0, r.y), f.y1 = std::max(f.y1, r.y);
  if (!(f.x1 > f.x0)) f.x0 -= 1, f.x1 += 1;
  if (!(f.y1 > f.y0)) f.y0 -= 1, f.y1 += 1;
  const double ym = 0.06 * (f.y1 - f.y0);
  f.y0 -= ym, f.y1 += ym;

  f.left = 0.12f * w, f.right = w - 0.04f * w, f.top = 0.11f * h, f.bottom = h - 0.13f * h;
  // A legend taller than a third of the axes would hide the data (a calibration's 21 patterns):
  // it goes beside them, the axes narrower by its width.
  int entries = 0;
  float lw = 0;
  for (const PlotSeries& s : p.series) {
    if (s.label.empty()) continue;
    ++entries;
    lw = std::max(lw, ImGui::CalcTextSize(s.label.c_str()).x);
  }
  if (entries * (ImGui::GetFontSize() + 6) > (f.bottom - f.top) / 3) {
    f.legend_outside = true;
    f.right = std::max(f.left + 0.3f * w, w - lw - 80.0f);
  }
  if (p.equal_aspect) {
    const double sx = (f.x1 - f.x0) / (f.right - f.left), sy = (f.y1 - f.y0) / (f.bottom - f.top);
    if (sx > sy) {
      const double c = 0.5 * (f.y0 + f.y1), half = 0.5 * sx * (f.bottom - f.top);
      f.y0 = c - half, f.y1 = c + half;
    } else {
      const double c = 0.5 * (f.x0 + f.x1), half = 0.5 * sy * (f.right - f.left);
      f.x0 = c - half, f.x1 = c + half;
    }
  }
  return f;
}

// Grid, ticks and their labels.
void DrawGrid(ImDrawList* dl, const PlotFrame& f) {
  const auto xt = NiceTicks(f.x0, f.x1, 7), yt = NiceTicks(f.y0, f.y1, 6);
  for (double t : xt) {
    dl->AddLine(ImVec2(f.X(t), f.top), ImVec2(f.X(t), f.bottom), kGrey);
    dl->AddLine(ImVec2(f.X(t), f.bottom), ImVec2(f.X(t), f.bottom + 6), kBlack, 1.5f);
    const std::string s = TickLabel(t, xt.size() > 1 ? xt[1] - xt[0] : 1);
    const ImVec2 sz = ImGui::CalcTextSize(s.c_str());
    dl->AddText(ImVec2(f.X(t) - sz.x / 2, f.bottom + 9), kBlack, s.c_str());
  }
  for (double t : yt) {
    dl->AddLine(ImVec2(f.left, f.Y(t)), ImVec2(f.right, f.Y(t)), kGrey);
    dl->AddLine(ImVec2(f.left - 6, f.Y(t)), ImVec2(f.left, f.Y(t)), kBlack, 1.5f);
    const std::string s = TickLabel(t, yt.size() > 1 ? yt[1] - yt[0] : 1);
    const ImVec2 sz = ImGui::CalcTextSize(s.c_str());
    dl->AddText(ImVec2(f.left - 10 - sz.x, f.Y(t) - sz.y / 2), kBlack, s.c_str());
  }
}

// Reference lines (dashed), labelled at the left end: the legend sits in the top right corner.
void DrawReferences(ImDrawList* dl, const PlotSpec& p, const PlotFrame& f) {
  for (const PlotReference& r : p.references) {
    float phase = 0;
    DrawDashed(dl, ImVec2(f.left, f.Y(r.y)), ImVec2(f.right, f.Y(r.y)),
               IM_COL32(120, 120, 120, 255), 1.5f, &phase);
    dl->AddText(ImVec2(f.left + 6, f.Y(r.y) - 20), IM_COL32(90, 90, 90, 255), r.label.c_str());
  }
}

// Series, clipped to the axes box, then the box.
void DrawSeries(ImDrawList* dl, const PlotSpec& p, const PlotFrame& f) {
  dl->PushClipRect(ImVec2(f.left, f.top), ImVec2(f.right, f.bottom), true);
  for (const PlotSeries& s : p.series) {
    float phase = 0;
    for (size_t i = 1; i < s.x.size(); ++i) {
      const ImVec2 a(f.X(s.x[i - 1]), f.Y(s.y[i - 1])), b(f.X(s.x[i]), f.Y(s.y[i]));
      if (s.dashed)
        DrawDashed(dl, a, b, s.color, 2.2f, &phase);
      else
        dl->AddLine(a, b, s.color, 2.2f);
    }
  }
  dl->PopClipRect();
  dl->AddRect(ImVec2(f.left, f.top), ImVec2(f.right, f.bottom), kBlack, 0, 0, 1.5f);
}

// Legend, top right inside the axes (beside them when FitFrame put it there): a sample of each
// labelled series' line and its label.
void DrawLegend(ImDrawList* dl, const PlotSpec& p, const PlotFrame& f) {
  float ly = f.legend_outside ? f.top : f.top + 10;
  float lw = 0;
  for (const PlotSeries& s : p.series) lw = std::max(lw, ImGui::CalcTextSize(s.label.c_str()).x);
  const float lx = f.legend_outside ? f.right + 16 : f.right - lw - 60;
  const float box_right = f.legend_outside ? lx + lw + 52 : f.right - 8;
  int entries = 0;
  for (const PlotSeries& s : p.series) entries += !s.label.empty();
  if (entries) {
    const ImVec2 a(lx - 8, ly - 4), b(box_right, ly + entries * (ImGui::GetFontSize() + 6) + 2);
    dl->AddRectFilled(a, b, IM_COL32(255, 255, 255, 230));
    dl->AddRect(a, b, kGrey);
  }
  for (const PlotSeries& s : p.series) {
    if (s.label.empty()) continue;
    const float cy = ly + ImGui::GetFontSize() / 2;
    float phase = 0;
    if (s.dashed)
      DrawDashed(dl, ImVec2(lx, cy), ImVec2(lx + 36, cy), s.color, 2.2f, &phase);
    else
      dl->AddLine(ImVec2(lx, cy), ImVec2(lx + 36, cy), s.color, 2.2f);
    dl->AddText(ImVec2(lx + 44, ly), kBlack, s.label.c_str());
    ly += ImGui::GetFontSize() + 6;
  }
}

void DrawPlot(const PlotSpec& p, const Fonts& fonts, int w, int h) {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  ImGui::PushFont(fonts.label);  // FitFrame measures the legend in it
  const PlotFrame f = FitFrame(p, w, h);
  DrawGrid(dl, f);
  DrawReferences(dl, p, f);
  DrawSeries(dl, p, f);
  // Axis labels.
  const ImVec2 xs = ImGui::CalcTextSize(p.x_label.c_str());
  dl->AddText(ImVec2((f.left + f.right) / 2 - xs.x / 2, h - 0.055f * h - xs.y / 2), kBlack,
              p.x_label.c_str());
  dl->AddText(ImVec2(8, f.top - ImGui::GetFontSize() - 8), kBlack, p.y_label.c_str());
  DrawLegend(dl, p, f);
  ImGui::PopFont();
  ImGui::PushFont(fonts.title);
  const ImVec2 ts = ImGui::CalcTextSize(p.title.c_str());
  dl->AddText(ImVec2((f.left + f.right) / 2 - ts.x / 2, 0.035f * h), kBlack, p.title.c_str());
  ImGui::PopFont();
}

}  // namespace

bool RenderPlotPng(const PlotSpec& plot, int width, int height, const std::string& path,
                   std::string* error) {
  ScreenshotOptions options;
  options.width = width;
  options.height = height;
  options.panels = true;
  auto renderer = HeadlessRenderer::Create(options, error);
  if (!renderer) return false;
  const Fonts fonts = LoadFonts(std::max(1.0f, height / 720.0f));
  const float white[3] = {1, 1, 1};
  const render::Image image =
      renderer->RenderOverlay([&](int w, int h) { DrawPlot(plot, fonts, w, h); }, white);
  return WritePng(path, image, error);
}

}  // namespace tendril::app
