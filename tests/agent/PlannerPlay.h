// Test-only: plays seeded rooftop games with a JumpPlanner as the only brain (fed from ground truth
// converted to working px, presses executed with their exact duration in frames) and scores each
// gap jump: did the runner land on the roof it aimed for? Ground truth is allowed: a test fixture.
#pragma once

#include <algorithm>
#include <cmath>

#include "rooftop/RooftopGame.h"
#include "sdk/JumpPlanner.h"
#include "sdk/Units.h"

namespace saccade::tests {

namespace rt = games::rooftop;
using agent::sdk::JumpDecision;
using agent::sdk::JumpPlan;
using agent::sdk::JumpPlanner;
using agent::sdk::JumpTarget;
using agent::sdk::kWorkPerLogicalX;
using agent::sdk::kWorkPerLogicalY;
using games::GameKeys;

// The apex (working px above take-off) of a jump with the key held for `frames` game steps on a
// flat roof at vLogical (logical px/s).
inline double apexOfHold(double vLogical, int frames) {
  rt::RooftopWorld w = rt::RooftopWorld::flatArena(vLogical);
  const double y0 = w.runner().y;
  double apex = 0;
  for (int i = 0; i < 200; ++i) {
    w.step(i < frames);
    apex = std::max(apex, (y0 - w.runner().y) * kWorkPerLogicalY);
    if (i > 3 && w.runner().onGround) break;
  }
  return apex;
}

struct JumpOutcome {
  int scored = 0, landed = 0, walls = 0, falls = 0;
  double minSpeed = 1e9, maxSpeed = 0;
  double worstLandingErr = 0, sumLandingErr = 0;
};

// Plays seeded games with the planner as the only brain; returns per-jump outcomes.
inline JumpOutcome playWithPlanner(const JumpPlanner& planner, int seeds, int maxFrames) {
  JumpOutcome o;
  for (int seed = 1; seed <= seeds; ++seed) {
    rt::RooftopGame g(rt::RenderOptions::none());
    g.reset(static_cast<uint64_t>(seed));
    int holdLeft = 0;
    bool inJump = false;
    bool scoreThis = false;
    int targetIndex = -1;
    double plannedLandX = 0;
    for (int f = 0; f < maxFrames && !g.isOver(); ++f) {
      const rt::RooftopWorld& w = g.world();
      const rt::Runner& r = w.runner();
      if (inJump && r.onGround && holdLeft == 0) {
        const rt::Building& b = w.buildings()[static_cast<size_t>(r.groundBuilding)];
        if (scoreThis) {
          if (b.index == targetIndex) {
            ++o.landed;
            const double landX = (r.x + rt::kRunnerW - b.x) * kWorkPerLogicalX;  // from the roof start
            const double err = std::abs(landX - plannedLandX);
            o.worstLandingErr = std::max(o.worstLandingErr, err);
            o.sumLandingErr += err;
          }
        }
        inJump = false;
      }
      bool jump = holdLeft > 0;
      if (holdLeft > 0) --holdLeft;
      if (!inJump && r.onGround && r.groundBuilding >= 0) {
        const int cur = r.groundBuilding;
        const rt::Building& b = w.buildings()[static_cast<size_t>(cur)];
        const rt::Building& n = w.buildings()[static_cast<size_t>(1 - cur)];
        if (n.index == b.index + 1) {
          // Working px, in the world frame (the planner only uses differences).
          const double v = r.vx * kWorkPerLogicalX;
          JumpTarget tg;
          tg.runnerFrontX = (r.x + rt::kRunnerW) * kWorkPerLogicalX;
          tg.takeoffEndX = b.right() * kWorkPerLogicalX;  // the art's end (the 8 px ledge is invisible)
          tg.landingX = n.x * kWorkPerLogicalX;
          tg.heightPx = (b.y - n.y) * kWorkPerLogicalY;
          const JumpPlan p = planner.plan(v, tg);
          if (p.decision != JumpDecision::NotYet) {
            holdLeft = std::max(1, static_cast<int>(std::lround(p.pressS * 60.0)));
            jump = true;
            --holdLeft;
            inJump = true;
            targetIndex = n.index;
            plannedLandX = planner.params().landingMarginPx;
            scoreThis = b.kind != rt::BuildingKind::Hallway && n.kind != rt::BuildingKind::Hallway &&
                        n.kind != rt::BuildingKind::Bomb;
            if (scoreThis) {
              ++o.scored;
              o.minSpeed = std::min(o.minSpeed, v);
              o.maxSpeed = std::max(o.maxSpeed, v);
            }
          }
        }
      }
      g.step(GameKeys{jump, false});
      if (g.isOver() && inJump && scoreThis) {
        if (g.world().runner().cause == rt::DeathCause::Wall) ++o.walls;
        if (g.world().runner().cause == rt::DeathCause::Fall) ++o.falls;
      }
    }
  }
  return o;
}

}  // namespace saccade::tests
