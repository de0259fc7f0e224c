// Timeline: the recording scrubber (exact frame position), step back/forward and re-run in place;
// the damage line of a cut or corrupt .srec (its intact part plays).
#include "ui/Panels.h"

namespace saccade::ui {

void drawTimeline(UiContext& c, bool* p_open) {
  host::Session& s = *c.session;
  ImGui::SetNextWindowPos(ImVec2(1000, 272), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(592, 128), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Timeline", p_open)) { ImGui::End(); return; }
  if (!s.recording()) {
    ImGui::TextDisabled("Live source, frame %lld. Open a .srec (Controls) to scrub frames.", static_cast<long long>(s.currentIndex()));
    ImGui::TextDisabled("'Record game frames' writes one from the built-in game; or: saccade dump-frames -o FILE.srec,");
    ImGui::TextDisabled("saccade record --window NAME -o FILE.srec");
    ImGui::End();
    return;
  }
  ImGui::Text("%s", s.recordingPath().c_str());
  if (!s.recordingDamage().empty()) ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.2f, 1.0f), "%s", s.recordingDamage().c_str());
  const int n = static_cast<int>(s.recordingLength());
  int idx = static_cast<int>(s.currentIndex());
  if (ImGui::Button("|<")) s.post(host::cmd::Seek{0});
  ImGui::SameLine();
  if (ImGui::Button("< (Left)")) s.post(host::cmd::StepBack{});
  ImGui::SameLine();
  if (ImGui::Button("(Right) >")) s.post(host::cmd::StepOnce{});
  ImGui::SameLine();
  if (ImGui::Button(">|")) s.post(host::cmd::Seek{n - 1});
  ImGui::SameLine();
  if (ImGui::Button("Re-run (R)")) s.post(host::cmd::Rerun{});
  ImGui::SetNextItemWidth(-1);
  if (ImGui::SliderInt("##scrub", &idx, 0, n - 1, "frame %d")) s.post(host::cmd::Seek{idx});
  if (c.snap) ImGui::TextDisabled("frame %lld / %d (captured index %lld), t = %.3f s%s", static_cast<long long>(c.snap->sourceIndex), n,
                                  static_cast<long long>(c.snap->frame.index), static_cast<double>(c.snap->frame.tCaptureNs) * 1e-9,
                                  c.snap->keyHeld ? "   recorded key: JUMP held" : "");
  ImGui::End();
}

}  // namespace saccade::ui
