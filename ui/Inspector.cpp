// Inspector: the agent's notepad (tWM), the Blackboard's current objects and lines, the planned jump,
// the recording's percept line for this frame and per-stage timing.
#include <cstring>

#include "ui/Panels.h"
#include "ui/Widgets.h"

namespace saccade::ui {

void drawInspector(UiContext& c, bool* p_open) {
  ImGui::SetNextWindowPos(ImVec2(576, 468), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(416, 424), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Inspector", p_open)) { ImGui::End(); return; }
  if (!c.snap) { ImGui::TextDisabled("no frame yet"); ImGui::End(); return; }
  const host::Snapshot& s = *c.snap;
  if (!s.error.empty()) ImGui::TextColored(ImVec4(1, 0.35f, 0.35f, 1), "%s", s.error.c_str());
  const ImGuiTableFlags tf = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingStretchProp;
  if (ImGui::CollapsingHeader("Notepad (tWM)", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (ImGui::BeginTable("notes", 2, tf)) {
      for (const auto& [k, v] : s.notes) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        const bool plan = k.rfind("plan", 0) == 0;
        if (plan) ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1), "%s", k.c_str());
        else ImGui::TextDisabled("%s", k.c_str());
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(v.c_str());
      }
      ImGui::EndTable();
    }
  }
  if (ImGui::CollapsingHeader("Objects (vWM)", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (ImGui::BeginTable("objs", 4, tf)) {
      ImGui::TableSetupColumn("class");
      ImGui::TableSetupColumn("x, y (working px)");
      ImGui::TableSetupColumn("support");
      ImGui::TableSetupColumn("cluster");
      ImGui::TableHeadersRow();
      for (const auto& o : s.bb.objects) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(classColor(static_cast<int>(o.cls))), "%s", core::objectClassName(o.cls));
        ImGui::TableNextColumn();
        ImGui::Text("%.0f, %.0f", static_cast<double>(o.x), static_cast<double>(o.y));
        ImGui::TableNextColumn();
        ImGui::Text("%d", o.support);
        ImGui::TableNextColumn();
        ImGui::Text("%d", o.clusterSize);
      }
      ImGui::EndTable();
    }
    ImGui::TextDisabled("%zu lines, %zu salient, %zu samples, %u edge px", s.bb.lines.size(), s.bb.salient.size(),
                        s.bb.samples.size(), s.bb.edgeCount);
  }
  if (ImGui::CollapsingHeader("Planned jump", ImGuiTreeNodeFlags_DefaultOpen)) {
    int pts = 0;
    for (const auto& o : s.overlays)
      if (o.group == 3) {
        ++pts;
        if (o.label[0]) ImGui::BulletText("%s at (%.0f, %.0f)", o.label, static_cast<double>(o.x0), static_cast<double>(o.y0));
      }
    ImGui::TextDisabled("%d trajectory primitives (layer 3)", pts);
  }
  if (!s.recordedPercept.empty() && ImGui::CollapsingHeader("Recorded percept (.srec)")) ImGui::TextWrapped("%s", s.recordedPercept.c_str());
  if (ImGui::CollapsingHeader("Timing")) {
    ImGui::Text("pipeline %.2f ms   agent %.3f ms   capture->key %.2f ms", s.pipelineMs, s.agentMs, s.latencyMs);
    for (const auto& t : s.bb.stages) ImGui::BulletText("%-12s gpu %.3f ms  wall %.3f ms", t.name.c_str(), t.gpuMs, t.wallMs);
  }
  ImGui::End();
}

}  // namespace saccade::ui
