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
#include <deque>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sdk/Agent.h"
#include "sdk/CharacterPrime.h"
#include "sdk/FixationHistory.h"
#include "sdk/JumpPhysics.h"
#include "sdk/JumpPlanner.h"
#include "sdk/NotePad.h"
#include "sdk/PerceptionLog.h"
#include "sdk/ScreenDetector.h"
#include "sdk/ScanLine.h"
#include "sdk/ScrollShift.h"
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
  float ceilingY = -1;  // a hallway: its ceiling's underside over the start, working px (< 0: none seen)
};

struct Obstacle {
  enum Kind { Gap, Crate, Bomb } kind = Gap;
  float x = 0, y = 0;  // object centroid, or the end of the roof for a gap
  float x0 = 0, x1 = 0, top = 0;  // the object's extent and top (pixel obstacles; 0 width: unknown)
};

const char* obstacleName(Obstacle::Kind k) { return k == Obstacle::Gap ? "gap" : k == Obstacle::Crate ? "crate" : "bomb"; }

}  // namespace

class RooftopAgent final : public Agent {
 public:
  void declareParams(Host& h) override {
    h.declareFloat("runner_max_x", 320, 50, 1024, "px", "Runner detections right of this are ignored (it stays in the left part).");
    h.declareFloat("runner_start_gaze_x", 120, 0, 1024, "px", "Gaze x at the start of a game (primed for the runner on the left).");
    h.declareFloat("roof_below_max_px", 40, 2, 200, "px", "The current roof is the nearest edge at most this far below the runner's feet.");
    h.declareFloat("roof_above_foot_px", 4, 0, 50, "px", "... or at most this far above them (edge localization).");
    h.declareFloat("runner_foot_px", 19, 0, 60, "px", "CNN runner detections: the feet are this far below the detected centre.");
    h.declareFloat("roof_min_length_px", 60, 5, 1024, "px", "Shorter horizontal edges are not rooftops.");
    h.declareFloat("next_roof_min_gap_px", 6, 0, 200, "px", "The next roof starts at least this far right of the current one.");
    h.declareFloat("next_roof_max_rise_px", 150, 0, 256, "px", "The next roof can be at most this much higher than the current one.");
    h.declareFloat("runner_half_width_px", 12, 1, 60, "px", "Half the runner's width: its front edge is centre + this.");
    h.declareFloat("object_on_roof_px", 70, 5, 200, "px", "Objects whose centre is at most this far above the roof stand on it.");
    h.declareFloat("crate_half_width_px", 20, 2, 80, "px", "Half a crate's width.");
    h.declareFloat("bomb_half_width_px", 24, 2, 80, "px", "Half a bomb's width.");
    h.declareFloat("crate_clearance_px", 10, 0, 100, "px", "Height cleared over a crate's top.");
    h.declareFloat("bomb_height_px", 90, 10, 200, "px", "Height to clear over a bomb (its hitbox stands high above the roof).");
    h.declareBool("jump_crates", true, "Jump over crates, never under a ceiling (a hit costs 30% of the speed and the next gap was sized for the old speed); see crate_jump_after_hit_s: jumping every crate lost (seeds 1-20 at cap 5000: 2667 -> 2004 m mean).");
    h.declareFloat("crate_gap_margin_px", 40, 0, 400, "px", "With crate_runup_s 0: a crate whose smallest jump would land within this of the roof's end (or past it) is jumped together with the gap.");
    h.declareFloat("crate_jump_after_hit_s", 2, 0, 30, "s", "jump_crates: jump a crate only within this long after a crate hit (a second hit is what leaves the runner too slow for the next gap; a single one costs 30% of the speed and is survivable; 0: every crate). 100 seeds at cap 50000: 2716 m (no crate jumps) -> 3419 m (3 s); 3 -> 2 s: 6211.0 -> 6699.3 m.");
    h.declareFloat("crate_min_lead_s", 0.05, 0, 1, "s", "jump_crates: a crate less than this ahead (at the plan speed) of where a press takes effect is the one being hit (its hit arms the crate jumps); it is pressed at only with another crate within crate_cluster_s behind it (the hit does not stop the rise: the press jumps the rest of the cluster), else run into (a lone press there flies off at 0.7x the plan speed). 0: always pressed.");
    h.declareFloat("crate_cluster_s", 0.4, 0, 2, "s", "crate_min_lead_s: the next crate within this (at the plan speed) past the far side of the one being hit makes a cluster.");
    h.declareFloat("crate_runup_s", 0.25, 0.0, 2.0, "s", "Landing-aware crate jumps (jump_crates): the planned jump must land this long (at the speed) before the roof's end, else one jump over crate and gap if it reaches, else none (0: the crate_gap_margin_px rule).");
    h.declareFloat("clearance_px", 16, 0, 60, "px", "Extra height over the next roof's edge.");
    h.declareFloat("landing_margin_px", 40, 0, 200, "px", "Aim this far past the start of the next roof.");
    h.declareFloat("latency_s", 0.0, 0, 0.2, "s", "Extra time from capture to the press taking effect (the frame's own processing time, now - capture, is always added).");
    h.declareBool("unseen_max_jump", true, "No next roof in view at a gap: the biggest jump at the last moment (else plan for a level roof unseen_landing_px past the edge).");
    h.declareFloat("unseen_landing_px", 40, 0, 1024, "px", "With unseen_max_jump off: the assumed landing distance past the edge.");
    h.declareFloat("max_jump_extra_s", 3.0 / 60.0, 0.0, 0.35, "s", "The biggest jump holds the key this long past the press limit at the plan speed (the game ends the rise at its own limit; a hold ending early, the plan speed up to ~10% low or one 60 Hz step fewer, loses ~8 px of rise per step).");
    h.declareFloat("tap_press_s", 0.06, 0.0, 0.1, "s", "A jump needing at most tap_height_px presses this long (a tap: 1-5 frames held rise at the slow speed only, 25-45 px; the 0.1 s min press rises 85 px and flies far past a lower roof's start); 0: no taps.");
    h.declareFloat("tap_height_px", 35, 0, 85, "px", "The least apex of a tap_press_s press (3-4 frames held: 35-40 px).");
    h.declareFloat("max_lead_s", 0.30, 0.02, 2.0, "s", "Plan a jump only this close (in time) to the take-off edge.");
    h.declareFloat("scan_step_px", 60, 5, 400, "px", "How far the gaze moves right per frame while scanning the roof.");
    h.declareFloat("airborne_timeout_s", 1.6, 0.2, 5.0, "s", "Longest a jump is assumed to last before the runner is searched for again.");
    h.declareFloat("ground_tolerance_px", 3, 0, 30, "px", "Feet this close to the roof line under the runner: landed (pixel roofs).");
    h.declareFloat("ground_bob_px", 5, 0, 30, "px", "The run cycle lifts the lowest runner pixel up to 4 px above the roof line for ~7 frames in a row: feet up to this far above the line count as on the ground ...");
    h.declareFloat("ground_sticky_s", 0.15, 0, 2, "s", "... if they were within ground_tolerance_px after the last press, at most this long ago (a runner leaves the roof upwards only by a press; 0: off).");
    h.declareFloat("speed_match_tolerance_px", 1.5, 0.2, 10, "px", "Landmark displacements within this agree.");
    h.declareBool("speed_use_objects", true, "Use object centroids as speed landmarks (besides roof ends and walls).");
    h.declareBool("speed_pixel_shift", true, "Speed from the pixel shift of the building band between frames (else from Hough/CNN landmarks).");
    h.declareFloat("shift_band_offset_px", 3, 0, 100, "px", "The pixel-shift band starts this far below the lower of the two roofs.");
    h.declareFloat("shift_band_px", 96, 4, 256, "px", "Height of the pixel-shift band.");
    h.declareFloat("shift_search_gain", 1.5, 1.0, 4.0, "", "The pixel shift is searched up to this times one game frame of motion at the current speed (+8 px).");
    h.declareBool("shift_skip_repeats", true, "A picture identical to the previous one (the capture outran the game) is no measurement; the shift of the next new one is searched from shift_min_frac of a game frame of motion.");
    h.declareFloat("shift_min_frac", 0.5, 0.0, 1.0, "", "With shift_skip_repeats: the smallest shift searched, as a fraction of one game frame of motion at the current speed (0: from no motion).");
    h.declareFloat("speed_cue_gain", 19.5, 0, 100, "1/s", "Camera-lag cue: the runner's screen x predicts the speed as gain * x + offset (0: off); the pixel shift is searched around it.");
    h.declareInt("speed_cue_persist_frames", 2, 1, 30, "frames", "The camera-lag cue replaces the estimate (beyond speed_cue_trust) only after this many frames in a row of disagreement (the run cycle moves the runner blob for single frames; 1: at once). A stale estimate yields at once.");
    h.declareInt("plan_cue_frames", 10, 0, 60, "frames", "A jump is planned at no more than the median camera-lag cue of this many frames (0: off) ...");
    h.declareFloat("plan_cue_margin", 0.05, 0.0, 1.0, "", "... times 1 + this: the pixel-shift estimate runs 8-20% fast for a while after crate hits and landings (a fast estimate plans the landing too early: a wall), the cue's median does not; a slow one only lands farther.");
    h.declareFloat("speed_cue_offset", -251, -2000, 2000, "px/s", "Camera-lag cue: the offset of the prediction.");
    h.declareFloat("speed_cue_trust", 0.2, 0.0, 10.0, "", "The speed used is the pixel-shift estimate within this fraction of the camera-lag cue, else the cue.");
    h.declareFloat("speed_cue_low", 0.6, 0.0, 1.0, "", "Camera-lag cue: the smallest shift searched, as a fraction of the predicted one.");
    h.declareFloat("speed_cue_high", 1.5, 1.0, 4.0, "", "Camera-lag cue: the largest shift searched, as a multiple of the predicted one (+4 px).");
    h.declareBool("hit_detect", true, "Crate hits: a crate ahead on the roof reaching the runner's front while it runs scales the speed estimate by hit_speed_factor at once (else the averages lag the slowdown by ~1 s and the next gap is sized for the old speed).");
    h.declareFloat("hit_speed_factor", 0.7, 0.1, 1.0, "", "The speed after a crate hit, as a fraction of the speed before it.");
    h.declareFloat("hit_reach_px", 16, 0, 100, "px", "A tracked crate that vanishes within this of the runner's front (predicted) was hit.");
    h.declareFloat("hit_hold_s", 0.4, 0.0, 2.0, "s", "After a crate hit the camera-lag cue (lagging the camera) does not replace the speed for this long.");
    h.declareBool("landing_hit_detect", true, "Crate hits at the landing point (the crate is under the runner on the first frame after landing, so it was never tracked): the camera-lag cue below landing_hit_ratio of the speed at the landing for landing_hit_count frames in a row within landing_hit_window_s after it is a hit (the estimate rescaled as for a tracked hit; one per landing). The pixel shift cannot tell: one source px per capture is ~180 px/s.");
    h.declareFloat("landing_hit_window_s", 0.3, 0.0, 2.0, "s", "landing_hit_detect: how long after a landing the cue is compared.");
    h.declareFloat("landing_hit_ratio", 0.85, 0.0, 1.0, "", "landing_hit_detect: a cue below this fraction of the speed at the landing counts (a hit: 0.7, reached by the camera's lag in ~0.1 s).");
    h.declareInt("landing_hit_count", 3, 1, 20, "", "landing_hit_detect: this many frames in a row below the ratio make a hit.");
    h.declareFloat("speed_stale_s", 0.25, 0.0, 5.0, "s", "A pixel-shift estimate without a measurement for this long yields to the camera-lag cue (0: never).");
    h.declareFloat("shift_max_residual", 0.6, 0.05, 2.0, "", "A pixel shift whose profile difference exceeds this fraction of the profile level is no measurement.");
    h.declareBool("runner_prime_colour", true, "Find the runner by its primed colour in the left part of the frame (else the CNN's runner detections).");
    h.declareInt("runner_colour", 0x24242c, 0, 0xffffff, "rgb", "The runner's primed colour (0xRRGGBB).");
    h.declareInt("runner_colour_tolerance", 3, 0, 64, "", "Per-channel tolerance of the primed colour.");
    h.declareInt("runner_min_pixels", 12, 1, 1000, "px", "Fewer sampled pixels of the primed colour: runner not found.");
    h.declareBool("roof_from_pixels", true, "Rooftops by scanning the source frame for the roof-edge colours (else the Hough segments).");
    h.declareInt("roof_colour", 0x74747f, 0, 0xffffff, "rgb", "The colour of a rooftop's top edge (0xRRGGBB).");
    h.declareInt("crane_colour", 0x3a3a44, 0, 0xffffff, "rgb", "The colour of a crane beam's top (0xRRGGBB).");
    h.declareInt("roof_colour_tolerance", 2, 0, 64, "", "Per-channel tolerance of the roof colours.");
    h.declareInt("roof_scan_gap_px", 8, 0, 100, "screen px", "Other pixels up to this wide do not end a roof while scanning right.");
    h.declareInt("occluder_colour", 0x1d1d23, 0, 0xffffff, "rgb", "Foreground girders (0xRRGGBB): any run of them does not end a roof.");
    h.declareFloat("same_roof_dy_px", 6, 0, 50, "px", "A roof line this close in height to the one under the runner is the same roof (buildings are never level; screen shake moves both): the roof goes on past a gap in its line (0: off).");
    h.declareFloat("next_roof_min_width_px", 64, 0, 1024, "px", "A next roof narrower than this that ends in view is no building (a flying crate; buildings are 6 tiles = 205 px wide or more): searched past (0: off).");
    h.declareInt("next_roof_min_run_px", 10, 1, 200, "screen px", "The next roof's edge is a run of roof colour at least this long.");
    h.declareBool("obstacles_from_pixels", true, "Crates and bombs on the roof by their colours on the source frame (else the CNN's detections).");
    h.declareInt("crate_colour", 0x6a6a76, 0, 0xffffff, "rgb", "A crate's main colour (0xRRGGBB).");
    h.declareInt("crate_light_colour", 0x8a8a96, 0, 0xffffff, "rgb", "A crate's light colour (0xRRGGBB).");
    h.declareInt("bomb_colour", 0x303039, 0, 0xffffff, "rgb", "A bomb's colour (0xRRGGBB).");
    h.declareInt("object_colour_tolerance", 1, 0, 64, "", "Per-channel tolerance of the object colours.");
    h.declareInt("object_min_pixels", 3, 1, 100, "screen px", "An object starts at a column with at least this many pixels of its colours.");
    h.declareFloat("scroll_match_px", 12, 1, 100, "px", "Vertical scroll: a roof edge matches the previous frame's within this (+ a quarter of the scroll).");
    h.declareInt("roof_occlusion_px", 200, 0, 1000, "screen px", "A roof's line that reappears on the same row within this, over an unbroken facade, is the same roof (clutter hid it).");
    h.declareFloat("roof_end_jump_px", 24, 0, 1024, "px", "A roof end this far left of its predicted place is held at the prediction (0: off) ...");
    h.declareInt("roof_end_hold_frames", 60, 0, 100, "frames", "... for at most this many frames in a row (a crate flying off after a hit hides the line for up to ~0.7 s).");
    h.declareInt("facade_probe_px", 6, 1, 40, "screen px", "The facade is compared this far below the roof line.");
    h.declareInt("facade_tolerance", 12, 0, 128, "", "Per-channel tolerance of the facade comparison.");
    h.declareBool("require_ground", true, "Plan a jump only with the runner's feet on the roof line under it (within ground_tolerance_px).");
    h.declareBool("ceiling_check", true, "Look for sky above the runner; without it (a hallway) jump a gap only at the last moment, and no crates.");
    h.declareInt("sky_colour", 0xb0b0bf, 0, 0xffffff, "rgb", "The sky's colour (0xRRGGBB).");
    h.declareInt("sky_colour_tolerance", 6, 0, 64, "", "Per-channel tolerance of the sky colour.");
    h.declareFloat("ledge_px", 40, 0, 100, "px", "A roof's last take-off point is this far past its visible end: the solid goes on past the art (rooftop: the 2 px shaded side and the 8 px ledge, 21 working px), and the runner stays on it until its back leaves it (~25 px more). At most what roof_back_px lets the roof scan see. Seeds 1-20 at cap 5000: 0 -> 20 px 4005.8 -> 4145.2 m, held out 101-140 3652.9 -> 3812.8 m; 20 -> 40 (roof_back_px 8 -> 28) 4327.6 -> 4369.6 m, 3919.2 -> 3935.5 m.");
    h.declareInt("roof_back_px", 28, 8, 64, "screen px", "The roof under the runner is searched back to this far behind the runner's middle (its hitbox's back edge is 12 behind; the art's end is up to 28 behind while the back is on the invisible ledge); 8: only under the runner's middle and front (ledge_px then reaches ~20).");
    h.declareFloat("ceiling_lead_s", 0.03, 0.0, 0.5, "s", "Under a ceiling: take off at most this long before the roof's end.");
    h.declareBool("sink_detect", true, "A collapsing roof: the next roof rising against the one under the runner (both screen y; shake and the camera move both) by sink_min_px_s for sink_window_s. On it, waiting only makes the gap higher: jump as soon as a jump with the sink_* margins reaches the next roof.");
    h.declareFloat("sink_min_px_s", 40, 1, 1000, "px/s", "The least rate of the next roof rising against the current one that is a collapse (it sinks at 96 px/s and more).");
    h.declareFloat("sink_window_s", 0.1, 0.01, 2, "s", "The rise is measured over this long, with the runner on the ground.");
    h.declareFloat("sink_landing_margin_px", 10, 0, 200, "px", "On a collapsing roof: aim this far past the next roof's start (landing_margin_px elsewhere).");
    h.declareFloat("sink_clearance_px", 4, 0, 60, "px", "On a collapsing roof: clear the next roof's edge by this (clearance_px elsewhere).");
    h.declareBool("hallway_check", true, "A next roof with a hallway's window over its start (interior_colour up to a ceiling): the jump passes the window under the ceiling (JumpPlanner window target) instead of aiming over the floor's edge.");
    h.declareInt("interior_colour", 0x2e2e37, 0, 0xffffff, "rgb", "A hallway's interior colour seen through its window (0xRRGGBB).");
    h.declareInt("hallway_probe_px", 6, 0, 64, "screen px", "The window is probed this far right of the next roof's start (past the glass).");
    h.declareInt("hallway_min_px", 24, 1, 300, "screen px", "At least this much interior over the floor line: a window.");
    h.declareFloat("runner_height_px", 23, 1, 100, "px", "The runner's height (feet to head) under a ceiling.");
    h.declareFloat("window_lead_s", 0.8, 0.0, 3.0, "s", "A window jump is planned within this time before the take-off edge (its best take-off can lie before max_lead_s).");
    h.declareFloat("window_margin_px", 4, 0, 60, "px", "A window jump passes the wall at least this far above the floor's edge and below the ceiling - runner_height_px ...");
    h.declareFloat("window_speed_error", 0.05, 0, 0.5, "", "... with the speed this fraction off either way (a descent at 480 px/s passes 20 px off for 5%); the passage nearest the middle wins.");
    h.declareBool("log_perception", false, "Write the perception log for saccade fit-jumps (file from SACCADE_PERCEPTION_LOG).");
    auto physics = loadJumpPhysics(std::string(SACCADE_ASSET_DIR) + "/rooftop/physics.toml");
    if (physics) m_physics = physics.value();
    reset();
  }

