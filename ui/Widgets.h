// Small widgets of ours where ImGui 1.86 has none (no ImPlot in Debian): a multi-series line plot
// with a legend and y-axis labels, and colour helpers shared by the panels.
#pragma once

#include <cstdint>
#include <vector>

#include <imgui.h>

namespace saccade::ui {

struct PlotSeries {
  const char* label;
  std::vector<float> values;  // NaN or negative = gap (when gapsBelowZero)
  ImU32 color;
};
// Draws `series` over a shared x range (the index), y in [yMin, yMax] (auto when yMin >= yMax).
void plotLines(const char* id, const std::vector<PlotSeries>& series, float yMin, float yMax, ImVec2 size,
               const char* unit, bool gapsBelowZero = true);

// 0xRRGGBBAA (the plugin ABI) -> ImU32.
inline ImU32 rgbaToImU32(uint32_t rgba) {
  return IM_COL32((rgba >> 24) & 0xFF, (rgba >> 16) & 0xFF, (rgba >> 8) & 0xFF, rgba & 0xFF);
}

// Class colours of thesis Fig. 20: green runner, blue non-lethal, red lethal, yellow background.
inline ImU32 classColor(int cls) {
  switch (cls) {
    case 0: return IM_COL32(40, 230, 60, 255);
    case 1: return IM_COL32(40, 120, 255, 255);
    case 2: return IM_COL32(255, 40, 40, 255);
    default: return IM_COL32(255, 220, 0, 255);
  }
}

}  // namespace saccade::ui
