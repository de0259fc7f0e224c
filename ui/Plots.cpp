// Plots over the last N seconds: speed estimate vs true speed, per-stage ms and fps,
// capture-to-key latency, the press-duration histogram (thesis Fig. 24) and distance per game.
#include <algorithm>
#include <cfloat>
#include <cmath>

#include "ui/Panels.h"
#include "ui/Widgets.h"

namespace saccade::ui {

namespace {
const ImU32 kPalette[] = {IM_COL32(90, 200, 255, 255), IM_COL32(255, 170, 60, 255), IM_COL32(120, 230, 120, 255),
                          IM_COL32(240, 100, 140, 255), IM_COL32(200, 140, 255, 255), IM_COL32(255, 230, 90, 255),
                          IM_COL32(120, 240, 220, 255), IM_COL32(230, 230, 230, 255)};
}

void drawPlots(UiContext& c, bool* p_open) {
  UiState& st = *c.state;
  ImGui::SetNextWindowPos(ImVec2(8, 468), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(560, 424), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Plots", p_open)) { ImGui::End(); return; }
  ImGui::SetNextItemWidth(160);
  ImGui::SliderFloat("window", &st.plotSeconds, 2.0f, 60.0f, "%.0f s");

  std::vector<const HistorySample*> h;
  for (const auto& s : c.history)
    if (s.tS >= c.nowS - st.plotSeconds) h.push_back(&s);
  const ImVec2 size(0, 66);
  {
    PlotSeries est{"estimate", {}, kPalette[0]}, tru{"truth", {}, kPalette[1]};
    for (const auto* s : h) { est.values.push_back(s->speedEst); tru.values.push_back(s->speedTrue); }
    ImGui::TextUnformatted("speed (frame px/s)");
    plotLines("speed", {est, tru}, 0, 0, size, "");
  }
  {
    std::vector<PlotSeries> stages;
    for (size_t k = 0; k < c.stageNames.size() && k < 8; ++k) {
      PlotSeries ps{c.stageNames[k].c_str(), {}, kPalette[k]};
      for (const auto* s : h) ps.values.push_back(k < s->stageMs.size() ? s->stageMs[k] : NAN);
      stages.push_back(std::move(ps));
    }
    ImGui::TextUnformatted(std::string_view(c.session->backendName()) == "cpu" ? "stage wall ms (cpu backend)" : "stage GPU ms");
    plotLines("stages", stages, 0, 0, ImVec2(0, 80), "", false);
  }
  {
    PlotSeries fps{"fps", {}, kPalette[2]}, lat{"capture->key ms", {}, kPalette[3]};
    for (const auto* s : h) { fps.values.push_back(s->fps); lat.values.push_back(s->latencyMs); }
    plotLines("fps", {fps, lat}, 0, 0, size, "");
  }
  // Press-duration histogram (20 ms bins to 400 ms, as eval's press_histogram_20ms) and distances.
  const auto& press = c.session->pressMs();
  std::vector<float> bins(20, 0.0f);
  for (double p : press) bins[static_cast<size_t>(std::clamp(p / 20.0, 0.0, 19.0))] += 1.0f;
  const float w = (ImGui::GetContentRegionAvail().x - ImGui::GetStyle().ItemSpacing.x) * 0.5f;
  ImGui::BeginGroup();
  ImGui::Text("press duration, %zu presses (0-400 ms)", press.size());
  ImGui::PlotHistogram("##press", bins.data(), 20, 0, nullptr, 0.0f, FLT_MAX, ImVec2(w, 54));
  ImGui::EndGroup();
  ImGui::SameLine();
  ImGui::BeginGroup();
  std::vector<float> dist;
  for (const auto& g : c.session->games()) dist.push_back(static_cast<float>(g.distanceM));
  ImGui::Text("distance per game (m), %zu games", dist.size());
  if (dist.empty()) dist.push_back(0);
  ImGui::PlotHistogram("##dist", dist.data(), static_cast<int>(dist.size()), 0, nullptr, 0.0f, FLT_MAX, ImVec2(w, 54));
  ImGui::EndGroup();
  ImGui::End();
}

}  // namespace saccade::ui