  void reset() override {
    m_stats.closeGame();
    m_speed.reset();
    m_shift.reset();
    m_shiftPrevNs = 0;
    m_runner.reset();
    m_roof.reset();
    m_nextRoof.reset();
    m_airborneUntilS = -1;
    m_pressEndS = -1;
    m_groundSeenS = -1;
    m_roofUnderNow = false;
    m_scanX = 0;
    m_gameOverSent = false;
    m_history.clear();
    m_pad.clear();
    m_lastPlan = JumpPlan{};
    m_scrollY = 0;
    m_edgesPrev.clear();
    m_edgesPrevNs = 0;
    m_roofPrevNs = 0;
    m_roofEndHeld = 0;
    m_lastSpeed = 0;
    m_crateAheadPx = m_crateTrackPx = -1;
    m_crateSeenNs = m_crateTrackNs = 0;
    m_hitUntilS = -1;
    m_lastHitS = -1;
    m_hitSpeed = 0;
    m_crateHits = 0;
    m_landedS = -1;
    m_landingSpeed = 0;
    m_landingHitRun = 0;
    m_landingHits = 0;
    m_cueDisagreeFrames = 0;
    m_cueRecent.clear();
    m_sinkSamples.clear();
    m_sinking = false;
  }

  void tick(const Percept& p, Action& a) override {
    ++m_tick;
    const double nowS = nsToS(p.nowNs());
    m_frameLatencyS = std::max(0.0, nsToS(p.nowNs() - p.captureNs()));
    readParams();
    const float W = static_cast<float>(p.workWidth());

    // Screen state (thesis 3.4.4): game over and pause by pixel counts of the source frame.
    ScreenState screen = ScreenState::Playing;
    if (p.frameRgba()) screen = detectScreen(p.frameRgba(), p.frameWidth(), p.frameHeight(), m_screenParams, p.whitePixels());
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

    // 1. The runner, primed in the left part of the screen (thesis 3.3.3): by its colour on the source
    // frame, or the best-supported CNN runner detection there.
    const float sx = p.frameWidth() > 0 ? W / static_cast<float>(p.frameWidth()) : 1.0f;
    const float sy = p.frameHeight() > 0 ? static_cast<float>(p.workHeight()) / static_cast<float>(p.frameHeight()) : 1.0f;
    std::optional<Pt> runner;
    if (m_primeColour && p.frameRgba()) {
      const PrimeRegion region{0, 0, static_cast<int>(m_runnerMaxX / sx), p.frameHeight()};
      if (auto blob = primeCharacter(p.frameRgba(), p.frameWidth(), p.frameHeight(), region, m_prime))
        runner = Pt{blob->cx * sx, blob->cy * sy, nowS, static_cast<float>(blob->y1 + 1) * sy};
    } else {
      std::optional<saccade_object> best;
      for (const auto& o : p.objects())
        if (o.cls == SACCADE_CLASS_RUNNER && o.x <= m_runnerMaxX && (!best || o.support > best->support)) best = o;
      if (best) runner = Pt{best->x, best->y, nowS, best->y + m_runnerFootPx};
    }
    if (runner) m_runner = runner;

    // 2. Rooftops: the roof under the runner and the next one; scanned on the source frame, or the
    // nearest long Hough segment just below the runner and the next one.
    if (m_roofFromPixels && p.frameRgba()) updateRoofsFromPixels(p, sx, sy);
    else updateRoofs(p);

    // A ceiling over the runner (a hallway): no sky in the columns above its head. A jump under it
    // bumps the head and falls short: take off only at the last moment before the edge.
    m_underCeiling = false;
    if (m_ceilingCheck && runner && p.frameRgba()) {
      const ColourSet sky{std::span<const uint32_t>(&m_skyColour, 1), m_skyTolerance};
      const int cx = static_cast<int>(runner->x / sx), head = static_cast<int>((2.0f * runner->y - runner->footY) / sy);
      bool open = false;
      for (int dx = -8; dx <= 24 && !open; dx += 8) open = scanDown(p.frameRgba(), p.frameWidth(), p.frameHeight(), cx + dx, 0, head, sky).has_value();
      m_underCeiling = !open && head > 0;
    }

    // 3. Speed (thesis 3.4.1): landmark displacements with timestamps. The default landmark is the
    // building band's pixel texture as a whole (ScrollShift); else object centroids, roof edge
    // endpoints away from the borders and walls from the pipeline, matched between frames.
    if (m_pixelShift && p.frameRgba() && m_roof) {
      // The facades under the roofs: columns of the current and the next building only (the gaps
      // show the slower parallax background), rows below the lower of the two roofs.
      std::pair<int, int> spans[2] = {{static_cast<int>(m_roof->x0 / sx), static_cast<int>(m_roof->x1 / sx)}, {0, 0}};
      float lowest = m_roof->y;
      size_t nSpans = 1;
      if (m_nextRoof) {
        spans[nSpans++] = {static_cast<int>(m_nextRoof->x0 / sx), static_cast<int>(m_nextRoof->x1 / sx)};
        lowest = std::max(lowest, m_nextRoof->y);
      }
      const ColourSet occluders{std::span<const uint32_t>(&m_occluderColour, 1), m_roofTolerance};
      // A capture sees at most one new game frame (v/60 s of motion): search a little beyond it.
      ScrollShiftParams shp = m_shift.params();
      shp.maxShiftPx = m_speed.valid() ? std::clamp(m_shiftSearchGain * m_speed.speedPxPerS() / sx / 60.0 + 8.0, 16.0, 80.0) : 80.0;
      // A repeated picture is skipped, so a new one moved by one game frame: search from a fraction
      // of it (the periodic window grid of a hallway facade otherwise matches at 0 and the estimate
      // decays to 0; a crate hit only slows to 0.7).
      shp.minShiftPx = m_speed.valid() ? m_shiftMinFrac * m_speed.speedPxPerS() / sx / 60.0 : 0.0;
      // The camera's lag as a second cue: the camera chases the runner, so its screen x grows with
      // the speed (v ~ gain x + offset). It bounds the search around its prediction, which the
      // facade's own texture cannot do (a periodic window grid matches at several shifts).
      if (m_cueGain > 0 && runner && m_skipRepeats) {
        const double cue = m_cueGain * runner->x + m_cueOffset;
        if (cue > 0) {
          shp.minShiftPx = m_cueLow * cue / sx / 60.0;
          shp.maxShiftPx = m_cueHigh * cue / sx / 60.0 + 4.0;
        }
      }
      m_shift.setParams(shp);
      const int top = static_cast<int>((lowest + m_shiftBandOffset) / sy);
      const auto shift = m_shift.update(p.frameRgba(), p.frameWidth(), p.frameHeight(), top,
                                        top + static_cast<int>(m_shiftBandPx / sy), std::span(spans, nSpans), &occluders);
      if (!(m_shift.lastWasRepeat() && m_skipRepeats)) {  // a repeat: keep the earlier capture as the reference time
        if (shift && m_shiftPrevNs > 0) {
          const double dtS = nsToS(p.captureNs() - m_shiftPrevNs);
          m_speed.addDisplacement(p.captureNs(), dtS, shift->dxPx * sx);
          m_shiftSpeed = dtS > 0 ? -shift->dxPx * sx / dtS : 0.0;
        } else {
          m_speed.hold();
        }
        m_shiftPrevNs = p.captureNs();
      }
    } else if (m_pixelShift) {
      m_speed.hold();
      m_shift.reset();
      m_shiftPrevNs = 0;
    } else {
      updateLandmarkSpeed(p, W);
    }
    // Crate hits (spec: x0.7 at once): the first crate ahead on the roof, tracked while it comes
    // closer at about the speed; when its left edge reaches the runner's front with the runner on the
    // ground, the estimate is rescaled instead of waiting for the averages.
    const bool onRoofLine = runner && m_roofUnderNow && m_roof && std::abs(runner->footY - m_roof->y) <= m_groundTolPx;
    // (The feet bob a few px with the run cycle: on the roof is "under it and not in a jump" here.)
    const bool running = runner && m_roofUnderNow && nowS >= m_airborneUntilS;
    if (m_hitDetect && p.frameRgba()) detectCrateHit(p, sx, sy, nowS, running ? std::optional<float>(runner->x) : std::nullopt);
    const bool stale = m_speedStaleS > 0 && m_speed.lastMeasurementNs() > 0 && nsToS(p.captureNs() - m_speed.lastMeasurementNs()) > m_speedStaleS;
    double v = m_speed.valid() ? m_speed.speedPxPerS() : 0.0;
    if (nowS < m_hitUntilS) {
      if (!m_speed.valid()) v = m_hitSpeed;
    } else if (m_cueGain > 0 && m_runner) {
      // The camera-lag cue stands in where the shift estimate is missing, stale or far from it (the
      // launch hallway's blank facade, a bare facade held for seconds).
      const double cue = m_cueGain * m_runner->x + m_cueOffset;
      m_cueSpeed = cue;
      if (detectLandingHit(nowS, cue)) v = m_hitSpeed;
      else {
        // One frame of disagreement is often the cue's own noise (the run cycle moves the runner's
        // blob ~10 px, ~200 px/s of cue): it replaces the estimate after speed_cue_persist_frames.
        const bool disagree = cue > 0 && !(std::abs(v - cue) <= m_cueTrust * cue);
        m_cueDisagreeFrames = disagree ? m_cueDisagreeFrames + 1 : 0;
        if (cue > 0 && (stale || m_cueDisagreeFrames >= m_cuePersistFrames)) v = cue;
      }
    }
    updateScroll(p, v);
    m_lastSpeed = v;
    // The speed a jump is planned at: the estimate, at most the recent cue's median (plan_cue_*).
    double vPlan = v;
    if (m_planCueFrames > 0 && m_cueGain > 0 && runner) {
      m_cueRecent.push_back(m_cueGain * runner->x + m_cueOffset);
      while (m_cueRecent.size() > static_cast<size_t>(m_planCueFrames)) m_cueRecent.pop_front();
      if (m_cueRecent.size() == static_cast<size_t>(m_planCueFrames)) {
        std::vector<double> c(m_cueRecent.begin(), m_cueRecent.end());
        std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(c.size() / 2), c.end());
        const double cap = c[c.size() / 2] * (1.0 + m_planCueMargin);
        if (cap > 1.0) vPlan = std::min(v, cap);
      }
    }
    updateSinking(nowS, v, onRoofLine);

