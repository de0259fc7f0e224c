// The rooftop agent (thesis 3.3.3, Canabalt): the visual task executive's rules as a plugin. Each
// processed frame it finds the runner, the rooftop under it and the next one, the first obstacle
// (FIFO: a gap or an object, whichever comes first), estimates the scroll speed, decides when and
// how long to press jump, and where to look next (look at the runner, scan right along the roof,
// track the obstacle, jump, look right again). Sees only the percept (pixels-derived data).
// Units: working px (x right, y down) and seconds, unless a name says otherwise.
#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "sdk/Agent.h"
#include "sdk/FixationHistory.h"
#include "sdk/JumpPhysics.h"
#include "sdk/JumpPlanner.h"
#include "sdk/NotePad.h"
#include "sdk/PerceptionLog.h"
#include "sdk/ScreenDetector.h"
#include "sdk/SpeedEstimator.h"
#include "sdk/Units.h"

#ifndef SACCADE_ASSET_DIR
#define SACCADE_ASSET_DIR "assets"
#endif

namespace saccade::agent::rooftop {

using namespace saccade::agent::sdk;

namespace {

// Overlay colours (0xRRGGBBAA) and layer ids the UI can toggle.
constexpr uint32_t kGreen = 0x30e030ff, kYellow = 0xf0e020ff, kBlue = 0x4080ffff, kRed = 0xff3030ff,
                   kWhite = 0xffffffff, kCyan = 0x30e0e0ff;
enum Layer : int32_t { kLayerLines = 1, kLayerObjects = 2, kLayerPlan = 3, kLayerGaze = 4 };

struct Roof {
  float x0 = 0, x1 = 0, y = 0;  // the top edge, working px
  int length = 0;
};

struct Obstacle {
  enum Kind { Gap, Crate, Bomb } kind = Gap;
  float x = 0, y = 0;  // object centroid, or the end of the roof for a gap
};

const char* obstacleName(Obstacle::Kind k) { return k == Obstacle::Gap ? "gap" : k == Obstacle::Crate ? "crate" : "bomb"; }

}  // namespace

class RooftopAgent final : public Agent {
 public:
  void declareParams(Host& h) override {
    h.declareFloat("runner_max_x", 320, 50, 1024, "px", "Runner detections right of this are ignored (it stays in the left part).");
    h.declareFloat("runner_start_gaze_x", 120, 0, 1024, "px", "Gaze x at the start of a game (primed for the runner on the left).");
    h.declareFloat("roof_below_max_px", 40, 2, 200, "px", "The current roof is the nearest edge at most this far below the runner centre.");
    h.declareFloat("roof_min_length_px", 60, 5, 1024, "px", "Shorter horizontal edges are not rooftops.");
    h.declareFloat("next_roof_min_gap_px", 6, 0, 200, "px", "The next roof starts at least this far right of the current one.");
    h.declareFloat("next_roof_max_rise_px", 150, 0, 256, "px", "The next roof can be at most this much higher than the current one.");
    h.declareFloat("runner_half_width_px", 12, 1, 60, "px", "Half the runner's width: its front edge is centre + this.");
    h.declareFloat("object_on_roof_px", 70, 5, 200, "px", "Objects whose centre is at most this far above the roof stand on it.");
    h.declareFloat("crate_half_width_px", 20, 2, 80, "px", "Half a crate's width.");
    h.declareFloat("bomb_half_width_px", 24, 2, 80, "px", "Half a bomb's width.");
    h.declareFloat("crate_clearance_px", 10, 0, 100, "px", "Height cleared over a crate's top.");
    h.declareFloat("bomb_height_px", 90, 10, 200, "px", "Height to clear over a bomb (its hitbox stands high above the roof).");
    h.declareBool("jump_crates", true, "Jump over crates (a hit costs 30% of the speed).");
    h.declareFloat("clearance_px", 6, 0, 60, "px", "Extra height over the next roof's edge.");
    h.declareFloat("landing_margin_px", 14, 0, 200, "px", "Aim this far past the start of the next roof.");
    h.declareFloat("latency_s", 0.0, 0, 0.2, "s", "Time from capture to the press taking effect.");
    h.declareFloat("max_lead_s", 0.30, 0.02, 2.0, "s", "Plan a jump only this close (in time) to the take-off edge.");
    h.declareFloat("scan_step_px", 60, 5, 400, "px", "How far the gaze moves right per frame while scanning the roof.");
    h.declareFloat("airborne_timeout_s", 1.6, 0.2, 5.0, "s", "Longest a jump is assumed to last before the runner is searched for again.");
    h.declareFloat("speed_match_tolerance_px", 1.5, 0.2, 10, "px", "Landmark displacements within this agree.");
    h.declareBool("speed_use_objects", true, "Use object centroids as speed landmarks (besides roof ends and walls).");
    h.declareBool("log_perception", false, "Write the perception log for saccade fit-jumps (file from SACCADE_PERCEPTION_LOG).");
    auto physics = loadJumpPhysics(std::string(SACCADE_ASSET_DIR) + "/rooftop/physics.toml");
    if (physics) m_physics = physics.value();
    reset();
  }

