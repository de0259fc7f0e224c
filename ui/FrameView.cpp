// FrameView: the source frame with the live overlays of thesis Fig. 20 (sample dots by class,
// object crosses, the runner track, rooftop lines, speed/fps, the pink key cross) plus gaze/fovea
// and the planned jump; other views (fovea, edges, Hough, saliency, patches), zoom and a pixel
// inspector.
// Coordinates: frame px (960x320 source) -> screen via imageX/Y + scale; working px -> frame px
// through Blackboard::toFrame.
//
// Index
//   [SECTION] Textures
//   [SECTION] Overlays
//   [SECTION] Pixel inspector
//   [SECTION] Panel
#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ui/Panels.h"
#include "ui/Widgets.h"

namespace saccade::ui {

namespace {

// [SECTION] Textures
struct Texture {
  GLuint id = 0;
  int w = 0, h = 0;
  int64_t serial = -1;  // snapshot the pixels came from
  int kind = -1;
  // Same size as before: glTexSubImage2D into the existing storage (no reallocation per frame).
  void upload(const uint8_t* rgba, int width, int height) {
    const bool fresh = id == 0 || width != w || height != h;
    if (id == 0) glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    if (fresh) {
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);  // crisp pixels when zoomed
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    } else {
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    }
    w = width;
    h = height;
  }
  ImTextureID imId() const { return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(id)); }
};
Texture g_frameTex, g_viewTex;  // the only GL state of the UI, freed by releaseFrameViewTextures()
std::vector<uint8_t> g_scratch;

uint8_t toByte(float v) { return static_cast<uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); }

// Heat colour map (black-blue-red-yellow-white) for saliency and Hough.
void heat(float v, uint8_t* o) {
  v = std::clamp(v, 0.0f, 1.0f);
  o[0] = toByte(std::min(1.0f, v * 2.2f));
  o[1] = toByte(std::max(0.0f, v * 2.0f - 0.8f));
  o[2] = toByte(v < 0.3f ? v * 2.5f : std::max(0.0f, 1.0f - (v - 0.3f) * 3.0f) + std::max(0.0f, v - 0.85f) * 6.0f);
  o[3] = 255;
}