    // 4. The first obstacle ahead on this roof (FIFO): an object on the roof, else the roof's end.
    // Landed: the runner's feet on the roof line under it (after the press is over) end the airborne
    // guess early; a wrong "still airborne" skips the next edge.
    if (onRoofLine && nowS > m_pressEndS + 0.05) {
      if (m_groundSeenS < m_pressEndS && m_pressEndS > 0) {  // the first sighting on a roof since the press: landed
        m_landedS = nowS;
        m_landingSpeed = v;
        m_landingHitRun = 0;
      }
      m_airborneUntilS = -1;
      m_groundSeenS = nowS;
    }
    const bool airborne = nowS < m_airborneUntilS;
    m_crateJumpArmed = m_crateJumpAfterHitS <= 0 || (m_lastHitS >= 0 && nowS - m_lastHitS <= m_crateJumpAfterHitS);
    std::optional<Obstacle> obstacle;
    if (m_roof && m_runner && m_obstaclesFromPixels && p.frameRgba()) {
      obstacle = findObstacleFromPixels(p, sx, sy);
      if (!obstacle && m_roof->x1 < W - 4) obstacle = Obstacle{Obstacle::Gap, m_roof->x1, m_roof->y};
    } else if (m_roof && m_runner) {
      const float front = m_runner->x + m_runnerHalfW;
      for (const auto& o : p.objects()) {
        if (o.cls != SACCADE_CLASS_NON_LETHAL && o.cls != SACCADE_CLASS_LETHAL) continue;
        const bool onRoof = o.x > front - 4 && o.x < m_roof->x1 + 10 && o.y < m_roof->y && o.y > m_roof->y - m_objectOnRoof;
        if (!onRoof || (o.cls == SACCADE_CLASS_NON_LETHAL && (!m_jumpCrates || !m_crateJumpArmed))) continue;
        if (!obstacle || o.x < obstacle->x)
          obstacle = Obstacle{o.cls == SACCADE_CLASS_LETHAL ? Obstacle::Bomb : Obstacle::Crate, o.x, o.y};
      }
      if (!obstacle && m_roof->x1 < W - 4) obstacle = Obstacle{Obstacle::Gap, m_roof->x1, m_roof->y};
    }