  void reset() override {
    m_speed.reset();
    m_runner.reset();
    m_roof.reset();
    m_nextRoof.reset();
    m_airborneUntilS = -1;
    m_scanX = 0;
    m_gameOverSent = false;
    m_history.clear();
    m_pad.clear();
    m_lastPlan = JumpPlan{};
  }

  void tick(const Percept& p, Action& a) override {
    const double nowS = nsToS(p.nowNs());
    readParams();
    const float W = static_cast<float>(p.workWidth());

    // Screen state (thesis 3.4.4): game over and pause by pixel counts of the source frame.
    ScreenState screen = ScreenState::Playing;
    if (p.frameRgba()) screen = classifyScreen(countScreen(p.frameRgba(), p.frameWidth(), p.frameHeight(), m_screenParams), m_screenParams);
    const bool newGameOver = m_stats.onFrame(p.captureNs(), screen);
    if (screen == ScreenState::GameOver) {
      a.setGameOver(true);
      if (newGameOver || !m_gameOverSent) {
        a.requestRestart();
        m_gameOverSent = true;
        host().info(m_stats.finished().empty() ? "game over" : m_stats.finished().back().summary().c_str());
      }
      a.gaze(m_startGazeX, static_cast<float>(p.workHeight()) * 0.5f);
      return;
    }
    if (m_gameOverSent) reset();  // a new game is on screen
    if (screen == ScreenState::Paused) {
      a.setPaused(true);
      a.gaze(p.gazeX(), p.gazeY());
      return;
    }

    // 1. The runner: the best-supported runner detection in the left part of the screen.
    std::optional<saccade_object> runner;
    for (const auto& o : p.objects())
      if (o.cls == SACCADE_CLASS_RUNNER && o.x <= m_runnerMaxX && (!runner || o.support > runner->support)) runner = o;
    if (runner) m_runner = Pt{runner->x, runner->y, nowS};

    // 2. Rooftops: the nearest long horizontal edge just below the runner, and the next one.
    updateRoofs(p);

    // 3. Speed from landmarks: object centroids, roof edge endpoints away from the borders, walls.
    std::vector<Landmark> marks;
    if (host().flag("speed_use_objects", true))
      for (const auto& o : p.objects())
        if (o.cls != SACCADE_CLASS_RUNNER) marks.push_back({o.x, LandmarkKind::Object});
    for (const auto& l : p.lines()) {
      if (l.horizontal) {
        if (l.x0 > 4) marks.push_back({l.x0, LandmarkKind::EdgeStart});
        if (l.x1 < W - 5) marks.push_back({l.x1, LandmarkKind::EdgeEnd});
      } else {
        marks.push_back({(l.x0 + l.x1) * 0.5f, LandmarkKind::Object});
      }
    }
    m_speed.update(p.captureNs(), marks);
    const double v = m_speed.valid() ? m_speed.speedPxPerS() : 0.0;

    // 4. The first obstacle ahead on this roof (FIFO): an object on the roof, else the roof's end.
    const bool airborne = nowS < m_airborneUntilS;
    std::optional<Obstacle> obstacle;
    if (m_roof && m_runner) {
      const float front = m_runner->x + m_runnerHalfW;
      for (const auto& o : p.objects()) {
        if (o.cls != SACCADE_CLASS_NON_LETHAL && o.cls != SACCADE_CLASS_LETHAL) continue;
        const bool onRoof = o.x > front - 4 && o.x < m_roof->x1 + 10 && o.y < m_roof->y && o.y > m_roof->y - m_objectOnRoof;
        if (!onRoof || (o.cls == SACCADE_CLASS_NON_LETHAL && !m_jumpCrates)) continue;
        if (!obstacle || o.x < obstacle->x)
          obstacle = Obstacle{o.cls == SACCADE_CLASS_LETHAL ? Obstacle::Bomb : Obstacle::Crate, o.x, o.y};
      }
      if (!obstacle && m_roof->x1 < W - 4) obstacle = Obstacle{Obstacle::Gap, m_roof->x1, m_roof->y};
    }

    // 5. Jump decision (thesis 3.4.2).
    int64_t pressNs = 0;
    if (obstacle && m_runner && m_roof && !airborne && !p.keyHeld(SACCADE_ACTION_JUMP) && v > 1.0) {
      JumpTarget t;
      t.runnerFrontX = m_runner->x + m_runnerHalfW;
      if (obstacle->kind == Obstacle::Gap) {
        t.takeoffEndX = m_roof->x1;
        if (m_nextRoof) {
          t.landingX = m_nextRoof->x0;
          t.heightPx = m_roof->y - m_nextRoof->y;
        } else {  // the next roof is not visible yet: plan for a level roof just past the edge
          t.landingX = m_roof->x1 + 40;
          t.heightPx = 0;
        }
      } else {
        const float half = obstacle->kind == Obstacle::Bomb ? m_bombHalfW : m_crateHalfW;
        t.takeoffEndX = obstacle->x - half;
        t.landingX = obstacle->x + half;
        t.heightPx = obstacle->kind == Obstacle::Bomb ? m_bombHeight : 2.0 * (m_roof->y - obstacle->y) + m_crateClearance;
      }
      const JumpPlan plan = m_planner.plan(v, t);
      m_lastPlan = plan;
      if (plan.decision != JumpDecision::NotYet && plan.pressS > 0) {
        a.holdSeconds(plan.pressS);
        pressNs = static_cast<int64_t>(std::llround(plan.pressS * 1e9));
        m_stats.onJump(plan.pressS);
        m_airborneUntilS = nowS + std::min(m_airborneTimeout, plan.targetT + 0.4);
        m_lastJump = {t, plan, m_runner->x, m_roof->y};
        m_scanX = 0;  // look right again: the next obstacle
      }
    }

    // 6. Where to look next.
    float gx = m_startGazeX, gy = static_cast<float>(p.workHeight()) * 0.6f;
    if (m_runner) {
      gx = m_runner->x + 120;
      gy = m_roof ? m_roof->y : m_runner->y;
    }
    if (obstacle && !airborne) {
      // Track the obstacle, but keep the runner near the fovea edge: look between them.
      gx = std::min(obstacle->x, (m_runner ? m_runner->x : 0) + 360);
      gy = obstacle->y;
    } else if (m_roof && !airborne) {
      // Scan right along the roof until its end or an obstacle comes into view.
      m_scanX = std::min(m_scanX + m_scanStep, W - (m_runner ? m_runner->x : 0));
      gx = (m_runner ? m_runner->x : 0) + std::max(120.0f, m_scanX);
      gy = m_roof->y;
    } else if (airborne && m_nextRoof) {
      gx = m_nextRoof->x0 + 60;
      gy = m_nextRoof->y;
    }
    gx = std::clamp(gx, 0.0f, W - 1);
    gy = std::clamp(gy, 0.0f, static_cast<float>(p.workHeight() - 1));
    a.gaze(gx, gy);
    m_history.push({p.captureNs(), p.gazeX(), p.gazeY(), runner ? 1u : 0u, static_cast<int32_t>(p.objects().size())});

    // 7. Debug output: overlays, notepad (tWM), perception log.
    drawOverlays(p, a, obstacle);
    m_pad.set("speed_px_s", v, 1);
    m_pad.set("speed_valid", m_speed.valid() ? "yes" : "no");
    m_pad.set("runner", m_runner ? fmt("%.0f,%.0f%s", m_runner->x, m_runner->y, runner ? "" : " (remembered)") : "not found");
    m_pad.set("roof", m_roof ? fmt("%.0f..%.0f @%.0f", m_roof->x0, m_roof->x1, m_roof->y) : "-");
    m_pad.set("next_roof", m_nextRoof ? fmt("%.0f..%.0f @%.0f", m_nextRoof->x0, m_nextRoof->x1, m_nextRoof->y) : "-");
    m_pad.set("obstacle", obstacle ? fmt("%s at %.0f", obstacleName(obstacle->kind), obstacle->x) : "-");
    m_pad.set("airborne", airborne ? "yes" : "no");
    m_pad.set("plan", toString(m_lastPlan.decision));
    m_pad.set("plan_press_s", m_lastPlan.pressS, 3);
    m_pad.set("plan_apex_px", m_lastPlan.apexY, 1);
    m_pad.set("jumps", static_cast<double>(m_stats.current().jumps), 0);
    m_pad.set("physics", m_physics.source);
    m_pad.appendTo(a.raw());
    if (m_log.isOpen()) {
      PerceptionRecord r;
      r.tNs = p.captureNs();
      r.runnerFound = runner.has_value();
      r.runnerX = runner ? runner->x : 0;
      r.runnerY = runner ? runner->y : 0;
      r.scrollY = 0;
      r.speedPxPerS = v;
      r.jumpHeld = p.keyHeld(SACCADE_ACTION_JUMP);
      r.pressNs = pressNs;
      m_log.write(r);
    }
  }