// Builds the RGBA pixels of a derived view from the snapshot's taps. Returns false if absent.
bool buildView(const host::Snapshot& s, FrameViewKind kind, int& w, int& h) {
  const auto& t = s.taps;
  switch (kind) {
    case FrameViewKind::Frame: return false;
    case FrameViewKind::Fovea:
      if (t.fovea.empty()) return false;
      w = t.width; h = t.height;
      g_scratch.resize(t.fovea.size());
      for (size_t i = 0; i < t.fovea.size(); ++i) g_scratch[i] = (i % 4 == 3) ? 255 : toByte(t.fovea[i]);
      return true;
    case FrameViewKind::Edges:
      if (t.edges.empty()) return false;
      w = t.width; h = t.height;
      g_scratch.resize(t.edges.size() * 4);
      for (size_t i = 0; i < t.edges.size(); ++i) {
        const uint8_t v = t.edges[i] ? 255 : 16;
        g_scratch[i * 4] = v; g_scratch[i * 4 + 1] = v; g_scratch[i * 4 + 2] = t.edges[i] ? 255 : 24; g_scratch[i * 4 + 3] = 255;
      }
      return true;
    case FrameViewKind::Saliency:
      if (t.saliency.empty()) return false;
      w = t.width; h = t.height;
      g_scratch.resize(t.saliency.size() * 4);
      for (size_t i = 0; i < t.saliency.size(); ++i) heat(t.saliency[i], &g_scratch[i * 4]);
      return true;
    case FrameViewKind::Hough: {
      if (t.hough.empty()) return false;
      w = t.houghRho; h = t.houghAngles;  // rho across, angle down
      uint32_t mx = 1;
      for (uint32_t v : t.hough) mx = std::max(mx, v);
      g_scratch.resize(t.hough.size() * 4);
      const float inv = 1.0f / std::sqrt(static_cast<float>(mx));
      for (size_t i = 0; i < t.hough.size(); ++i) heat(std::sqrt(static_cast<float>(t.hough[i])) * inv, &g_scratch[i * 4]);
      return true;
    }
    case FrameViewKind::Patches: {
      if (t.patches.empty()) return false;
      const int n = static_cast<int>(t.patches.size() / 900);
      const int cols = 24, cell = 32;
      const int rows = (n + cols - 1) / cols;
      w = cols * cell; h = std::max(1, rows) * cell;
      g_scratch.assign(static_cast<size_t>(w) * static_cast<size_t>(h) * 4, 20);
      for (int k = 0; k < n; ++k) {
        // Sort by class: the patch grid shows class colour as a 1 px frame (first N samples).
        const int cls = k < static_cast<int>(s.bb.samples.size()) ? static_cast<int>(s.bb.samples[static_cast<size_t>(k)].cls) : 3;
        const ImU32 c = classColor(cls);
        const int ox = (k % cols) * cell, oy = (k / cols) * cell;
        for (int y = 0; y < cell; ++y)
          for (int x = 0; x < cell; ++x) {
            uint8_t* o = &g_scratch[(static_cast<size_t>(oy + y) * static_cast<size_t>(w) + static_cast<size_t>(ox + x)) * 4];
            if (x == 0 || y == 0 || x == cell - 1 || y == cell - 1) {
              o[0] = static_cast<uint8_t>(c & 0xFF); o[1] = static_cast<uint8_t>((c >> 8) & 0xFF);
              o[2] = static_cast<uint8_t>((c >> 16) & 0xFF);
            } else {
              const float v = t.patches[static_cast<size_t>(k) * 900 + static_cast<size_t>(std::min(y - 1, 29)) * 30 +
                                        static_cast<size_t>(std::min(x - 1, 29))];
              o[0] = o[1] = o[2] = toByte(v);
            }
            o[3] = 255;
          }
      }
      return true;
    }
  }
  return false;
}

// [SECTION] Overlays
struct Mapper {
  const core::Blackboard* bb;
  float ox, oy, s;
  ImVec2 frame(float fx, float fy) const { return ImVec2(ox + (fx + 0.5f) * s, oy + (fy + 0.5f) * s); }
  ImVec2 work(float wx, float wy) const {
    const core::Point2f f = bb->toFrame({wx, wy});
    return frame(f.x, f.y);
  }
  float workScale() const { return bb->workWidth > 0 ? s * static_cast<float>(bb->frameWidth) / static_cast<float>(bb->workWidth) : s; }
};

void cross(ImDrawList* dl, ImVec2 c, float r, ImU32 col, float th) {
  dl->AddLine(ImVec2(c.x - r, c.y - r), ImVec2(c.x + r, c.y + r), col, th);
  dl->AddLine(ImVec2(c.x - r, c.y + r), ImVec2(c.x + r, c.y - r), col, th);
}

void outlinedText(ImDrawList* dl, ImVec2 p, ImU32 col, const char* text) {
  dl->AddText(ImVec2(p.x + 1, p.y + 1), IM_COL32(0, 0, 0, 200), text);
  dl->AddText(p, col, text);
}

