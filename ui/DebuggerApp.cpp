// DebuggerApp implementation: window, ImGui setup and style, the main loop (Session::update, then
// one line per panel), keyboard shortcuts, the status bar and the --screenshot path.
//
// Index
//   [SECTION] Style
//   [SECTION] History
//   [SECTION] Main menu and status bar
//   [SECTION] Screenshot
//   [SECTION] Main loop
#include "ui/DebuggerApp.h"

#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>

#include <nlohmann/json.hpp>

#include "core/Bytes.h"
#include "core/Clock.h"
#include "core/Log.h"
#include "ui/Panels.h"
#include "vision/ImageFile.h"

namespace saccade::ui {

namespace {

// [SECTION] Style
void applyStyle() {
  ImGui::StyleColorsDark();
  ImGuiStyle& s = ImGui::GetStyle();
  s.WindowRounding = 5.0f;
  s.FrameRounding = 3.0f;
  s.GrabRounding = 3.0f;
  s.TabRounding = 3.0f;
  s.WindowPadding = ImVec2(8, 6);
  s.FramePadding = ImVec2(6, 3);
  s.ItemSpacing = ImVec2(7, 4);
  s.ScrollbarSize = 12.0f;
  ImVec4* c = s.Colors;
  c[ImGuiCol_WindowBg] = ImVec4(0.10f, 0.11f, 0.13f, 0.97f);
  c[ImGuiCol_TitleBg] = ImVec4(0.12f, 0.14f, 0.18f, 1.0f);
  c[ImGuiCol_TitleBgActive] = ImVec4(0.16f, 0.22f, 0.32f, 1.0f);
  c[ImGuiCol_MenuBarBg] = ImVec4(0.13f, 0.14f, 0.17f, 1.0f);
  c[ImGuiCol_Header] = ImVec4(0.20f, 0.30f, 0.45f, 0.70f);
  c[ImGuiCol_HeaderHovered] = ImVec4(0.26f, 0.40f, 0.60f, 0.80f);
  c[ImGuiCol_FrameBg] = ImVec4(0.17f, 0.19f, 0.23f, 1.0f);
  c[ImGuiCol_Tab] = ImVec4(0.16f, 0.20f, 0.27f, 1.0f);
  c[ImGuiCol_TabActive] = ImVec4(0.24f, 0.38f, 0.58f, 1.0f);
  c[ImGuiCol_PlotHistogram] = ImVec4(0.35f, 0.75f, 1.0f, 1.0f);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // a fixed layout each start (no docking in 1.86); screenshots are reproducible
  const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  if (std::filesystem::exists(font)) io.Fonts->AddFontFromFileTTF(font, 14.0f);
}

// [SECTION] History
void recordHistory(UiContext& c) {
  const auto& s = *c.snap;
  HistorySample h;
  h.tS = c.nowS;
  // The agent estimates in working px/s; convert to frame px/s to compare with the truth.
  const float toFrame = s.bb.workWidth > 0 ? static_cast<float>(s.bb.frameWidth) / static_cast<float>(s.bb.workWidth) : 1.0f;
  h.speedEst = s.agentSpeedPxS >= 0 ? static_cast<float>(s.agentSpeedPxS) * toFrame : -1.0f;
  h.speedTrue = s.truth.valid ? s.truth.speedPxS : -1.0f;
  h.latencyMs = static_cast<float>(s.latencyMs);
  h.pipelineMs = static_cast<float>(s.pipelineMs);
  h.fps = static_cast<float>(c.procFps);
  if (c.stageNames.size() != s.bb.stages.size()) {
    c.stageNames.clear();
    for (const auto& t : s.bb.stages) c.stageNames.push_back(t.name);
  }
  for (const auto& t : s.bb.stages) h.stageMs.push_back(static_cast<float>(t.gpuMs > 0 ? t.gpuMs : t.wallMs));
  c.history.push_back(std::move(h));
  while (!c.history.empty() && c.history.front().tS < c.nowS - 65.0) c.history.pop_front();
}

// [SECTION] Main menu and status bar
void drawMainMenu(UiContext& c) {
  UiState& st = *c.state;
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("Panels")) {
    ImGui::MenuItem("Frame view", nullptr, &st.showFrameView);
    ImGui::MenuItem("Controls", nullptr, &st.showControls);
    ImGui::MenuItem("Timeline", nullptr, &st.showTimeline);
    ImGui::MenuItem("Parameters", nullptr, &st.showParams);
    ImGui::MenuItem("Plots", nullptr, &st.showPlots);
    ImGui::MenuItem("Inspector", nullptr, &st.showInspector);
    ImGui::Separator();
    ImGui::MenuItem("ImGui demo", nullptr, &st.showImGuiDemo);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    ImGui::TextUnformatted("A autopilot   Space pause   . / Right step   Left step back (recording)");
    ImGui::TextUnformatted("R re-run pipeline on this frame   Up (held) jump by hand   Ctrl+wheel zoom");
    ImGui::EndMenu();
  }
  host::Session& s = *c.session;
  ImGui::SameLine(0, 30);
  ImGui::TextColored(ImVec4(0.55f, 0.8f, 1.0f, 1.0f), "Saccade");
  ImGui::SameLine();
  ImGui::TextDisabled("%s | %s | %s", s.backendName(), s.deviceName().c_str(), s.sourceName().c_str());
  if (s.syntheticModels()) {
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.2f, 1.0f), "| synthetic models (assets/rooftop/*.bin missing)");
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s  %s  pipeline %.1f fps  UI %.2f ms/frame (update %.1f ms)",
                s.autopilotArmed() ? "AUTOPILOT ARMED" : s.autopilot() ? "AUTOPILOT" : "manual", s.paused() ? "PAUSED" : "running", c.procFps, c.uiMsAvg, c.updateMs);
  ImGui::SameLine(ImGui::GetWindowWidth() - ImGui::CalcTextSize(buf).x - 12);
  ImGui::TextUnformatted(buf);
  ImGui::EndMainMenuBar();
}