 private:
  struct Pt { float x, y; double tS; };
  struct LastJump { JumpTarget target; JumpPlan plan; float x, roofY; };

  static std::string fmt(const char* f, double a, double b, const char* c = "") {
    char buf[96];
    std::snprintf(buf, sizeof buf, f, a, b, c);
    return buf;
  }
  static std::string fmt(const char* f, double a, double b, double c) {
    char buf[96];
    std::snprintf(buf, sizeof buf, f, a, b, c);
    return buf;
  }
  static std::string fmt(const char* f, const char* s, double a) {
    char buf[96];
    std::snprintf(buf, sizeof buf, f, s, a);
    return buf;
  }

  void readParams() {
    const Host& h = host();
    m_runnerMaxX = static_cast<float>(h.number("runner_max_x", 320));
    m_startGazeX = static_cast<float>(h.number("runner_start_gaze_x", 120));
    m_roofBelowMax = static_cast<float>(h.number("roof_below_max_px", 40));
    m_roofMinLength = static_cast<float>(h.number("roof_min_length_px", 60));
    m_nextRoofMinGap = static_cast<float>(h.number("next_roof_min_gap_px", 6));
    m_nextRoofMaxRise = static_cast<float>(h.number("next_roof_max_rise_px", 150));
    m_runnerHalfW = static_cast<float>(h.number("runner_half_width_px", 12));
    m_objectOnRoof = static_cast<float>(h.number("object_on_roof_px", 70));
    m_crateHalfW = static_cast<float>(h.number("crate_half_width_px", 20));
    m_bombHalfW = static_cast<float>(h.number("bomb_half_width_px", 24));
    m_crateClearance = static_cast<float>(h.number("crate_clearance_px", 10));
    m_bombHeight = static_cast<float>(h.number("bomb_height_px", 90));
    m_jumpCrates = h.flag("jump_crates", true);
    m_scanStep = static_cast<float>(h.number("scan_step_px", 60));
    m_airborneTimeout = h.number("airborne_timeout_s", 1.6);
    JumpPlannerParams jp;
    jp.clearancePx = h.number("clearance_px", 6);
    jp.landingMarginPx = h.number("landing_margin_px", 14);
    jp.latencyS = h.number("latency_s", 0.0);
    jp.maxLeadS = h.number("max_lead_s", 0.30);
    m_planner.setPhysics(m_physics);
    m_planner.setParams(jp);
    SpeedEstimatorParams sp = m_speed.params();
    sp.matchTolerancePx = h.number("speed_match_tolerance_px", 1.5);
    m_speed.setParams(sp);
    const bool wantLog = h.flag("log_perception", false);
    if (wantLog && !m_log.isOpen()) {
      const char* path = std::getenv("SACCADE_PERCEPTION_LOG");
      if (path && *path) {
        if (auto st = m_log.open(path); !st) host().warn(st.error().message.c_str());
      }
    } else if (!wantLog && m_log.isOpen()) {
      m_log.close();
    }
  }