void drawOverlays(UiContext& c, const Mapper& m) {
  const UiState& st = *c.state;
  const host::Snapshot& s = *c.snap;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float ws = m.workScale();
  if (st.layerHoughLines)
    for (const auto& l : s.bb.lines) dl->AddLine(m.work(l.x0, l.y0), m.work(l.x1, l.y1), IM_COL32(255, 255, 255, 140), 1.0f);
  if (st.layerSalient)
    for (const auto& p : s.bb.salient) dl->AddCircle(m.work(p.x, p.y), 3.0f * ws, IM_COL32(255, 140, 255, 200), 8);
  if (st.layerSamples)
    for (const auto& p : s.bb.samples) {
      const ImVec2 q = m.work(p.x, p.y);
      dl->AddCircleFilled(q, std::max(1.8f, 1.2f * ws), classColor(static_cast<int>(p.cls)), 6);
    }
  // The agent's overlays, by layer id (RooftopAgent: 1 lines, 2 objects, 3 plan, 4 gaze).
  const auto& ov = s.overlays;
  for (size_t i = 0; i < ov.size(); ++i) {
    const auto& o = ov[i];
    const bool on = (o.group == 1 && st.layerRoofs) || (o.group == 2 && st.layerAgentObjects) ||
                    (o.group == 3 && st.layerPlan) || (o.group == 4 && st.layerGaze) || o.group > 4 || o.group <= 0;
    if (!on) continue;
    const ImU32 col = rgbaToImU32(o.rgba);
    switch (o.kind) {
      case SACCADE_OVERLAY_LINE: dl->AddLine(m.work(o.x0, o.y0), m.work(o.x1, o.y1), col, 3.0f); break;
      case SACCADE_OVERLAY_CROSS: cross(dl, m.work(o.x0, o.y0), std::max(3.0f, o.size * ws), col, 2.0f); break;
      case SACCADE_OVERLAY_CIRCLE: dl->AddCircle(m.work(o.x0, o.y0), std::max(2.0f, o.size * ws), col, 40, 2.0f); break;
      case SACCADE_OVERLAY_RECT: dl->AddRect(m.work(o.x0, o.y0), m.work(o.x1, o.y1), col, 0, 0, 2.0f); break;
      case SACCADE_OVERLAY_POLYLINE_POINT:
        if (i + 1 < ov.size() && ov[i + 1].kind == SACCADE_OVERLAY_POLYLINE_POINT && ov[i + 1].group == o.group)
          dl->AddLine(m.work(o.x0, o.y0), m.work(ov[i + 1].x0, ov[i + 1].y0), col, 2.0f);
        break;
      default: break;
    }
    if (o.label[0]) outlinedText(dl, ImVec2(m.work(o.x0, o.y0).x + 6, m.work(o.x0, o.y0).y - 16), col, o.label);
  }
  if (st.layerObjects)
    for (const auto& o : s.bb.objects) {
      const ImVec2 q = m.work(o.x, o.y);
      cross(dl, q, 9.0f * m.s, IM_COL32(0, 0, 0, 255), 4.0f);
      cross(dl, q, 9.0f * m.s, classColor(static_cast<int>(o.cls)), 2.0f);
    }
  if (st.layerObjects && s.bb.runnerTrack.valid) {
    // The runner track: a ring at its position and its velocity over 7 ticks; gray when predicted
    // (no runner object this frame).
    const auto& t = s.bb.runnerTrack;
    const ImU32 col = t.predicted ? IM_COL32(200, 200, 200, 255) : classColor(static_cast<int>(core::ObjectClass::Runner));
    const ImVec2 q = m.work(t.x, t.y);
    dl->AddCircle(q, 14.0f * m.s, IM_COL32(0, 0, 0, 255), 24, 4.0f);
    dl->AddCircle(q, 14.0f * m.s, col, 24, 2.0f);
    dl->AddLine(q, m.work(t.x + 7.0f * t.vx, t.y + 7.0f * t.vy), col, 2.0f);
  }
  if (st.layerGaze) {
    // The gaze this frame was foveated at, and the fovea (fovea.angle_deg at the viewing distance
    // on the configured monitor, in source px).
    const auto& p = c.session->params();
    const double dCm = 2.0 * p.number("fovea.view_distance_cm") * std::tan(p.number("fovea.angle_deg") * 0.5 * 3.14159265358979 / 180.0);
    const double diagPx = std::hypot(p.number("fovea.monitor_width_px"), p.number("fovea.monitor_height_px"));
    const double pxPerCm = diagPx / (p.number("fovea.monitor_diagonal_in") * 2.54);
    const float r = static_cast<float>(0.5 * dCm * pxPerCm) * m.s;
    const ImVec2 g = m.work(s.bb.gaze.x, s.bb.gaze.y);
    dl->AddCircle(g, r, IM_COL32(0, 0, 0, 160), 48, 4.0f);
    dl->AddCircle(g, r, IM_COL32(0, 255, 255, 255), 48, 2.0f);
    dl->AddLine(ImVec2(g.x - 5, g.y), ImVec2(g.x + 5, g.y), IM_COL32(0, 255, 255, 255), 1.5f);
    dl->AddLine(ImVec2(g.x, g.y - 5), ImVec2(g.x, g.y + 5), IM_COL32(0, 255, 255, 255), 1.5f);
  }
  if (st.layerTruth && s.truth.valid) {
    const ImVec2 a = m.frame(s.truth.runnerX, s.truth.runnerY);
    const ImVec2 b = m.frame(s.truth.runnerX + s.truth.runnerW, s.truth.runnerY + s.truth.runnerH);
    dl->AddRect(a, b, IM_COL32(255, 255, 255, 220), 0, 0, 1.0f);
  }
  if (st.layerHud) {
    char buf[128];
    const double v = s.agentSpeedPxS >= 0 ? s.agentSpeedPxS : 0.0;
    std::snprintf(buf, sizeof buf, "speed %.0f px/s   %.1f fps%s", v, c.procFps,
                  s.autopilot ? "   AUTOPILOT" : "");
    const ImVec2 hp = m.frame(40, 4);
    dl->AddRectFilled(ImVec2(hp.x - 4, hp.y - 2), ImVec2(hp.x + ImGui::CalcTextSize(buf).x + 4, hp.y + ImGui::GetTextLineHeight() + 2),
                      IM_COL32(0, 0, 0, 150), 3.0f);
    outlinedText(dl, hp, IM_COL32(255, 255, 255, 255), buf);
    if (s.keyHeld) {  // Fig. 20: a pink cross at the top left while the key is held
      const ImVec2 k = m.frame(16, 16);
      cross(dl, k, 11.0f * std::max(1.0f, m.s), IM_COL32(255, 80, 200, 255), 4.0f);
    }
  }
}

