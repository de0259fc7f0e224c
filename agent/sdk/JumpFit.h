// JumpFit: learns JumpPhysics from a perception log (thesis 3.4.3): finds jump sequences (press to
// landing), fits a parabola to each with RansacParabola, regresses a on speed and apex height on
// the press time. The algorithm behind `saccade fit-jumps`; offline, not used in the frame loop.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/Result.h"
#include "sdk/JumpPhysics.h"
#include "sdk/PerceptionLog.h"
#include "sdk/RansacParabola.h"

namespace saccade::agent::sdk {

struct JumpSequence {
  size_t first = 0, last = 0;  // record indices, press frame .. landing frame
  double speedPxPerS = 0;      // speed estimate at the press
  double pressS = 0;           // press duration (press_ns, else the held frames)
  double apexPx = 0;           // highest observed height above take-off (RANSAC inliers)
  double landingS = 0;         // time from press to landing
  double descentPxPerS = 0;    // steepest descent rate (JumpFitParams::fallWindowFrames points); 0: too short a fall
  ParabolaFit fit;             // y(t) = a t^2 + b t + c, t in s from the press, y height in px
  int frames = 0;
};

struct JumpFitParams {
  int minFrames = 10;               // thesis: shorter series are discarded
  double maxJumpS = 2.5;            // a sequence longer than this is not a jump
  double landedStillPx = 0.75;      // |dy| below this for landedFrames frames = landed
  int landedFrames = 3;
  double fallMinS = 0.4;            // jumps falling this long from their peak measure the fall's speed cap ...
  int fallWindowFrames = 10;        // ... as their steepest line through this many consecutive points
  RansacParams ransac{2.5, 200, 0.99, 6};
  uint64_t seed = 1;
  int curvatureOrder = 2;           // highest power of v in a(v) (2: thesis eq. 3; a quadratic can
                                    // turn up beyond the logged speeds, 1 cannot)
};

struct JumpFitResult {
  std::vector<JumpSequence> jumps;  // accepted
  int discarded = 0;                // too short / no fit
  JumpPhysics physics;
  double corrSpeedCurvature = 0;    // r(speed, a)
  int fallJumps = 0;                // jumps with a long enough fall for the descent speed cap
};

std::vector<JumpSequence> findJumps(std::span<const PerceptionRecord> log, const JumpFitParams& params, int* discarded);
// Needs at least 4 accepted jumps; BadInput otherwise ("only 2 jumps ...").
core::Result<JumpFitResult> fitJumps(std::span<const PerceptionRecord> log, const JumpFitParams& params);
double pearson(std::span<const double> x, std::span<const double> y);

}  // namespace saccade::agent::sdk
