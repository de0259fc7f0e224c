// Controls: autopilot, source selector (built-in game, .srec recording, live X11 window), pause,
// single step, speed, restart, and the status of the session.
#include <cstdio>

#include "ui/Panels.h"

namespace saccade::ui {

void drawControls(UiContext& c, bool* p_open) {
  UiState& st = *c.state;
  host::Session& s = *c.session;
  ImGui::SetNextWindowPos(ImVec2(1000, 30), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(592, 236), ImGuiCond_FirstUseEver);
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

  // Source selector: each source has its own line (seed / file / window title) and applies on Open.
  const int srcNow = static_cast<int>(s.sourceKind());
  int src = srcNow;
  ImGui::SetNextItemWidth(180);
  const char* sources[] = {"Built-in rooftop game", "Recording (.srec)", "Live X11 window"};
  if (ImGui::BeginCombo("source", sources[srcNow])) {
    for (int i = 0; i < 3; ++i)
      if (ImGui::Selectable(sources[i], i == srcNow)) src = i;
    ImGui::EndCombo();
  }
  if (src != srcNow) {
    if (src == 0) s.post(host::cmd::UseGame{static_cast<uint64_t>(st.seed < 0 ? 1 : st.seed)});
    if (src == 1) s.post(host::cmd::OpenRecording{st.recordingPath});
    if (src == 2) s.post(host::cmd::OpenWindow{st.windowTitle});
  }
  ImGui::SameLine();
  ImGui::TextDisabled("%s", s.sourceName().c_str());
  ImGui::SetNextItemWidth(90);
  ImGui::InputInt("seed", &st.seed);
  ImGui::SameLine();
  if (ImGui::Button("Play game")) s.post(host::cmd::UseGame{static_cast<uint64_t>(st.seed < 0 ? 1 : st.seed)});
  ImGui::SameLine();
  if (ImGui::Button("Record game frames")) {
    auto r = host::dumpRooftopFrames(st.recordingPath, st.dumpFrames, static_cast<uint64_t>(st.seed < 0 ? 1 : st.seed));
    c.message = r ? "wrote " + std::to_string(st.dumpFrames) + " frames to " + st.recordingPath : r.error().message;
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Write %d frames of the built-in game (seed %d, no keys) with ground truth to the .srec below", st.dumpFrames, st.seed);
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - 120);
  ImGui::InputText("##rec", st.recordingPath, sizeof st.recordingPath);
  ImGui::SameLine();
  if (ImGui::Button("Open .srec")) s.post(host::cmd::OpenRecording{st.recordingPath});
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - 120);
  ImGui::InputText("##win", st.windowTitle, sizeof st.windowTitle);
  ImGui::SameLine();
  if (ImGui::Button("Play window")) s.post(host::cmd::OpenWindow{st.windowTitle});
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Capture the first visible X11 window whose title contains this text; the autopilot types into it\n"
                      "through XTest only while it has the input focus (click the game window; F12 stops)");
  if (s.autopilotArmed())
    ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1), "autopilot armed: waiting for the game window to have the input focus");
  if (!c.message.empty()) ImGui::TextDisabled("%s", c.message.c_str());
  if (!s.lastError().empty()) ImGui::TextColored(ImVec4(1, 0.35f, 0.35f, 1), "%s", s.lastError().c_str());
  else if (!s.lastInfo().empty()) ImGui::TextDisabled("%s", s.lastInfo().c_str());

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