// [SECTION] Pixel inspector
void pixelInspector(const UiContext& c, float fx, float fy) {
  const host::Snapshot& s = *c.snap;
  const int x = static_cast<int>(fx), y = static_cast<int>(fy);
  if (x < 0 || y < 0 || x >= s.frame.width || y >= s.frame.height) return;
  const uint8_t* p = &s.frame.rgba[(static_cast<size_t>(y) * static_cast<size_t>(s.frame.width) + static_cast<size_t>(x)) * 4];
  ImGui::BeginTooltip();
  ImGui::Text("frame px (%d, %d)", x, y);
  ImGui::ColorButton("##px", ImVec4(p[0] / 255.0f, p[1] / 255.0f, p[2] / 255.0f, 1.0f), 0, ImVec2(14, 14));
  ImGui::SameLine();
  ImGui::Text("RGB %u %u %u", p[0], p[1], p[2]);
  const auto& bb = s.bb;
  if (bb.workWidth > 0) {
    const float wx = (fx + 0.5f) * static_cast<float>(bb.workWidth) / static_cast<float>(bb.frameWidth) - 0.5f;
    const float wy = (fy + 0.5f) * static_cast<float>(bb.workHeight) / static_cast<float>(bb.frameHeight) - 0.5f;
    const int ix = std::clamp(static_cast<int>(std::lround(wx)), 0, bb.workWidth - 1);
    const int iy = std::clamp(static_cast<int>(std::lround(wy)), 0, bb.workHeight - 1);
    ImGui::Text("working px (%d, %d)", ix, iy);
    const size_t i = static_cast<size_t>(iy) * static_cast<size_t>(bb.workWidth) + static_cast<size_t>(ix);
    if (i < s.taps.edges.size()) ImGui::Text("edge %s", s.taps.edges[i] ? "yes" : "no");
    if (i < s.taps.saliency.size()) ImGui::Text("saliency %.3f", static_cast<double>(s.taps.saliency[i]));
    float best = 1e9f;
    const core::SamplePoint* near = nullptr;
    for (const auto& sp : bb.samples) {
      const float d = std::hypot(sp.x - wx, sp.y - wy);
      if (d < best) { best = d; near = &sp; }
    }
    if (near && best < 12) ImGui::Text("sample: %s (%.2f)", core::objectClassName(near->cls), static_cast<double>(near->score));
  }
  ImGui::EndTooltip();
}

}  // namespace

