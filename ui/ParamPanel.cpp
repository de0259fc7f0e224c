// ParamPanel: every registered parameter (vision, agent, physics) as a widget with its range, unit,
// help tooltip, reset-to-default and a marker when changed, grouped by TOML table; preset save/load.
// Edits are posted to the Session and applied between frames.
#include <algorithm>
#include <cstring>
#include <string>

#include "ui/Panels.h"

namespace saccade::ui {

namespace {

void paramRow(UiContext& c, const core::Param& p) {
  const auto& s = p.spec;
  ImGui::PushID(s.name.c_str());
  const bool changed = !p.isDefault();
  const std::string shortName = s.name.substr(s.name.find_last_of('.') + 1);
  // Marker column: orange dot when changed; the reset button appears with it.
  if (changed) {
    if (ImGui::SmallButton("R")) c.session->post(host::cmd::ResetParam{s.name});
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("reset to %s", core::formatParamValue(core::Param{s, s.defaultValue}).c_str());
  } else {
    ImGui::InvisibleButton("r", ImVec2(ImGui::GetFrameHeight() * 0.8f, ImGui::GetFrameHeight() * 0.6f));
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.52f);
  double v = p.value;
  bool edited = false;
  const std::string label = "##" + s.name;
  switch (s.type) {
    case core::ParamType::Bool: {
      bool b = v != 0.0;
      if (ImGui::Checkbox(label.c_str(), &b)) { v = b ? 1.0 : 0.0; edited = true; }
      break;
    }
    case core::ParamType::Int: {
      int64_t iv = static_cast<int64_t>(v);
      const int64_t lo = static_cast<int64_t>(s.minValue), hi = static_cast<int64_t>(s.maxValue);
      const float speed = static_cast<float>(std::max(0.05, (s.maxValue - s.minValue) / 400.0));
      const std::string fmt = "%lld " + s.unit;
      if (ImGui::DragScalar(label.c_str(), ImGuiDataType_S64, &iv, speed, &lo, &hi, fmt.c_str(), ImGuiSliderFlags_AlwaysClamp)) {
        v = static_cast<double>(iv);
        edited = true;
      }
      break;
    }
    case core::ParamType::Float: {
      const double lo = s.minValue, hi = s.maxValue;
      const float speed = static_cast<float>((s.maxValue - s.minValue) / 600.0);
      const std::string fmt = "%.4g " + s.unit;
      if (ImGui::DragScalar(label.c_str(), ImGuiDataType_Double, &v, speed, &lo, &hi, fmt.c_str(), ImGuiSliderFlags_AlwaysClamp))
        edited = true;
      break;
    }
    case core::ParamType::Choice: {
      int idx = static_cast<int>(v);
      const char* cur = idx >= 0 && idx < static_cast<int>(s.choices.size()) ? s.choices[static_cast<size_t>(idx)].c_str() : "?";
      if (ImGui::BeginCombo(label.c_str(), cur)) {
        for (size_t i = 0; i < s.choices.size(); ++i)
          if (ImGui::Selectable(s.choices[i].c_str(), static_cast<int>(i) == idx)) { v = static_cast<double>(i); edited = true; }
        ImGui::EndCombo();
      }
      break;
    }
  }
  if (edited) c.session->post(host::cmd::SetParam{s.name, v});
  ImGui::SameLine();
  if (changed) ImGui::TextColored(ImVec4(1.0f, 0.62f, 0.2f, 1.0f), "%s *", shortName.c_str());
  else ImGui::TextUnformatted(shortName.c_str());
  if (ImGui::IsItemHovered()) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(420);
    ImGui::TextColored(ImVec4(0.6f, 0.85f, 1.0f, 1.0f), "%s", s.name.c_str());
    ImGui::TextUnformatted(s.help.c_str());
    if (s.type == core::ParamType::Int || s.type == core::ParamType::Float)
      ImGui::TextDisabled("range %.6g .. %.6g %s", s.minValue, s.maxValue, s.unit.c_str());
    ImGui::TextDisabled("default %s   %s", core::formatParamValue(core::Param{s, s.defaultValue}).c_str(),
                        s.apply == core::ParamApply::Rebuild ? "(rebuilds the pipeline)" : "(live, next frame)");
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
  ImGui::PopID();
}

}  // namespace

void drawParamPanel(UiContext& c, bool* p_open) {
  UiState& st = *c.state;
  ImGui::SetNextWindowPos(ImVec2(1000, 408), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(592, 484), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Parameters", p_open)) { ImGui::End(); return; }
  const auto& reg = c.session->params();
  // Presets
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - 190);
  ImGui::InputText("##preset", st.presetPath, sizeof st.presetPath);
  ImGui::SameLine();
  if (ImGui::Button("Load")) c.session->post(host::cmd::LoadPreset{st.presetPath});
  ImGui::SameLine();
  if (ImGui::Button("Save")) c.session->post(host::cmd::SavePreset{st.presetPath});
  ImGui::SameLine();
  if (ImGui::Button("Reset all")) c.session->post(host::cmd::ResetAll{});
  if (!c.session->lastError().empty())
    ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.35f, 1.0f), "error: %s", c.session->lastError().c_str());
  else if (!c.session->lastInfo().empty())
    ImGui::TextDisabled("%s", c.session->lastInfo().c_str());
  ImGui::SetNextItemWidth(200);
  ImGui::InputTextWithHint("##filter", "filter (name or help)", st.paramFilter, sizeof st.paramFilter);
  ImGui::SameLine();
  ImGui::Checkbox("changed only", &st.changedOnly);
  int nChanged = 0;
  for (const auto& p : reg.params()) nChanged += p.isDefault() ? 0 : 1;
  ImGui::SameLine();
  ImGui::TextDisabled("%zu params, %d changed", reg.params().size(), nChanged);
  ImGui::Separator();

  ImGui::BeginChild("params");
  std::string group;
  bool open = false;
  for (const auto& p : reg.params()) {
    const auto& s = p.spec;
    if (st.changedOnly && p.isDefault()) continue;
    if (st.paramFilter[0] && s.name.find(st.paramFilter) == std::string::npos && s.help.find(st.paramFilter) == std::string::npos)
      continue;
    const std::string g = s.name.substr(0, s.name.find_last_of('.'));
    if (g != group) {
      group = g;
      open = ImGui::CollapsingHeader(g.c_str(), ImGuiTreeNodeFlags_DefaultOpen);
    }
    if (open) paramRow(c, p);
  }
  ImGui::EndChild();
  ImGui::End();
}

}  // namespace saccade::ui