void handleKeys(UiContext& c) {
  ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  host::Session& s = *c.session;
  // ImGui 1.86 indexes keys by the backend's codes (GLFW_KEY_*).
  if (ImGui::IsKeyPressed(GLFW_KEY_A, false)) s.post(host::cmd::SetAutopilot{!s.autopilot()});
  if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false)) s.post(host::cmd::SetPaused{!s.paused()});
  if (ImGui::IsKeyPressed(GLFW_KEY_PERIOD) || ImGui::IsKeyPressed(GLFW_KEY_RIGHT)) s.post(host::cmd::StepOnce{});
  if (ImGui::IsKeyPressed(GLFW_KEY_LEFT)) s.post(host::cmd::StepBack{});
  if (ImGui::IsKeyPressed(GLFW_KEY_R, false)) s.post(host::cmd::Rerun{});
  if (ImGui::IsKeyPressed(GLFW_KEY_UP, false)) s.post(host::cmd::HoldKey{true});
  if (ImGui::IsKeyReleased(GLFW_KEY_UP)) s.post(host::cmd::HoldKey{false});
}

// [SECTION] Screenshot
core::Status saveScreenshot(GLFWwindow* w, const std::string& path) {
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(w, &fw, &fh);
  core::Frame f;
  f.width = fw;
  f.height = fh;
  f.rgba.resize(static_cast<size_t>(fw) * static_cast<size_t>(fh) * 4);
  std::vector<uint8_t> tmp(f.rgba.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, fw, fh, GL_RGBA, GL_UNSIGNED_BYTE, tmp.data());
  const size_t row = static_cast<size_t>(fw) * 4;
  for (int y = 0; y < fh; ++y)
    std::copy_n(&tmp[static_cast<size_t>(fh - 1 - y) * row], row, &f.rgba[static_cast<size_t>(y) * row]);
  for (size_t i = 3; i < f.rgba.size(); i += 4) f.rgba[i] = 255;
  return vision::saveFrame(path, f);
}

}  // namespace