void releaseFrameViewTextures() {
  if (g_frameTex.id) glDeleteTextures(1, &g_frameTex.id);
  if (g_viewTex.id) glDeleteTextures(1, &g_viewTex.id);
  g_frameTex = {};
  g_viewTex = {};
}

// [SECTION] Panel
void drawFrameView(UiContext& c, bool* p_open) {
  UiState& st = *c.state;
  ImGui::SetNextWindowPos(ImVec2(8, 30), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(984, 430), ImGuiCond_FirstUseEver);
  c.imageDrawn = false;
  c.inspectorHovered = false;
  if (!ImGui::Begin("Frame view", p_open, ImGuiWindowFlags_MenuBar)) { ImGui::End(); return; }
  if (ImGui::BeginMenuBar()) {
    if (ImGui::BeginMenu("Layers")) {
      ImGui::MenuItem("Sample points (by class)", nullptr, &st.layerSamples);
      ImGui::MenuItem("Object centroids", nullptr, &st.layerObjects);
      ImGui::MenuItem("Rooftop lines (agent)", nullptr, &st.layerRoofs);
      ImGui::MenuItem("Obstacles (agent)", nullptr, &st.layerAgentObjects);
      ImGui::MenuItem("Planned jump", nullptr, &st.layerPlan);
      ImGui::MenuItem("Gaze and fovea", nullptr, &st.layerGaze);
      ImGui::MenuItem("All Hough segments", nullptr, &st.layerHoughLines);
      ImGui::MenuItem("Salient points", nullptr, &st.layerSalient);
      ImGui::MenuItem("Speed, fps, key cross", nullptr, &st.layerHud);
      ImGui::MenuItem("Ground-truth runner box", nullptr, &st.layerTruth);
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
      static const char* names[] = {"Frame + overlays", "Foveated image", "Edge mask", "Hough accumulator", "Saliency map",
                                    "Sampled patches"};
      for (int i = 0; i < 6; ++i)
        if (ImGui::MenuItem(names[i], nullptr, static_cast<int>(st.view) == i)) st.view = static_cast<FrameViewKind>(i);
      ImGui::EndMenu();
    }
    ImGui::SetNextItemWidth(120);
    ImGui::SliderFloat("zoom", &st.zoom, 0.5f, 4.0f, "%.2fx");
    ImGui::Checkbox("inspector", &st.inspector);
    ImGui::EndMenuBar();
  }
  // View tabs (the same choice as the View menu, one click away). A view set elsewhere (menu,
  // --view) is pushed to the tab bar with SetSelected until the bar shows it.
  if (ImGui::BeginTabBar("views")) {
    static const char* tabs[] = {"Frame", "Fovea", "Edges", "Hough", "Saliency", "Patches"};
    const int want = static_cast<int>(st.view);
    const bool external = want != c.viewTabShown;
    int visible = -1;
    for (int i = 0; i < 6; ++i)
      if (ImGui::BeginTabItem(tabs[i], nullptr, external && i == want ? ImGuiTabItemFlags_SetSelected : 0)) {
        visible = i;
        ImGui::EndTabItem();
      }
    if (!external && visible >= 0 && visible != want) st.view = static_cast<FrameViewKind>(visible);  // a click
    c.viewTabShown = visible;
    ImGui::EndTabBar();
  }
  if (!c.snap) { ImGui::TextDisabled("waiting for the first frame..."); ImGui::End(); return; }
  const host::Snapshot& s = *c.snap;
  if (ImGui::GetIO().KeyCtrl && ImGui::IsWindowHovered() && ImGui::GetIO().MouseWheel != 0)
    st.zoom = std::clamp(st.zoom * (ImGui::GetIO().MouseWheel > 0 ? 1.1f : 1.0f / 1.1f), 0.5f, 4.0f);

  ImGui::BeginChild("image", ImVec2(0, 0), false, ImGuiWindowFlags_HorizontalScrollbar);
  if (st.view == FrameViewKind::Frame) {
    if (g_frameTex.serial != s.serial && s.frame.valid()) {
      g_frameTex.upload(s.frame.rgba.data(), s.frame.width, s.frame.height);
      g_frameTex.serial = s.serial;
    }
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const float sc = st.zoom;
    ImGui::Image(g_frameTex.imId(), ImVec2(static_cast<float>(s.frame.width) * sc, static_cast<float>(s.frame.height) * sc));
    const bool hovered = ImGui::IsItemHovered();
    ImGui::PushClipRect(ImGui::GetWindowPos(), ImVec2(ImGui::GetWindowPos().x + ImGui::GetWindowSize().x,
                                                      ImGui::GetWindowPos().y + ImGui::GetWindowSize().y), true);
    drawOverlays(c, Mapper{&s.bb, origin.x, origin.y, sc});
    ImGui::PopClipRect();
    c.imageX = origin.x;
    c.imageY = origin.y;
    c.imageScale = sc;
    c.imageDrawn = true;
    c.inspectorHovered = hovered && st.inspector;
    if (c.inspectorHovered) {
      const ImVec2 mp = ImGui::GetIO().MousePos;
      pixelInspector(c, (mp.x - origin.x) / sc, (mp.y - origin.y) / sc);
    }
  } else {
    int w = 0, h = 0;
    const int kind = static_cast<int>(st.view);
    if (g_viewTex.serial != s.serial || g_viewTex.kind != kind) {
      if (buildView(s, st.view, w, h)) {
        g_viewTex.upload(g_scratch.data(), w, h);
        g_viewTex.kind = kind;
      } else {
        g_viewTex.kind = -1;
      }
      g_viewTex.serial = s.serial;
    }
    if (g_viewTex.kind != kind) {
      ImGui::TextDisabled("no data for this view (debug taps are off or the stage produced nothing)");
    } else {
      // Fit the width of the frame at zoom 1 (the working image is 1024 wide; Hough is rho x angle).
      const float fit = st.view == FrameViewKind::Patches ? st.zoom
                                                          : 960.0f * st.zoom / static_cast<float>(g_viewTex.w);
      const float hs = st.view == FrameViewKind::Hough ? fit * std::max(1.0f, 300.0f / static_cast<float>(g_viewTex.h) / fit) : fit;
      ImGui::Image(g_viewTex.imId(), ImVec2(static_cast<float>(g_viewTex.w) * fit, static_cast<float>(g_viewTex.h) * hs));
      if (st.view == FrameViewKind::Hough) ImGui::TextDisabled("x: rho (%d bins)   y: angle (%d bins)   colour: sqrt(votes)", s.taps.houghRho, s.taps.houghAngles);
      if (st.view == FrameViewKind::Patches) {
        ImGui::TextDisabled("first %zu CNN samples, frame colour = class:", s.taps.patches.size() / 900);
        for (int k = 0; k < 4; ++k) {
          ImGui::SameLine();
          ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(classColor(k)), "%s", core::objectClassName(static_cast<core::ObjectClass>(k)));
        }
      }
    }
  }
  ImGui::EndChild();
  ImGui::End();
}

}  // namespace saccade::ui
