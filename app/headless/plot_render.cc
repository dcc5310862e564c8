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

void DrawPlot(const PlotSpec& p, const Fonts& fonts, int w, int h) {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const ImU32 black = IM_COL32(20, 20, 20, 255), grey = IM_COL32(225, 225, 225, 255);
  // Data range over every series and reference line, with a margin.
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const PlotSeries& s : p.series) {
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
    }
  }
  for (const PlotReference& r : p.references) y0 = std::min(y0, r.y), y1 = std::max(y1, r.y);
  if (!(x1 > x0)) x0 -= 1, x1 += 1;
  if (!(y1 > y0)) y0 -= 1, y1 += 1;
  const double ym = 0.06 * (y1 - y0);
  y0 -= ym, y1 += ym;

  const float left = 0.12f * w, right = w - 0.04f * w, top = 0.11f * h, bottom = h - 0.13f * h;
  if (p.equal_aspect) {  // same metres per pixel on both axes
    const double sx = (x1 - x0) / (right - left), sy = (y1 - y0) / (bottom - top);
    if (sx > sy) {
      const double c = 0.5 * (y0 + y1), half = 0.5 * sx * (bottom - top);
      y0 = c - half, y1 = c + half;
    } else {
      const double c = 0.5 * (x0 + x1), half = 0.5 * sy * (right - left);
      x0 = c - half, x1 = c + half;
    }
  }
  auto X = [&](double x) {
    return static_cast<float>(left + (x - x0) / (x1 - x0) * (right - left));
  };
  auto Y = [&](double y) {
    return static_cast<float>(bottom - (y - y0) / (y1 - y0) * (bottom - top));
  };

  // Grid, ticks and their labels.
  const auto xt = NiceTicks(x0, x1, 7), yt = NiceTicks(y0, y1, 6);
  ImGui::PushFont(fonts.label);
  for (double t : xt) {
    dl->AddLine(ImVec2(X(t), top), ImVec2(X(t), bottom), grey);
    dl->AddLine(ImVec2(X(t), bottom), ImVec2(X(t), bottom + 6), black, 1.5f);
    const std::string s = TickLabel(t, xt.size() > 1 ? xt[1] - xt[0] : 1);
    const ImVec2 sz = ImGui::CalcTextSize(s.c_str());
    dl->AddText(ImVec2(X(t) - sz.x / 2, bottom + 9), black, s.c_str());
  }
  for (double t : yt) {
    dl->AddLine(ImVec2(left, Y(t)), ImVec2(right, Y(t)), grey);
    dl->AddLine(ImVec2(left - 6, Y(t)), ImVec2(left, Y(t)), black, 1.5f);
    const std::string s = TickLabel(t, yt.size() > 1 ? yt[1] - yt[0] : 1);
    const ImVec2 sz = ImGui::CalcTextSize(s.c_str());
    dl->AddText(ImVec2(left - 10 - sz.x, Y(t) - sz.y / 2), black, s.c_str());
  }
  // Reference lines.
  for (const PlotReference& r : p.references) {
    float phase = 0;
    DrawDashed(dl, ImVec2(left, Y(r.y)), ImVec2(right, Y(r.y)), IM_COL32(120, 120, 120, 255), 1.5f,
               &phase);
    // At the left end: the legend sits in the top right corner.
    dl->AddText(ImVec2(left + 6, Y(r.y) - 20), IM_COL32(90, 90, 90, 255), r.label.c_str());
  }
  // Series, clipped to the axes box.
  dl->PushClipRect(ImVec2(left, top), ImVec2(right, bottom), true);
  for (const PlotSeries& s : p.series) {
    float phase = 0;
    for (size_t i = 1; i < s.x.size(); ++i) {
      const ImVec2 a(X(s.x[i - 1]), Y(s.y[i - 1])), b(X(s.x[i]), Y(s.y[i]));
      if (s.dashed)
        DrawDashed(dl, a, b, s.color, 2.2f, &phase);
      else
        dl->AddLine(a, b, s.color, 2.2f);
    }
  }
  dl->PopClipRect();
  dl->AddRect(ImVec2(left, top), ImVec2(right, bottom), black, 0, 0, 1.5f);
  // Axis labels.
  const ImVec2 xs = ImGui::CalcTextSize(p.x_label.c_str());
  dl->AddText(ImVec2((left + right) / 2 - xs.x / 2, h - 0.055f * h - xs.y / 2), black,
              p.x_label.c_str());
  dl->AddText(ImVec2(8, top - ImGui::GetFontSize() - 8), black, p.y_label.c_str());
  // Legend, top right inside the axes.
  float ly = top + 10;
  float lw = 0;
  for (const PlotSeries& s : p.series) lw = std::max(lw, ImGui::CalcTextSize(s.label.c_str()).x);
  const float lx = right - lw - 60;
  int entries = 0;
  for (const PlotSeries& s : p.series) entries += !s.label.empty();
  if (entries) {
    dl->AddRectFilled(ImVec2(lx - 8, ly - 4),
                      ImVec2(right - 8, ly + entries * (ImGui::GetFontSize() + 6) + 2),
                      IM_COL32(255, 255, 255, 230));
    dl->AddRect(ImVec2(lx - 8, ly - 4),
                ImVec2(right - 8, ly + entries * (ImGui::GetFontSize() + 6) + 2), grey);
  }
  for (const PlotSeries& s : p.series) {
    if (s.label.empty()) continue;
    const float cy = ly + ImGui::GetFontSize() / 2;
    float phase = 0;
    if (s.dashed)
      DrawDashed(dl, ImVec2(lx, cy), ImVec2(lx + 36, cy), s.color, 2.2f, &phase);
    else
      dl->AddLine(ImVec2(lx, cy), ImVec2(lx + 36, cy), s.color, 2.2f);
    dl->AddText(ImVec2(lx + 44, ly), black, s.label.c_str());
    ly += ImGui::GetFontSize() + 6;
  }
  ImGui::PopFont();
  ImGui::PushFont(fonts.title);
  const ImVec2 ts = ImGui::CalcTextSize(p.title.c_str());
  dl->AddText(ImVec2((left + right) / 2 - ts.x / 2, 0.035f * h), black, p.title.c_str());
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