// [SECTION] Main loop
int runDebugger(const DebuggerOptions& o) {
  core::ParamRegistry params;
  auto session = host::Session::create(o.session, params, o.preset, o.sets);
  if (!session) {
    core::logError(session.error().message);
    return core::exitCode(session.error());
  }
  host::Session& s = *session.value();
  // The source named on the command line opens before the window: bad input is one line, exit 2.
  if (!o.recording.empty() || !o.window.empty()) {
    if (!o.recording.empty()) {
      s.post(host::cmd::OpenRecording{o.recording});
      if (o.seek > 0) s.post(host::cmd::Seek{o.seek});
    } else {
      s.post(host::cmd::OpenWindow{o.window});
    }
    s.update();
    if (s.sourceKind() == host::SourceKind::Game) {
      core::logError(s.lastError());
      return 2;
    }
    if (!s.lastError().empty()) core::logWarn(s.lastError());  // a damaged recording plays its intact part
  }

  glfwSetErrorCallback([](int code, const char* msg) { core::logError("glfw ", code, ": ", msg); });
  if (!glfwInit()) {
    core::logError("cannot open the debugger window (no display?); set DISPLAY or use xvfb-run");
    return 2;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 0);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  // Playing a live window: do not take the input focus from the game (XTest keys go only to a
  // focused target); the operator clicks the game to let the autopilot engage.
  glfwWindowHint(GLFW_FOCUSED, o.window.empty() ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_FOCUS_ON_SHOW, o.window.empty() ? GLFW_TRUE : GLFW_FALSE);
  GLFWwindow* window = glfwCreateWindow(o.width, o.height, "Saccade debugger", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    core::logError("cannot create the debugger window (OpenGL 3.0 context)");
    return 2;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(o.screenshot.empty() ? 1 : 0);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  applyStyle();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 130");

  UiState state;
  state.seed = static_cast<int>(o.session.seed);
  state.view = static_cast<FrameViewKind>(std::clamp(o.view, 0, 5));
  if (o.allOverlays) state.layerHoughLines = state.layerSalient = state.layerTruth = true;
  if (!o.recording.empty()) std::snprintf(state.recordingPath, sizeof state.recordingPath, "%s", o.recording.c_str());
  if (!o.window.empty()) std::snprintf(state.windowTitle, sizeof state.windowTitle, "%s", o.window.c_str());
  UiContext c;
  c.session = &s;
  c.state = &state;
  const int64_t t0 = core::monotonicNs();
  // Per UI frame: whole; without Session::update (ImGui + GL); the ImGui build alone (panels, overlays).
  std::vector<double> frameMs, drawMs, buildMs, swapMs;
  std::vector<int> vertices;  // ImGui vertices per frame
  std::deque<double> procTimes;
  int frame = 0;
  int rc = 0;
  nlohmann::json shotInfo;

  while (!glfwWindowShouldClose(window)) {
    const int64_t start = core::monotonicNs();
    glfwPollEvents();
    c.nowS = static_cast<double>(start - t0) * 1e-9;
    // The debug taps (fovea, edges, saliency, Hough, patches: ~7 MB copied or read back per frame)
    // only while a view or the pixel inspector shows them; paused, the frame is re-run to get them.
    const bool wantTaps = (state.showFrameView && state.view != FrameViewKind::Frame) || c.inspectorHovered;
    if (wantTaps != s.taps()) {
      s.post(host::cmd::SetTaps{wantTaps});
      if (wantTaps && (s.paused() || s.recording()) && c.snap && c.snap->taps.width == 0) s.post(host::cmd::Rerun{});
    }
    const int64_t u0 = core::monotonicNs();
    const bool fresh = s.update();
    c.updateMs = static_cast<double>(core::monotonicNs() - u0) * 1e-6;
    c.snap = s.snapshot();
    if (fresh && c.snap) {
      procTimes.push_back(c.nowS);
      while (procTimes.size() > 2 && procTimes.front() < c.nowS - 2.0) procTimes.pop_front();  // >= 2 frames, ~2 s
      c.procFps = procTimes.size() > 1 ? static_cast<double>(procTimes.size() - 1) / (procTimes.back() - procTimes.front()) : 0.0;
      recordHistory(c);
    }

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    handleKeys(c);
    drawMainMenu(c);
    if (state.showFrameView) drawFrameView(c, &state.showFrameView);
    if (state.showControls) drawControls(c, &state.showControls);
    if (state.showTimeline) drawTimeline(c, &state.showTimeline);
    if (state.showParams) drawParamPanel(c, &state.showParams);
    if (state.showPlots) drawPlots(c, &state.showPlots);
    if (state.showInspector) drawInspector(c, &state.showInspector);
    if (state.showImGuiDemo) ImGui::ShowDemoWindow(&state.showImGuiDemo);
    ImGui::Render();
    buildMs.push_back(static_cast<double>(core::monotonicNs() - u0) * 1e-6 - c.updateMs);
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window, &fw, &fh);
    glViewport(0, 0, fw, fh);
    glClearColor(0.06f, 0.07f, 0.08f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    ++frame;
    const bool shoot = !o.screenshot.empty() && frame >= o.frames;
    if (shoot) {
      glFinish();
      const double uiMs = static_cast<double>(core::monotonicNs() - start) * 1e-6;
      frameMs.push_back(uiMs);
      drawMs.push_back(uiMs - c.updateMs);
      if (auto st = saveScreenshot(window, o.screenshot); !st) {
        core::logError(st.error().message);
        rc = 1;
      }
      // Where the runner's true box landed in window coordinates (for the screenshot test).
      const auto& snap = c.snap;
      shotInfo["frames"] = frame;
      shotInfo["truth_valid"] = snap && snap->truth.valid && c.imageDrawn;
      if (snap && snap->truth.valid && c.imageDrawn) {
        const float sc = c.imageScale;
        shotInfo["runner_window_box"] = {c.imageX + snap->truth.runnerX * sc, c.imageY + snap->truth.runnerY * sc,
                                         snap->truth.runnerW * sc, snap->truth.runnerH * sc};
      }
      shotInfo["synthetic_models"] = s.syntheticModels();
      shotInfo["backend"] = s.backendName();
      shotInfo["processed_frames"] = snap ? snap->serial : 0;
      const char* kinds[] = {"game", "recording", "window"};
      shotInfo["source_kind"] = kinds[static_cast<int>(s.sourceKind())];
      shotInfo["source"] = s.sourceName();
      shotInfo["presses"] = s.pressMs().size();
      shotInfo["autopilot"] = s.autopilotArmed() ? "armed" : s.autopilot() ? "on" : "off";
      shotInfo["error"] = s.lastError();
      if (snap) {
        shotInfo["source_index"] = snap->sourceIndex;
        shotInfo["frame_index"] = snap->frame.index;
        shotInfo["frame_fnv1a32"] = core::fnv1a32(snap->frame.rgba.data(), snap->frame.rgba.size());
        if (c.imageDrawn)
          shotInfo["image_box"] = {c.imageX, c.imageY, static_cast<float>(snap->frame.width) * c.imageScale,
                                   static_cast<float>(snap->frame.height) * c.imageScale};
      }
    }
    const int64_t swap0 = core::monotonicNs();
    glfwSwapBuffers(window);  // llvmpipe rasterizes here (at the flush), then copies to the X window
    swapMs.push_back(static_cast<double>(core::monotonicNs() - swap0) * 1e-6);
    vertices.push_back(ImGui::GetDrawData()->TotalVtxCount);
    const int64_t end = core::monotonicNs();
    const double ms = static_cast<double>(end - start) * 1e-6;
    if (!shoot) { frameMs.push_back(ms); drawMs.push_back(ms - c.updateMs); }
    c.uiMs = ms;
    c.uiMsAvg = c.uiMsAvg == 0 ? ms : c.uiMsAvg * 0.95 + ms * 0.05;
    if (shoot) break;
  }

  if (!frameMs.empty()) {
    std::vector<double> sorted = frameMs;
    std::sort(sorted.begin(), sorted.end());
    const double mean = std::accumulate(sorted.begin(), sorted.end(), 0.0) / static_cast<double>(sorted.size());
    const double p50 = sorted[sorted.size() / 2], mx = sorted.back();
    std::vector<double> draw = drawMs, build = buildMs;
    std::sort(draw.begin(), draw.end());
    std::sort(build.begin(), build.end());
    const double drawMean = std::accumulate(draw.begin(), draw.end(), 0.0) / static_cast<double>(draw.size());
    std::vector<double> swap = swapMs;
    std::sort(swap.begin(), swap.end());
    std::sort(vertices.begin(), vertices.end());
    std::printf("ui frame time: mean %.2f ms, p50 %.2f ms, max %.2f ms over %zu frames (pipeline included, %s backend); "
                "draw only (ImGui + overlays + GL + swap): mean %.2f ms, p50 %.2f ms, of which ImGui build p50 %.2f ms, "
                "swap (GL rasterization + copy) p50 %.2f ms; %d vertices p50\n",
                mean, p50, mx, sorted.size(), s.backendName(), drawMean, draw[draw.size() / 2], build[build.size() / 2],
                swap.empty() ? 0.0 : swap[swap.size() / 2], vertices.empty() ? 0 : vertices[vertices.size() / 2]);
    if (!o.screenshot.empty()) {
      shotInfo["ui_ms_mean"] = mean;
      shotInfo["ui_ms_p50"] = p50;
      shotInfo["ui_ms_max"] = mx;
      shotInfo["draw_ms_mean"] = drawMean;
      shotInfo["draw_ms_p50"] = draw[draw.size() / 2];
      shotInfo["build_ms_p50"] = build[build.size() / 2];
      shotInfo["swap_ms_p50"] = swap.empty() ? 0.0 : swap[swap.size() / 2];
      shotInfo["vertices_p50"] = vertices.empty() ? 0 : vertices[vertices.size() / 2];
      std::string jp = o.screenshot;
      if (jp.size() > 4 && jp.substr(jp.size() - 4) == ".png") jp.resize(jp.size() - 4);
      std::ofstream(jp + ".json") << shotInfo.dump(1) << "\n";
      std::printf("screenshot %s (%d frames)\n", o.screenshot.c_str(), frame);
    }
  }
  releaseFrameViewTextures();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return rc;
}

}  // namespace saccade::ui
