// Controls: autopilot, source selector (built-in game, PNG-frame recording, live X11 window when it
// exists), pause, single step, speed, restart, and the status of the session.
#include <cstdio>

#include "ui/Panels.h"

namespace saccade::ui {

void drawControls(UiContext& c, bool* p_open) {
  UiState& st = *c.state;
  host::Session& s = *c.session;
  ImGui::SetNextWindowPos(ImVec2(1000, 30), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(592, 200), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Controls", p_open)) { ImGui::End(); return; }

  // Autopilot: a big coloured toggle (key A).
  const bool ap = s.autopilot();
  ImGui::PushStyleColor(ImGuiCol_Button, ap ? ImVec4(0.10f, 0.55f, 0.25f, 1) : ImVec4(0.35f, 0.18f, 0.18f, 1));
  ImGui::PushStyleColor(ImGuiCol_ButtonHovered, ap ? ImVec4(0.15f, 0.65f, 0.30f, 1) : ImVec4(0.50f, 0.22f, 0.22f, 1));
  if (ImGui::Button(ap ? "AUTOPILOT ON  (A)" : "AUTOPILOT OFF (A)", ImVec2(180, 34))) s.post(host::cmd::SetAutopilot{!ap});
  ImGui::PopStyleColor(2);
  ImGui::SameLine();
  if (ImGui::Button(s.paused() ? "Resume (Space)" : "Pause (Space)", ImVec2(120, 34))) s.post(host::cmd::SetPaused{!s.paused()});
  ImGui::SameLine();
  if (ImGui::Button("Step (.)", ImVec2(70, 34))) s.post(host::cmd::StepOnce{});
  ImGui::SameLine();
  if (ImGui::Button("Re-run (R)", ImVec2(86, 34))) s.post(host::cmd::Rerun{});
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Run the pipeline again on the current frame with the current parameters");

  float speed = static_cast<float>(s.speed());
  ImGui::SetNextItemWidth(180);
  if (ImGui::SliderFloat("game speed", &speed, 0.1f, 2.0f, "%.2fx", ImGuiSliderFlags_Logarithmic))
    s.post(host::cmd::SetSpeed{speed});
  ImGui::SameLine();
  if (ImGui::Button("1x")) s.post(host::cmd::SetSpeed{1.0});

  // Source selector
  const int srcNow = s.recording() ? 1 : 0;
  int src = srcNow;
  ImGui::SetNextItemWidth(180);
  const char* sources[] = {"Built-in rooftop game", "Recording (PNG frames)", "Live X11 window (not yet)"};
  if (ImGui::BeginCombo("source", sources[src])) {
    for (int i = 0; i < 3; ++i) {
      const bool enabled = i < 2;
      if (ImGui::Selectable(sources[i], i == src, enabled ? 0 : ImGuiSelectableFlags_Disabled)) src = i;
    }
    ImGui::EndCombo();
  }
  if (src != srcNow) {
    if (src == 0) s.post(host::cmd::UseGame{static_cast<uint64_t>(st.seed)});
    if (src == 1) s.post(host::cmd::OpenRecording{st.recordingPath});
  }
  if (!s.recording()) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(90);
    ImGui::InputInt("seed", &st.seed);
    ImGui::SameLine();
    if (ImGui::Button("Restart")) s.post(host::cmd::UseGame{static_cast<uint64_t>(st.seed < 0 ? 1 : st.seed)});
  }
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - 230);
  ImGui::InputText("##rec", st.recordingPath, sizeof st.recordingPath);
  ImGui::SameLine();
  if (ImGui::Button("Open")) s.post(host::cmd::OpenRecording{st.recordingPath});
  ImGui::SameLine();
  if (ImGui::Button("Dump game frames")) {
    auto r = host::dumpRooftopFrames(st.recordingPath, st.dumpFrames, static_cast<uint64_t>(st.seed < 0 ? 1 : st.seed));
    c.message = r ? "wrote " + std::to_string(st.dumpFrames) + " frames to " + st.recordingPath : r.error().message;
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Write %d frames of the built-in game (seed %d) as PNGs + meta.json to the directory", st.dumpFrames, st.seed);
  if (!c.message.empty()) ImGui::TextDisabled("%s", c.message.c_str());

  ImGui::Separator();
  const auto& games = s.games();
  ImGui::Text("agent %s   backend %s   games %zu", s.agentName().c_str(), s.backendName(), games.size());
  if (!games.empty()) {
    ImGui::SameLine();
    ImGui::Text("  last %d m (%s)", games.back().distanceM, games.back().cause.c_str());
  }
  if (c.snap && c.snap->truth.valid) {
    ImGui::SameLine();
    ImGui::Text("  now %d m", c.snap->truth.distanceM);
  }
  ImGui::End();
}

}  // namespace saccade::ui
