// A multi-series line plot for the Plots panel (Widgets.h): frame, grid, y labels, legend, hover.
#include "ui/Widgets.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace saccade::ui {

namespace {
std::vector<ImVec2> g_run;  // plotLines' point buffer, reused across frames (UI thread only)
}

void plotLines(const char* id, const std::vector<PlotSeries>& series, float yMin, float yMax, ImVec2 size,
               const char* unit, bool gapsBelowZero) {
  ImGui::PushID(id);
  if (size.x <= 0) size.x = ImGui::GetContentRegionAvail().x;
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("plot", size);
  const bool hovered = ImGui::IsItemHovered();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p1(p0.x + size.x, p0.y + size.y);
  dl->AddRectFilled(p0, p1, IM_COL32(22, 24, 30, 255), 3.0f);
  dl->AddRect(p0, p1, IM_COL32(70, 74, 86, 255), 3.0f);

  size_t n = 0;
  if (yMin >= yMax) {
    yMin = 1e30f;
    yMax = -1e30f;
    for (const auto& s : series)
      for (float v : s.values)
        if (std::isfinite(v) && !(gapsBelowZero && v < 0)) { yMin = std::min(yMin, v); yMax = std::max(yMax, v); }
    if (yMin > yMax) { yMin = 0; yMax = 1; }
    if (yMax - yMin < 1e-3f) yMax = yMin + 1.0f;
    const float pad = (yMax - yMin) * 0.08f;
    yMin = std::max(0.0f, yMin - pad);
    yMax += pad;
  }
  for (const auto& s : series) n = std::max(n, s.values.size());
  const float left = p0.x + 44, right = p1.x - 6, top = p0.y + 6, bottom = p1.y - 6;
  auto yOf = [&](float v) { return bottom - (v - yMin) / (yMax - yMin) * (bottom - top); };
  char buf[64];
  for (int g = 0; g <= 2; ++g) {
    const float v = yMin + (yMax - yMin) * static_cast<float>(g) * 0.5f;
    const float y = yOf(v);
    dl->AddLine(ImVec2(left, y), ImVec2(right, y), IM_COL32(60, 64, 76, 255));
    std::snprintf(buf, sizeof buf, "%.4g", static_cast<double>(v));
    dl->AddText(ImVec2(p0.x + 4, y - 7), IM_COL32(150, 155, 170, 255), buf);
  }
  if (n >= 2) {
    // One polyline per unbroken run, at most ~one point per pixel column (a 60 fps source gives
    // thousands of samples per window).
    const float dx = (right - left) / static_cast<float>(n - 1);
    const size_t stride = std::max<size_t>(1, n / static_cast<size_t>(std::max(1.0f, right - left)));
    std::vector<ImVec2>& run = g_run;
    for (const auto& s : series) {
      const size_t off = n - s.values.size();  // right-align shorter series
      run.clear();
      auto flush = [&] {
        if (run.size() >= 2) dl->AddPolyline(run.data(), static_cast<int>(run.size()), s.color, 0, 1.5f);
        run.clear();
      };
      for (size_t i = 0; i < s.values.size(); i += stride) {
        const float v = s.values[i];
        if (!std::isfinite(v) || (gapsBelowZero && v < 0)) { flush(); continue; }
        run.emplace_back(left + dx * static_cast<float>(i + off), std::clamp(yOf(v), top, bottom));
      }
      flush();
    }
  }
  // Legend: label and latest value of each series.
  float lx = left + 6;
  for (const auto& s : series) {
    const float last = s.values.empty() ? NAN : s.values.back();
    if (std::isfinite(last) && !(gapsBelowZero && last < 0))
      std::snprintf(buf, sizeof buf, "%s %.3g%s", s.label, static_cast<double>(last), unit);
    else
      std::snprintf(buf, sizeof buf, "%s -", s.label);
    dl->AddRectFilled(ImVec2(lx, top + 4), ImVec2(lx + 8, top + 12), s.color);
    dl->AddText(ImVec2(lx + 11, top), IM_COL32(220, 222, 230, 255), buf);
    lx += ImGui::CalcTextSize(buf).x + 24;
  }
  if (hovered && n >= 2) {
    const float mx = ImGui::GetIO().MousePos.x;
    const float fi = (mx - left) / (right - left) * static_cast<float>(n - 1);
    if (fi >= 0 && fi <= static_cast<float>(n - 1)) {
      const size_t i = static_cast<size_t>(std::lround(fi));
      dl->AddLine(ImVec2(mx, top), ImVec2(mx, bottom), IM_COL32(200, 200, 200, 80));
      ImGui::BeginTooltip();
      for (const auto& s : series) {
        const size_t off = n - s.values.size();
        if (i < off) continue;
        ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(s.color), "%s: %.4g%s", s.label,
                           static_cast<double>(s.values[i - off]), unit);
      }
      ImGui::EndTooltip();
    }
  }
  ImGui::PopID();
}

}  // namespace saccade::ui
