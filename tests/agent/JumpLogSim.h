// Test-only: writes a perception log as the vision agent would, from the headless rooftop game
// plus a perception model (runner position from ground truth + noise + integer rounding, the
// SpeedEstimator's output modelled as the true speed + 1% noise), through the SDK's
// PerceptionLogWriter. Ground truth is allowed here: this is a test fixture, not agent code.
#pragma once

#include <cmath>
#include <string>

#include "core/Rng.h"
#include "rooftop/RooftopWorld.h"
#include "sdk/PerceptionLog.h"
#include "sdk/Units.h"

namespace saccade::tests {

struct JumpLogSimOptions {
  int arenas = 8;              // flat roofs at start speeds spread over 150..800 logical px/s
  int jumpsPerArena = 9;
  double pressMinS = 0.10, pressMaxS = 0.40;  // random press durations (longer than the limit too)
  double positionNoisePx = 0.4;
  uint64_t seed = 11;
};

// Returns the number of presses issued.
inline int writeJumpLog(const std::string& path, const JumpLogSimOptions& o, std::string* error = nullptr) {
  namespace rt = games::rooftop;
  namespace sdk = agent::sdk;
  sdk::PerceptionLogWriter writer;
  if (auto s = writer.open(path); !s) {
    if (error) *error = s.error().message;
    return -1;
  }
  core::Rng rng(o.seed);
  int presses = 0;
  double tOffset = 0;  // arenas follow each other on one clock
  for (int arena = 0; arena < o.arenas; ++arena) {
    const double v0 = 150.0 + (800.0 - 150.0) * arena / std::max(1, o.arenas - 1);
    rt::RooftopWorld w = rt::RooftopWorld::flatArena(v0);
    double gameT = 0;          // time of the last game step (s)
    double agentT = 0.05;      // next capture
    double pressStart = -1, pressEnd = -1;
    double nextPressAt = 0.6;  // s
    int jumps = 0;
    while (jumps < o.jumpsPerArena || pressEnd > agentT - 1.5) {
      // Step the game up to the capture time; keys take effect at their timestamps.
      while (gameT + rt::kDt <= agentT) {
        gameT += rt::kDt;
        w.step(gameT >= pressStart && gameT < pressEnd);
      }
      const rt::Runner& r = w.runner();
      sdk::PerceptionRecord rec;
      rec.tNs = static_cast<int64_t>(std::llround((tOffset + agentT) * 1e9));
      const double camX = std::floor(w.cameraX()), camY = std::floor(w.cameraY());
      rec.runnerFound = true;
      rec.runnerX = std::round((r.x + rt::kRunnerW / 2 - camX) * sdk::kWorkPerLogicalX + rng.normal(0, o.positionNoisePx));
      rec.runnerY = std::round((r.y + rt::kRunnerH / 2 - camY) * sdk::kWorkPerLogicalY + rng.normal(0, o.positionNoisePx));
      rec.scrollY = std::round(camY * sdk::kWorkPerLogicalY);
      rec.speedPxPerS = r.vx * sdk::kWorkPerLogicalX * (1.0 + rng.normal(0, 0.01));
      rec.jumpHeld = agentT >= pressStart && agentT < pressEnd;
      const double processing = 0.012;  // the press is issued when the frame's processing is done
      if (jumps < o.jumpsPerArena && agentT >= nextPressAt && r.onGround && !rec.jumpHeld) {
        const double dur = rng.uniform(o.pressMinS, o.pressMaxS);
        pressStart = agentT + processing;
        pressEnd = pressStart + dur;
        rec.pressNs = static_cast<int64_t>(std::llround(dur * 1e9));
        nextPressAt = pressEnd + 1.6 + rng.uniform(0.0, 0.5);
        ++jumps;
        ++presses;
      }
      writer.write(rec);
      agentT += rng.uniform(0.010, 0.015);
    }
    tOffset += agentT + 1.0;
  }
  return presses;
}

}  // namespace saccade::tests