  void updateRoofs(const Percept& p) {
    if (!m_runner) return;
    std::optional<Roof> roof;
    for (const auto& l : p.lines()) {
      if (!l.horizontal || static_cast<float>(l.length_px) < m_roofMinLength) continue;
      const float y = (l.y0 + l.y1) * 0.5f;
      const bool under = l.x0 <= m_runner->x + 4 && l.x1 >= m_runner->x - 4;
      const bool below = y >= m_runner->y - 2 && y <= m_runner->y + m_roofBelowMax;
      if (under && below && (!roof || y < roof->y)) roof = Roof{l.x0, l.x1, y, l.length_px};
    }
    if (roof) m_roof = roof;
    if (!m_roof) return;
    std::optional<Roof> next;
    for (const auto& l : p.lines()) {
      if (!l.horizontal || static_cast<float>(l.length_px) < m_roofMinLength * 0.5f) continue;
      const float y = (l.y0 + l.y1) * 0.5f;
      if (l.x0 < m_roof->x1 + m_nextRoofMinGap || y < m_roof->y - m_nextRoofMaxRise) continue;
      if (!next || l.x0 < next->x0 - 2 || (std::abs(l.x0 - next->x0) <= 2 && y < next->y)) next = Roof{l.x0, l.x1, y, l.length_px};
    }
    m_nextRoof = next;
  }