    // 5. Jump decision (thesis 3.4.2).
    int64_t pressNs = 0;
    // On the ground: the runner's feet on the roof line found under it this frame (a press in the air
    // does nothing and the airborne guess that follows it skips the real take-off).
    // The run cycle's bob lifts the feet a few px for several frames: a runner seen on the roof line
    // since the last press, a moment ago, with the feet just above the line, is still on the ground.
    const bool bobbing = runner && m_roofUnderNow && m_roof && m_groundSeenS > m_pressEndS && nowS - m_groundSeenS <= m_groundStickyS &&
                         runner->footY >= m_roof->y - m_groundBobPx && runner->footY <= m_roof->y + m_groundTolPx;
    const bool grounded = !m_requireGround || onRoofLine || bobbing;
    if (obstacle && m_runner && m_roof && !airborne && grounded && !p.keyHeld(SACCADE_ACTION_JUMP) && vPlan > 1.0) {
      JumpTarget t;
      t.runnerFrontX = m_runner->x + m_runnerHalfW;
      // A crate too close to the roof's end: the smallest jump over it would come down in the gap.
      // Jump the gap instead, taking off before the crate.
      // The last take-off point: past the visible end by the invisible ledge (ledge_px).
      float takeoffLimit = m_roof->x1 + m_ledgePx;
      if (obstacle->kind == Obstacle::Crate && m_roof->x1 < W - 4 && m_crateRunupS <= 0) {
        const double curv = std::min(-1.0, m_physics.curvature(vPlan)), h0 = m_physics.heightForPress(m_physics.minPressS, vPlan);
        const double flight = std::sqrt(-4.0 * curv * h0) / -curv;  // y(t) = a t^2 + b t back at 0
        if (obstacle->x0 + vPlan * flight + m_crateGapMarginPx > m_roof->x1) {
          takeoffLimit = obstacle->x0;
          obstacle = Obstacle{Obstacle::Gap, m_roof->x1, m_roof->y};
        }
      }
      std::optional<Obstacle> crateAhead;  // a crate planned around (landing-aware, below)
      if (obstacle->kind == Obstacle::Crate && m_crateRunupS > 0) crateAhead = obstacle;
      // The landing: the next roof's start (a hallway: through its window), or, not visible (far below
      // the screen or beyond its right edge), unseen_landing_px past the edge on a level roof.
      auto aimAtNextRoof = [&](JumpTarget& g) {
        g.landingX = m_nextRoof ? m_nextRoof->x0 : m_roof->x1 + m_unseenLandingPx;
        g.heightPx = m_nextRoof ? m_roof->y - m_nextRoof->y : 0.0;
        g.ceilingPx = m_nextRoof && m_nextRoof->ceilingY >= 0 ? m_roof->y - m_nextRoof->ceilingY - m_runnerHeightPx
                                                             : std::numeric_limits<double>::infinity();
      };
      if (obstacle->kind == Obstacle::Gap) {
        t.takeoffEndX = takeoffLimit;
        aimAtNextRoof(t);
      } else {
        const float half = obstacle->kind == Obstacle::Bomb ? m_bombHalfW : m_crateHalfW;
        const bool box = obstacle->x1 > obstacle->x0;
        t.takeoffEndX = box ? obstacle->x0 : obstacle->x - half;
        t.landingX = box ? obstacle->x1 : obstacle->x + half;
        t.heightPx = obstacle->kind == Obstacle::Bomb ? m_bombHeight
                     : box ? (m_roof->y - obstacle->top) + m_crateClearance
                           : 2.0 * (m_roof->y - obstacle->y) + m_crateClearance;
      }
      JumpPlan plan = m_planner.plan(vPlan, t);
      if (crateAhead && plan.decision != JumpDecision::NotYet && m_roof->x1 < W - 4) {
        // Landing-aware crate jump: the jump must come down on this roof with crate_runup_s of roof
        // left for the gap's take-off; else one jump over the crate and the gap from before the crate
        // if that reaches the next roof; else no jump (run into the crate: x0.7, not lethal).
        const double curv = std::min(-1.0, m_physics.curvature(vPlan)), h = m_physics.heightForPress(plan.pressS, vPlan);
        const double landX = t.runnerFrontX + vPlan * (m_planner.params().latencyS + std::sqrt(-4.0 * curv * h) / -curv);
        if (landX + vPlan * m_crateRunupS > m_roof->x1) {
          JumpTarget g = t;
          g.takeoffEndX = crateAhead->x0;
          aimAtNextRoof(g);
          plan = m_planner.plan(vPlan, g);
          if (plan.decision != JumpDecision::Press || !m_nextRoof) plan = JumpPlan{};
          else t = g;
        }
      }
      // The crate being hit (too close to rise over): the press only jumps a crate right behind it.
      if (obstacle->kind == Obstacle::Crate && (t.takeoffEndX - t.runnerFrontX) / vPlan - m_planner.params().latencyS < m_crateMinLeadS) {
        const auto behind = findObjectFromPixels(p, sx, sy, Obstacle::Crate, obstacle->x1 + 1);
        if (!behind || behind->x0 - obstacle->x1 > vPlan * m_crateClusterS) plan = JumpPlan{};
      }
      if (m_sinking && obstacle->kind == Obstacle::Gap && m_nextRoof && plan.decision == JumpDecision::NotYet) {
        // A collapsing roof: the gap only grows higher, so the first jump that reaches is the best.
        JumpPlannerParams sp = m_planner.params();
        sp.maxLeadS = 1e9;
        sp.landingMarginPx = m_sinkLandingMarginPx;
        sp.clearancePx = m_sinkClearancePx;
        const JumpPlan early = JumpPlanner(m_physics, sp).plan(vPlan, t);
        if (early.decision == JumpDecision::Press) plan = early;
      }
      if (m_underCeiling && obstacle->kind == Obstacle::Gap &&
          (t.takeoffEndX - t.runnerFrontX - vPlan * m_planner.params().latencyS) / vPlan > m_ceilingLeadS)
        plan = JumpPlan{};  // not yet: the ceiling ends with the roof
      if (obstacle->kind == Obstacle::Gap && !m_nextRoof && m_unseenMaxJump) {
        // Nothing to aim at: the biggest jump, as late as possible (the last decision before the edge).
        const double x0 = t.runnerFrontX + vPlan * m_planner.params().latencyS;
        plan = JumpPlan{};
        plan.speedPxPerS = vPlan;
        if ((t.takeoffEndX - x0) / vPlan <= m_planner.params().framePeriodS) {
          plan.decision = JumpDecision::MaxJump;
          plan.pressS = m_planner.maxJumpPressS(vPlan);
        }
      }
      m_lastPlan = plan;
      if (plan.decision != JumpDecision::NotYet && plan.pressS > 0) {
        a.holdSeconds(plan.pressS);
        pressNs = static_cast<int64_t>(std::llround(plan.pressS * 1e9));
        m_stats.onJump(plan.pressS);
        m_airborneUntilS = nowS + std::min(m_airborneTimeout, plan.targetT + 0.4);
        m_pressEndS = nowS + plan.pressS;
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
    m_pad.set("plan_speed_px_s", vPlan, 1);
    m_pad.set("speed_valid", m_speed.valid() ? "yes" : "no");
    m_pad.set("runner", m_runner ? fmt("%.0f,%.0f%s", m_runner->x, m_runner->y, runner ? "" : " (remembered)") : "not found");
    m_pad.set("runner_foot", m_runner ? m_runner->footY : 0.0, 0);
    m_pad.set("roof", m_roof ? fmt("%.0f..%.0f @%.0f", m_roof->x0, m_roof->x1, m_roof->y) : "-");
    m_pad.set("next_roof", m_nextRoof ? fmt("%.0f..%.0f @%.0f", m_nextRoof->x0, m_nextRoof->x1, m_nextRoof->y) : "-");
    m_pad.set("next_ceiling", m_nextRoof ? m_nextRoof->ceilingY : -1.0, 0);
    m_pad.set("obstacle", obstacle ? fmt("%s at %.0f", obstacleName(obstacle->kind), obstacle->x) : "-");
    m_pad.set("airborne", airborne ? "yes" : "no");
    m_pad.set("ceiling", m_underCeiling ? "yes" : "no");
    m_pad.set("sinking", m_sinking ? "yes" : "no");
    m_pad.set("crate_hits", static_cast<double>(m_crateHits), 0);
    m_pad.set("landing_hits", static_cast<double>(m_landingHits), 0);
    m_pad.set("shift_px_s", m_shiftSpeed, 1);
    m_pad.set("cue_px_s", m_cueSpeed, 1);
    m_pad.set("crate_ahead_px", m_crateAheadPx, 0);
    m_pad.set("plan", toString(m_lastPlan.decision));
    m_pad.set("plan_press_s", m_lastPlan.pressS, 3);
    m_pad.set("plan_apex_px", m_lastPlan.apexY, 1);
    m_pad.set("jumps", static_cast<double>(m_stats.current().jumps), 0);
    m_pad.set("physics", m_physics.source);
    m_pad.appendTo(a.raw());
    if (m_log.isOpen()) {
      PerceptionRecord r;
      // One clock across games (the headless clock restarts at 0 with each game; fit-jumps wants
      // increasing times): a new game continues 10 s after the last record.
      if (p.captureNs() + m_logOffsetNs < m_logLastNs) m_logOffsetNs = m_logLastNs + 10'000'000'000 - p.captureNs();
      r.tNs = p.captureNs() + m_logOffsetNs;
      m_logLastNs = r.tNs;
      r.runnerFound = runner.has_value();
      r.runnerX = runner ? runner->x : 0;
      r.runnerY = runner ? runner->y : 0;
      r.scrollY = m_scrollY;
      r.speedPxPerS = v;
      r.jumpHeld = p.keyHeld(SACCADE_ACTION_JUMP);
      r.pressNs = pressNs;
      m_log.write(r);
    }
  }

 private:
  struct Pt { float x, y; double tS; float footY; };  // centre and the lowest pixel row (working px)
  struct LastJump { JumpTarget target; JumpPlan plan; float x, roofY; };
  struct EdgeMark { float x, y; bool end; };  // a roof's start or end, working px
  struct SinkSample { double tS; float rel, x0; };  // next roof y - current roof y, the next roof's start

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
    m_roofAboveFoot = static_cast<float>(h.number("roof_above_foot_px", 4));
    m_runnerFootPx = static_cast<float>(h.number("runner_foot_px", 19));
    m_pixelShift = h.flag("speed_pixel_shift", true);
    m_shiftBandOffset = static_cast<float>(h.number("shift_band_offset_px", 3));
    m_shiftBandPx = static_cast<float>(h.number("shift_band_px", 96));
    m_shiftSearchGain = h.number("shift_search_gain", 1.5);
    m_skipRepeats = h.flag("shift_skip_repeats", true);
    m_cueGain = h.number("speed_cue_gain", 19.5);
    m_cuePersistFrames = static_cast<int>(h.integer("speed_cue_persist_frames", 2));
    m_planCueFrames = static_cast<int>(h.integer("plan_cue_frames", 10));
    m_planCueMargin = h.number("plan_cue_margin", 0.05);
    m_cueOffset = h.number("speed_cue_offset", -251);
    m_cueLow = h.number("speed_cue_low", 0.6);
    m_cueTrust = h.number("speed_cue_trust", 0.2);
    m_cueHigh = h.number("speed_cue_high", 1.5);
    m_shiftMinFrac = m_skipRepeats ? h.number("shift_min_frac", 0.5) : 0.0;
    ScrollShiftParams shp = m_shift.params();
    shp.maxResidual = h.number("shift_max_residual", 0.6);
    m_shift.setParams(shp);
    m_primeColour = h.flag("runner_prime_colour", true);
    m_roofFromPixels = h.flag("roof_from_pixels", true);
    m_obstaclesFromPixels = h.flag("obstacles_from_pixels", true);
    m_crateColours[0] = static_cast<uint32_t>(h.integer("crate_colour", 0x6a6a76));
    m_crateColours[1] = static_cast<uint32_t>(h.integer("crate_light_colour", 0x8a8a96));
    m_bombColour = static_cast<uint32_t>(h.integer("bomb_colour", 0x303039));
    m_objectTolerance = static_cast<int>(h.integer("object_colour_tolerance", 1));
    m_objectMinPixels = static_cast<int>(h.integer("object_min_pixels", 3));
    m_roofColours[0] = static_cast<uint32_t>(h.integer("roof_colour", 0x74747f));
    m_roofColours[1] = static_cast<uint32_t>(h.integer("crane_colour", 0x3a3a44));
    m_roofTolerance = static_cast<int>(h.integer("roof_colour_tolerance", 2));
    m_roofScanGap = static_cast<int>(h.integer("roof_scan_gap_px", 8));
    m_occluderColour = static_cast<uint32_t>(h.integer("occluder_colour", 0x1d1d23));
    m_nextRoofMinRun = static_cast<int>(h.integer("next_roof_min_run_px", 10));
    m_sameRoofDyPx = static_cast<float>(h.number("same_roof_dy_px", 6));
    m_nextRoofMinWidthPx = static_cast<float>(h.number("next_roof_min_width_px", 64));
    m_prime.rgb = static_cast<uint32_t>(h.integer("runner_colour", 0x24242c));
    m_prime.tolerance = static_cast<int>(h.integer("runner_colour_tolerance", 3));
    m_prime.minPixels = static_cast<int>(h.integer("runner_min_pixels", 12));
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
    m_crateGapMarginPx = h.number("crate_gap_margin_px", 40);
    m_crateRunupS = h.number("crate_runup_s", 0.25);
    m_crateJumpAfterHitS = h.number("crate_jump_after_hit_s", 2);
    m_crateMinLeadS = h.number("crate_min_lead_s", 0.05);
    m_crateClusterS = h.number("crate_cluster_s", 0.4);
    m_scanStep = static_cast<float>(h.number("scan_step_px", 60));
    m_airborneTimeout = h.number("airborne_timeout_s", 1.6);
    m_groundTolPx = static_cast<float>(h.number("ground_tolerance_px", 3));
    m_groundBobPx = static_cast<float>(h.number("ground_bob_px", 5));
    m_groundStickyS = h.number("ground_sticky_s", 0.15);
    m_scrollMatchPx = h.number("scroll_match_px", 12);
    m_ceilingCheck = h.flag("ceiling_check", true);
    m_skyColour = static_cast<uint32_t>(h.integer("sky_colour", 0xb0b0bf));
    m_skyTolerance = static_cast<int>(h.integer("sky_colour_tolerance", 6));
    m_ceilingLeadS = h.number("ceiling_lead_s", 0.03);
    m_ledgePx = static_cast<float>(h.number("ledge_px", 40));
    m_roofBackPx = static_cast<int>(h.integer("roof_back_px", 28));
    m_roofOcclusionPx = static_cast<int>(h.integer("roof_occlusion_px", 200));
    m_facadeProbePx = static_cast<int>(h.integer("facade_probe_px", 6));
    m_roofEndJumpPx = static_cast<float>(h.number("roof_end_jump_px", 24));
    m_roofEndHoldFrames = static_cast<int>(h.integer("roof_end_hold_frames", 60));
    m_facadeTolerance = static_cast<int>(h.integer("facade_tolerance", 12));
    m_requireGround = h.flag("require_ground", true);
    m_hitDetect = h.flag("hit_detect", true);
    m_hitSpeedFactor = h.number("hit_speed_factor", 0.7);
    m_hitHoldS = h.number("hit_hold_s", 0.4);
    m_hitReachPx = h.number("hit_reach_px", 16);
    m_speedStaleS = h.number("speed_stale_s", 0.25);
    m_landingHitDetect = h.flag("landing_hit_detect", true);
    m_landingHitWindowS = h.number("landing_hit_window_s", 0.3);
    m_landingHitRatio = h.number("landing_hit_ratio", 0.85);
    m_landingHitCount = static_cast<int>(h.integer("landing_hit_count", 3));
    m_sinkDetect = h.flag("sink_detect", true);
    m_sinkMinPxS = h.number("sink_min_px_s", 40);
    m_sinkWindowS = h.number("sink_window_s", 0.1);
    m_sinkLandingMarginPx = h.number("sink_landing_margin_px", 10);
    m_sinkClearancePx = h.number("sink_clearance_px", 4);
    JumpPlannerParams jp;
    jp.clearancePx = h.number("clearance_px", 16);
    jp.landingMarginPx = h.number("landing_margin_px", 40);
    jp.latencyS = h.number("latency_s", 0.0) + m_frameLatencyS;
    m_unseenMaxJump = h.flag("unseen_max_jump", true);
    m_unseenLandingPx = static_cast<float>(h.number("unseen_landing_px", 40));
    jp.maxLeadS = h.number("max_lead_s", 0.30);
    jp.maxJumpExtraS = h.number("max_jump_extra_s", 3.0 / 60.0);
    jp.tapPressS = h.number("tap_press_s", 0.06);
    jp.tapHeightPx = h.number("tap_height_px", 35);
    jp.windowLeadS = h.number("window_lead_s", 0.8);
    jp.windowMarginPx = h.number("window_margin_px", 4);
    jp.windowSpeedError = h.number("window_speed_error", 0.05);
    m_hallwayCheck = h.flag("hallway_check", true);
    m_interiorColour = static_cast<uint32_t>(h.integer("interior_colour", 0x2e2e37));
    m_hallwayProbePx = static_cast<int>(h.integer("hallway_probe_px", 6));
    m_hallwayMinPx = static_cast<int>(h.integer("hallway_min_px", 24));
    m_runnerHeightPx = h.number("runner_height_px", 23);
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

  // The first crate or bomb standing on the current roof ahead of the runner, by their colours in a
  // band just above the roof line (FIFO: the leftmost; the nearer of the two kinds wins).
  std::optional<Obstacle> findObstacleFromPixels(const Percept& p, float sx, float sy) const {
    std::optional<Obstacle> best;
    for (Obstacle::Kind k : {Obstacle::Crate, Obstacle::Bomb}) {
      if (k == Obstacle::Crate && (!m_jumpCrates || m_underCeiling || !m_crateJumpArmed)) continue;  // no crate jumps in a hallway
      const auto o = findObjectFromPixels(p, sx, sy, k, m_runner->x + m_runnerHalfW);
      if (o && (!best || o->x0 < best->x0)) best = o;
    }
    return best;
  }

  // The leftmost crate (or bomb) by its colours in a band just above the current roof's line, from
  // fromX (working px) to the roof's end.
  std::optional<Obstacle> findObjectFromPixels(const Percept& p, float sx, float sy, Obstacle::Kind kind, float fromX) const {
    const int x0 = static_cast<int>(fromX / sx), x1 = static_cast<int>(m_roof->x1 / sx) + 2;
    const int roofRow = static_cast<int>(m_roof->y / sy), y0 = roofRow - static_cast<int>(m_objectOnRoof / sy);
    const ColourSet set = kind == Obstacle::Crate ? ColourSet{std::span<const uint32_t>(m_crateColours, 2), m_objectTolerance}
                                                  : ColourSet{std::span<const uint32_t>(&m_bombColour, 1), m_objectTolerance};
    // detectCrateHit and the obstacle search ask for the same crate in one tick: scanned once.
    BlobMemo& memo = m_blobMemo[kind == Obstacle::Crate ? 0 : 1];
    if (memo.tick != m_tick || memo.x0 != x0 || memo.x1 != x1 || memo.y0 != y0 || memo.y1 != roofRow)
      memo = {m_tick, x0, x1, y0, roofRow, findBlobRight(p.frameRgba(), p.frameWidth(), p.frameHeight(), x0, x1, y0, roofRow, set, m_objectMinPixels, 6)};
    const auto& b = memo.box;
    if (!b) return std::nullopt;
    Obstacle o;
    o.kind = kind;
    o.x0 = static_cast<float>(b->x0) * sx;
    o.x1 = static_cast<float>(b->x1 + 1) * sx;
    o.top = static_cast<float>(b->y0) * sy;
    o.x = 0.5f * (o.x0 + o.x1);
    o.y = 0.5f * (o.top + static_cast<float>(b->y1) * sy);
    return o;
  }

  // A crate hit: the crate ahead was closing in at about the speed (not a crate flying off with the
  // runner after an earlier hit) and the predicted distance to the runner's front is gone. runnerX:
  // the runner's centre while it runs on the roof (else no hit can be seen).
  void detectCrateHit(const Percept& p, float sx, float sy, double nowS, std::optional<float> runnerX) {
    if (!runnerX || !m_roof) {
      m_crateAheadPx = -1;
      return;
    }
    const float front = *runnerX + m_runnerHalfW;
    const auto crate = findObjectFromPixels(p, sx, sy, Obstacle::Crate, front);
    const double d = crate ? std::max(0.0, static_cast<double>(crate->x0 - front)) : -1.0;
    const double dt = m_crateSeenNs > 0 ? nsToS(p.captureNs() - m_crateSeenNs) : 0.0;
    const double v = m_lastSpeed;
    // The closing speed over the whole track (a third of the captures repeat the game's last
    // picture and show no motion): from where this crate was first seen to the last sighting.
    const double trackS = m_crateSeenNs > 0 && m_crateTrackNs > 0 ? nsToS(m_crateSeenNs - m_crateTrackNs) : 0.0;
    const double closing = trackS >= 0.03 ? (m_crateTrackPx - m_crateAheadPx) / trackS : -1.0;
    // Hit: the crate (or its predicted place) reached the front, or the crate left the search (it
    // flies off from the runner's hitbox, a little ahead of runner_half_width_px) within
    // hit_reach_px of the front.
    const double predicted = m_crateAheadPx - v * dt;
    const bool lost = !crate || d > predicted + 4.0;
    if (m_crateAheadPx > 1.0 && dt > 0 && dt < 0.1 && v > 1.0 && nowS >= m_hitUntilS && closing > 0.5 * v &&
        (predicted <= 1.0 || (crate && d <= 1.0) || (lost && predicted <= m_hitReachPx))) {
      registerHit(v, nowS);
      m_crateAheadPx = -1;
      m_crateTrackNs = 0;
      return;
    }
    if (crate && (m_crateAheadPx < 0 || d > m_crateAheadPx + 4.0)) {  // a new crate: start its track
      m_crateTrackPx = d;
      m_crateTrackNs = p.captureNs();
    }
    m_crateAheadPx = crate ? d : -1.0;
    m_crateSeenNs = p.captureNs();
  }

  // A crate hit at speed v (working px/s): the speed drops to hit_speed_factor of it at once, and the
  // camera-lag cue may not override it for hit_hold_s.
  void registerHit(double v, double nowS) {
    m_hitSpeed = m_hitSpeedFactor * v;
    m_speed.rescaleTo(m_hitSpeed);
    m_hitUntilS = nowS + m_hitHoldS;
    m_lastHitS = nowS;
    m_lastSpeed = m_hitSpeed;
    ++m_crateHits;
  }

  // A crate hit at the landing point: the runner comes down onto a crate, so it was never tracked
  // closing in (detectCrateHit), and the averages reject the slower shifts as outliers for a while.
  // The camera-lag cue (working px/s) falls to ~0.7 of the speed at the landing within ~0.1 s of
  // such a hit. Returns true when it is one (the speed is then m_hitSpeed).
  bool detectLandingHit(double nowS, double cue) {
    if (!m_landingHitDetect || m_landedS < 0 || m_landingHitRun < 0 || m_landingSpeed <= 1.0 || nowS < m_hitUntilS) return false;
    if (nowS - m_landedS > m_landingHitWindowS) return false;
    m_landingHitRun = cue < m_landingHitRatio * m_landingSpeed ? m_landingHitRun + 1 : 0;
    if (m_landingHitRun < m_landingHitCount) return false;
    registerHit(m_landingSpeed, nowS);
    ++m_landingHits;
    m_landingHitRun = -1;
    return true;
  }

  // A collapsing roof (spec: it sinks once the runner is on it): the next roof's height against the
  // current one, sampled with the runner on the ground, rises by sink_min_px_s over sink_window_s.
  // The samples restart when the next roof is another one (its start not where the speed predicts)
  // or after a press; once seen, the sinking holds until then.
  void updateSinking(double nowS, double v, bool onRoofLine) {
    if (!m_sinkDetect || !m_roofUnderNow || !m_roof || !m_nextRoof) {
      if (!m_nextRoof || !m_roof) { m_sinkSamples.clear(); m_sinking = false; }
      return;
    }
    if (!m_sinkSamples.empty()) {
      const SinkSample& last = m_sinkSamples.back();
      const bool sameNext = std::abs(m_nextRoof->x0 - (last.x0 - static_cast<float>(v * (nowS - last.tS)))) <= 40.0f;
      if (!sameNext || m_pressEndS > last.tS) { m_sinkSamples.clear(); m_sinking = false; }
    }
    if (!onRoofLine) return;
    m_sinkSamples.push_back({nowS, m_nextRoof->y - m_roof->y, m_nextRoof->x0});
    while (m_sinkSamples.size() > 2 && nowS - m_sinkSamples[1].tS >= m_sinkWindowS) m_sinkSamples.erase(m_sinkSamples.begin());
    const SinkSample& first = m_sinkSamples.front();
    if (nowS - first.tS >= m_sinkWindowS && (first.rel - (m_nextRoof->y - m_roof->y)) / (nowS - first.tS) >= m_sinkMinPxS) m_sinking = true;
  }

  // Vertical scroll (thesis 3.4.3 needs heights in the world: the camera follows the runner up and
  // down, lagging ~0.07 s, and shakes): the change of the roof edges' screen y between two frames,
  // matched by x after the scroll at the estimated speed. world y = screen y + m_scrollY (working
  // px, up to a constant); no match: the scroll is held.
  void updateScroll(const Percept& p, double v) {
    std::vector<EdgeMark> now;
    const float W = static_cast<float>(p.workWidth());
    if (m_roofUnderNow && m_roof && m_roof->x1 < W - 2) now.push_back({m_roof->x1, m_roof->y, true});
    if (m_nextRoof) {
      now.push_back({m_nextRoof->x0, m_nextRoof->y, false});
      if (m_nextRoof->x1 < W - 2) now.push_back({m_nextRoof->x1, m_nextRoof->y, true});
    }
    const double dt = m_edgesPrevNs > 0 ? nsToS(p.captureNs() - m_edgesPrevNs) : 0.0;
    double sum = 0;
    int n = 0;
    for (const EdgeMark& e : now) {
      for (const EdgeMark& q : m_edgesPrev) {
        const double predicted = q.x - v * dt;
        if (q.end != e.end || std::abs(e.x - predicted) > m_scrollMatchPx + 0.25 * v * dt) continue;
        sum += q.y - e.y;
        ++n;
        break;
      }
    }
    if (n > 0) m_scrollY += sum / n;
    m_edgesPrev = std::move(now);
    m_edgesPrevNs = p.captureNs();
  }

  void updateLandmarkSpeed(const Percept& p, float W) {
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
  }

  // Roof colours first, the crane colour only where no roof colour is found: a hallway's ceiling
  // line and pillars have the crane's colour.
  void updateRoofsFromPixels(const Percept& p, float sx, float sy) {
    const bool wasUnder = m_roofUnderNow;
    m_roofUnderNow = false;
    if (!m_runner) return;
    const uint8_t* f = p.frameRgba();
    const int fw = p.frameWidth(), fh = p.frameHeight();
    const ColourSet sets[2] = {{std::span<const uint32_t>(m_roofColours, 1), m_roofTolerance},
                               {std::span<const uint32_t>(m_roofColours + 1, 1), m_roofTolerance}};
    const ColourSet occluders{std::span<const uint32_t>(&m_occluderColour, 1), m_roofTolerance};
    const int cx = static_cast<int>(m_runner->x / sx), foot = static_cast<int>(m_runner->footY / sy);
    const int below = static_cast<int>(m_roofBelowMax / sy), above = static_cast<int>(m_roofAboveFoot / sy);
    std::optional<int> roofY;
    const ColourSet* roofSet = nullptr;
    // The middle of the runner, its back and front, then on back to roof_back_px behind the middle:
    // the runner stays on a roof until its back leaves the solid, past the art's end by the ledge.
    int cols[8] = {0, -8, 8}, nCols = 3;
    for (int dx = -16; dx > -m_roofBackPx - 8 && nCols < 8; dx -= 8) cols[nCols++] = std::max(dx, -m_roofBackPx);
    int start = cx - 8;  // where the scan along the line starts
    for (const ColourSet& set : sets) {
      for (int k = 0; k < nCols && !roofY; ++k) {
        roofY = scanDown(f, fw, fh, cx + cols[k], foot - above, foot + below, set);
        if (roofY) start = std::min(cx - 8, cx + cols[k]);
      }
      if (roofY) { roofSet = &set; break; }
    }
    if (roofY) {
      int end = scanRight(f, fw, fh, start, *roofY, *roofSet, m_roofScanGap, &occluders);
      // Clutter standing on the edge (a hut, an AC unit) hides the line for a while: the roof goes
      // on if its line reappears on the same row within roof_occlusion_px.
      // A real gap shows the background under the roof line; under clutter the facade goes on.
      for (int k = 0; k < 4 && end >= start && end + 1 < fw; ++k) {
        const auto more = findRunRight(f, fw, fh, end + 1, *roofY - 1, *roofY + 2, *roofSet, m_nextRoofMinRun, 1);
        if (!more || more->x - end > m_roofOcclusionPx || !facadeContinues(f, fw, fh, end, more->x, *roofY + m_facadeProbePx)) break;
        end = scanRight(f, fw, fh, more->x, more->y, *roofSet, m_roofScanGap, &occluders);
      }
      if (end >= start) {
        float x1 = static_cast<float>(end + 1) * sx;
        // The end of the roof under the runner scrolls left at the speed; one that jumps far left of
        // where it was predicted (something drawn over the line for a frame) is held for a few frames.
        const float y = static_cast<float>(*roofY) * sy;
        if (m_roof && wasUnder && std::abs(m_roof->y - y) <= 2 && m_roofPrevNs > 0 && m_roofEndJumpPx > 0) {
          const float predicted = m_roof->x1 - static_cast<float>(m_lastSpeed * nsToS(p.captureNs() - m_roofPrevNs));
          if (x1 < predicted - m_roofEndJumpPx && m_roofEndHeld < m_roofEndHoldFrames) {
            x1 = predicted;
            ++m_roofEndHeld;
          } else {
            m_roofEndHeld = 0;
          }
        } else {
          m_roofEndHeld = 0;
        }
        m_roof = Roof{0.0f, x1, y, 0};
        m_roofUnderNow = true;
        m_roofPrevNs = p.captureNs();
      }
    } else if (m_roof && m_roof->x1 < m_runner->x - m_runnerHalfW) {
      m_roof.reset();  // the remembered roof ended behind the runner
    }
    m_nextRoof.reset();
    if (!m_roof || m_roof->x1 >= static_cast<float>(p.workWidth()) - 2) return;
    // The next roof: the first run of a roof colour right of this one.
    int from = static_cast<int>(m_roof->x1 / sx) + 1;
    for (int tries = 0; tries < 4 && from < fw; ++tries) {
      std::optional<RunStart> best;
      const ColourSet* bestSet = nullptr;
      if (const auto hit = findFirstRunRight(f, fw, fh, from, 0, fh, sets, m_nextRoofMinRun, 2)) {  // the crane colour wins 3+ px left
        best = hit->at;
        bestSet = &sets[hit->set];
      }
      if (!best) return;
      const int end = scanRight(f, fw, fh, best->x, best->y, *bestSet, m_roofScanGap, &occluders);
      const Roof next{static_cast<float>(best->x) * sx, static_cast<float>(end + 1) * sx, static_cast<float>(best->y) * sy, 0};
      // Level with this roof: the same roof with something drawn over its line (the generator never
      // places two buildings level: a drop of 0 tiles becomes 1). It goes on; search right of it.
      if (m_sameRoofDyPx > 0 && m_roofUnderNow && std::abs(next.y - m_roof->y) <= m_sameRoofDyPx && best->x - from <= m_roofOcclusionPx) {
        m_roof->x1 = next.x1;
        from = end + 1;
        if (end + 2 >= fw) return;
        continue;
      }
      // Narrower than any building and ending in view: a crate flying off after a hit (its light
      // colour is near the roof's), not the next roof. Search right of it.
      if (next.x1 - next.x0 < m_nextRoofMinWidthPx && end + 2 < fw) {
        from = end + 1;
        continue;
      }
      m_nextRoof = next;
      if (m_hallwayCheck) m_nextRoof->ceilingY = windowTop(f, fw, fh, best->x, best->y, sy).value_or(-1.0f);
      return;
    }
  }

  // A hallway (the next building's window): its interior colour over the floor line near its start,
  // for at least hallway_min_px up to the ceiling line (the pillar colour, 4 screen px: its top row is
  // the ceiling's underside). The ceiling's underside in working px, or none.
  std::optional<float> windowTop(const uint8_t* f, int fw, int fh, int x0, int floorRow, float sy) const {
    const int x = x0 + m_hallwayProbePx;
    if (x < 0 || x >= fw || floorRow >= fh) return std::nullopt;
    const ColourSet interior{std::span<const uint32_t>(&m_interiorColour, 1), m_roofTolerance};
    int y = floorRow - 1;
    while (y >= 0 && interior.matches(f + (static_cast<size_t>(y) * static_cast<size_t>(fw) + static_cast<size_t>(x)) * 4)) --y;
    if (floorRow - 1 - y < m_hallwayMinPx || y < 3) return std::nullopt;
    return static_cast<float>(y - 3) * sy;
  }

  // Row y between columns x0 and x1 (screen px) keeps the colour found at x0 - 2 (the facade just
  // under the roof line) in at least 80% of the sampled columns.
  bool facadeContinues(const uint8_t* f, int fw, int fh, int x0, int x1, int y) const {
    if (y < 0 || y >= fh || x0 < 2 || x1 > fw) return false;
    const uint8_t* ref = f + (static_cast<size_t>(y) * static_cast<size_t>(fw) + static_cast<size_t>(x0 - 2)) * 4;
    int n = 0, same = 0;
    for (int x = x0 + 1; x < x1; x += 2, ++n) {
      const uint8_t* q = f + (static_cast<size_t>(y) * static_cast<size_t>(fw) + static_cast<size_t>(x)) * 4;
      same += std::abs(q[0] - ref[0]) <= m_facadeTolerance && std::abs(q[1] - ref[1]) <= m_facadeTolerance &&
              std::abs(q[2] - ref[2]) <= m_facadeTolerance;
    }
    return n > 0 && same * 5 >= n * 4;
  }

  void updateRoofs(const Percept& p) {
    if (!m_runner) return;
    std::optional<Roof> roof;
    for (const auto& l : p.lines()) {
      if (!l.horizontal || static_cast<float>(l.length_px) < m_roofMinLength) continue;
      const float y = (l.y0 + l.y1) * 0.5f;
      const bool under = l.x0 <= m_runner->x + 4 && l.x1 >= m_runner->x - 4;
      const bool below = y >= m_runner->footY - m_roofAboveFoot && y <= m_runner->footY + m_roofBelowMax;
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
        m_crateClearance = 10, m_bombHeight = 90, m_scanStep = 60, m_roofAboveFoot = 4, m_runnerFootPx = 19,
        m_shiftBandOffset = 3, m_shiftBandPx = 96;
  double m_shiftSearchGain = 1.5, m_frameLatencyS = 0, m_pressEndS = -1, m_shiftMinFrac = 0.5;
  bool m_skipRepeats = true;
  double m_cueGain = 19.5, m_cueOffset = -251, m_cueLow = 0.6, m_cueHigh = 1.5, m_cueTrust = 0.2;
  int m_cuePersistFrames = 2, m_cueDisagreeFrames = 0;  // speed_cue_persist_frames; frames in a row the cue disagreed
  int m_planCueFrames = 10;
  bool m_hallwayCheck = true;
  uint32_t m_interiorColour = 0x2e2e37;
  int m_hallwayProbePx = 6, m_hallwayMinPx = 24;
  double m_runnerHeightPx = 23;
  double m_planCueMargin = 0.05;
  std::deque<double> m_cueRecent;  // the camera-lag cue of the last plan_cue_frames frames with the runner found
  bool m_roofUnderNow = false;
  float m_groundTolPx = 3, m_groundBobPx = 5;
  double m_groundStickyS = 0.15, m_groundSeenS = -1;  // the last frame with the feet on the roof line after a press
  bool m_unseenMaxJump = true;
  float m_unseenLandingPx = 40;
  bool m_jumpCrates = true, m_pixelShift = true, m_primeColour = true, m_roofFromPixels = true;
  uint32_t m_roofColours[2] = {0x74747f, 0x3a3a44};
  int m_roofTolerance = 2, m_roofScanGap = 8, m_nextRoofMinRun = 10, m_objectTolerance = 1, m_objectMinPixels = 3;
  bool m_obstaclesFromPixels = true;
  uint32_t m_crateColours[2] = {0x6a6a76, 0x8a8a96}, m_bombColour = 0x303039, m_occluderColour = 0x1d1d23;
  PrimeParams m_prime;
  double m_airborneTimeout = 1.6;

  JumpPhysics m_physics = defaultRooftopPhysics();
  JumpPlanner m_planner;
  SpeedEstimator m_speed;
  ScrollShift m_shift;
  int64_t m_shiftPrevNs = 0;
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
  double m_scrollY = 0;               // perceived vertical scroll, working px
  std::vector<EdgeMark> m_edgesPrev;  // the previous frame's roof edges (scroll matching)
  int64_t m_edgesPrevNs = 0;
  double m_scrollMatchPx = 12;
  bool m_ceilingCheck = true, m_underCeiling = false;
  uint32_t m_skyColour = 0xb0b0bf;
  int m_skyTolerance = 6;
  double m_ceilingLeadS = 0.03;
  float m_ledgePx = 40;  // ledge_px
  int m_roofBackPx = 28;  // roof_back_px
  int m_roofOcclusionPx = 200, m_facadeProbePx = 6, m_facadeTolerance = 12, m_roofEndHoldFrames = 60, m_roofEndHeld = 0;
  float m_roofEndJumpPx = 24, m_sameRoofDyPx = 6, m_nextRoofMinWidthPx = 64;
  int64_t m_roofPrevNs = 0;
  int64_t m_logOffsetNs = 0, m_logLastNs = 0;  // perception log clock (kept across games)
  double m_lastSpeed = 0;
  bool m_requireGround = true;
  double m_crateGapMarginPx = 40, m_crateRunupS = 0.25;
  bool m_hitDetect = true;
  double m_hitSpeedFactor = 0.7, m_hitHoldS = 0.4, m_speedStaleS = 0.25, m_hitReachPx = 16;
  double m_crateAheadPx = -1, m_crateTrackPx = -1;  // the crate ahead: distance from the front now and when first seen
  int64_t m_crateSeenNs = 0, m_crateTrackNs = 0;
  double m_hitUntilS = -1, m_hitSpeed = 0, m_lastHitS = -1, m_crateJumpAfterHitS = 2, m_crateMinLeadS = 0.05, m_crateClusterS = 0.4;
  bool m_crateJumpArmed = true;  // crate jumps allowed this frame (crate_jump_after_hit_s)
  int m_crateHits = 0;  // this game's (notepad)
  bool m_landingHitDetect = true;
  double m_landingHitWindowS = 0.3, m_landingHitRatio = 0.85;
  int m_landingHitCount = 3;
  double m_landedS = -1, m_landingSpeed = 0;  // the last landing (first ground sighting after a press) and the speed then
  double m_shiftSpeed = 0, m_cueSpeed = 0;     // this frame's raw pixel-shift speed and camera-lag cue (notepad)
  int m_landingHits = 0;                      // of m_crateHits, found by detectLandingHit (notepad)
  int m_landingHitRun = 0;                    // shifts in a row in the hit band since it (-1: this landing's hit counted)
  bool m_sinkDetect = true, m_sinking = false;  // the roof under the runner collapses (notepad "sinking")
  double m_sinkMinPxS = 40, m_sinkWindowS = 0.1, m_sinkLandingMarginPx = 10, m_sinkClearancePx = 4;
  std::vector<SinkSample> m_sinkSamples;
  int64_t m_tick = 0;   // ticks so far (the blob memo's validity)
  struct BlobMemo { int64_t tick = -1; int x0 = 0, x1 = 0, y0 = 0, y1 = 0; std::optional<BlobBox> box; };
  mutable BlobMemo m_blobMemo[2];  // per kind (crate, bomb): this tick's last findBlobRight
};

}  // namespace saccade::agent::rooftop

SACCADE_DEFINE_AGENT(saccade::agent::rooftop::RooftopAgent, "rooftop", "rooftop")
