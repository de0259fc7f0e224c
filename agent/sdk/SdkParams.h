// Declares the SDK algorithms' tunables as plugin parameters (so they appear in the host's UI,
// presets and --set as agent.<plugin>.<prefix>.<name>) and reads them back into the param structs
// between frames. Header-only; call declare*() from Agent::declareParams, read*() at the top of tick().
#pragma once

#include <string>

#include "sdk/Agent.h"
#include "sdk/JumpPlanner.h"
#include "sdk/ScreenDetector.h"
#include "sdk/SpeedEstimator.h"

namespace saccade::agent::sdk {

namespace detail {
inline std::string paramName(const char* prefix, const char* name) {
  std::string s = prefix;
  s += '.';
  s += name;
  return s;
}
}  // namespace detail

// Returns false if any declaration was refused by the host.
inline bool declareSpeedParams(Host& h, const SpeedEstimatorParams& d = {}, const char* prefix = "speed") {
  using detail::paramName;
  bool ok = true;
  ok &= h.declareFloat(paramName(prefix, "match_tolerance_px").c_str(), d.matchTolerancePx, 0.0, 20.0, "px",
                       "displacements within this agree");
  ok &= h.declareFloat(paramName(prefix, "rightward_tolerance_px").c_str(), d.rightwardTolerancePx, 0.0, 20.0, "px",
                       "largest rightward displacement accepted (the world scrolls left)");
  ok &= h.declareInt(paramName(prefix, "mean_window").c_str(), d.meanWindow, 1, 100, "frames", "step 1 window (thesis 15)");
  ok &= h.declareInt(paramName(prefix, "smooth_window").c_str(), d.smoothWindow, 1, 100, "frames", "step 2 window (thesis 10)");
  ok &= h.declareFloat(paramName(prefix, "outlier_sigmas").c_str(), d.outlierSigmas, 0.1, 10.0, "",
                       "samples beyond this many standard deviations are dropped (thesis 1)");
  ok &= h.declareFloat(paramName(prefix, "outlier_floor_px").c_str(), d.outlierFloorPx, 0.0, 20.0, "px",
                       "an outlier must also be this far off in displacement (rasterization)");
  ok &= h.declareBool(paramName(prefix, "compensate_lag").c_str(), d.compensateLag, "add acceleration x averaging lag");
  return ok;
}

inline void readSpeedParams(const Host& h, SpeedEstimatorParams& p, const char* prefix = "speed") {
  using detail::paramName;
  p.matchTolerancePx = h.number(paramName(prefix, "match_tolerance_px").c_str(), p.matchTolerancePx);
  p.rightwardTolerancePx = h.number(paramName(prefix, "rightward_tolerance_px").c_str(), p.rightwardTolerancePx);
  p.meanWindow = static_cast<int>(h.integer(paramName(prefix, "mean_window").c_str(), p.meanWindow));
  p.smoothWindow = static_cast<int>(h.integer(paramName(prefix, "smooth_window").c_str(), p.smoothWindow));
  p.outlierSigmas = h.number(paramName(prefix, "outlier_sigmas").c_str(), p.outlierSigmas);
  p.outlierFloorPx = h.number(paramName(prefix, "outlier_floor_px").c_str(), p.outlierFloorPx);
  p.compensateLag = h.flag(paramName(prefix, "compensate_lag").c_str(), p.compensateLag);
}

inline bool declarePlannerParams(Host& h, const JumpPlannerParams& d = {}, const char* prefix = "jump") {
  using detail::paramName;
  bool ok = true;
  ok &= h.declareFloat(paramName(prefix, "clearance_px").c_str(), d.clearancePx, 0.0, 100.0, "px",
                       "extra height over the next roof's edge");
  ok &= h.declareFloat(paramName(prefix, "landing_margin_px").c_str(), d.landingMarginPx, 0.0, 300.0, "px",
                       "aim this far past the next roof's start");
  ok &= h.declareFloat(paramName(prefix, "latency_s").c_str(), d.latencyS, 0.0, 0.2, "s",
                       "capture-to-key latency the plan allows for");
  ok &= h.declareFloat(paramName(prefix, "frame_period_s").c_str(), d.framePeriodS, 0.001, 0.1, "s",
                       "time to the next decision");
  ok &= h.declareFloat(paramName(prefix, "max_lead_s").c_str(), d.maxLeadS, 0.01, 2.0, "s",
                       "plan only this close (in time) to the take-off edge");
  return ok;
}

inline void readPlannerParams(const Host& h, JumpPlannerParams& p, const char* prefix = "jump") {
  using detail::paramName;
  p.clearancePx = h.number(paramName(prefix, "clearance_px").c_str(), p.clearancePx);
  p.landingMarginPx = h.number(paramName(prefix, "landing_margin_px").c_str(), p.landingMarginPx);
  p.latencyS = h.number(paramName(prefix, "latency_s").c_str(), p.latencyS);
  p.framePeriodS = h.number(paramName(prefix, "frame_period_s").c_str(), p.framePeriodS);
  p.maxLeadS = h.number(paramName(prefix, "max_lead_s").c_str(), p.maxLeadS);
}

inline bool declareScreenParams(Host& h, const ScreenDetectorParams& d = {}, const char* prefix = "screen") {
  using detail::paramName;
  bool ok = true;
  ok &= h.declareFloat(paramName(prefix, "game_over_white_fraction").c_str(), d.gameOverWhiteFraction, 0.0, 1.0, "",
                       "white pixels (fraction of the frame) of a game-over screen");
  ok &= h.declareFloat(paramName(prefix, "game_over_band_fraction").c_str(), d.gameOverBandFraction, 0.0, 1.0, "",
                       "band-colour pixels (fraction of the frame) of a game-over screen");
  ok &= h.declareFloat(paramName(prefix, "pause_pale_fraction").c_str(), d.pausePaleFraction, 0.0, 1.0, "",
                       "pale pixels (fraction of the frame) of a pause screen");
  ok &= h.declareInt(paramName(prefix, "pale_level").c_str(), d.paleLevel, 0, 255, "", "min channel of a pale pixel");
  ok &= h.declareInt(paramName(prefix, "step").c_str(), d.step, 1, 16, "rows", "count every step-th row of the frame");
  return ok;
}

inline void readScreenParams(const Host& h, ScreenDetectorParams& p, const char* prefix = "screen") {
  using detail::paramName;
  p.gameOverWhiteFraction = h.number(paramName(prefix, "game_over_white_fraction").c_str(), p.gameOverWhiteFraction);
  p.gameOverBandFraction = h.number(paramName(prefix, "game_over_band_fraction").c_str(), p.gameOverBandFraction);
  p.pausePaleFraction = h.number(paramName(prefix, "pause_pale_fraction").c_str(), p.pausePaleFraction);
  p.paleLevel = static_cast<int>(h.integer(paramName(prefix, "pale_level").c_str(), p.paleLevel));
  p.step = static_cast<int>(h.integer(paramName(prefix, "step").c_str(), p.step));
}

}  // namespace saccade::agent::sdk