  void drawOverlays(const Percept& p, Action& a, const std::optional<Obstacle>& obstacle) {
    for (const auto& l : p.lines()) {
      const float y = (l.y0 + l.y1) * 0.5f;
      uint32_t c = kBlue;
      if (m_roof && std::abs(y - m_roof->y) < 2 && std::abs(l.x1 - m_roof->x1) < 3) c = kGreen;
      else if (m_nextRoof && std::abs(y - m_nextRoof->y) < 2 && std::abs(l.x0 - m_nextRoof->x0) < 3) c = kYellow;
      a.line(l.x0, l.y0, l.x1, l.y1, c, kLayerLines);
    }
    if (m_runner) a.cross(m_runner->x, m_runner->y, 8, kGreen, kLayerObjects, "runner");
    if (obstacle) a.circle(obstacle->x, obstacle->y, 10, obstacle->kind == Obstacle::Crate ? kBlue : kRed, kLayerObjects, obstacleName(obstacle->kind));
    if (m_lastPlan.decision != JumpDecision::NotYet && m_runner && m_roof && p.keyHeld(SACCADE_ACTION_JUMP)) {
      const auto pts = m_planner.trajectory(m_lastPlan, m_lastJump.x, m_lastJump.roofY, 120, 24);
      for (const auto& q : pts) a.polylinePoint(static_cast<float>(q.t), static_cast<float>(q.y), kCyan, kLayerPlan);
    }
    a.circle(p.gazeX(), p.gazeY(), 37.5f, kWhite, kLayerGaze, "fovea");
  }

  // Parameters (read each frame: the host applies edits between frames).
  float m_runnerMaxX = 320, m_startGazeX = 120, m_roofBelowMax = 40, m_roofMinLength = 60, m_nextRoofMinGap = 6,
        m_nextRoofMaxRise = 150, m_runnerHalfW = 12, m_objectOnRoof = 70, m_crateHalfW = 20, m_bombHalfW = 24,
        m_crateClearance = 10, m_bombHeight = 90, m_scanStep = 60;
  bool m_jumpCrates = true;
  double m_airborneTimeout = 1.6;

  JumpPhysics m_physics = defaultRooftopPhysics();
  JumpPlanner m_planner;
  SpeedEstimator m_speed;
  ScreenDetectorParams m_screenParams;
  GameStatsTracker m_stats;
  NotePad m_pad;
  FixationHistory m_history{64};
  PerceptionLogWriter m_log;

  std::optional<Pt> m_runner;
  std::optional<Roof> m_roof, m_nextRoof;
  double m_airborneUntilS = -1;
  float m_scanX = 0;
  bool m_gameOverSent = false;
  JumpPlan m_lastPlan;
  LastJump m_lastJump{};
};

}  // namespace saccade::agent::rooftop

SACCADE_DEFINE_AGENT(saccade::agent::rooftop::RooftopAgent, "rooftop", "rooftop")
