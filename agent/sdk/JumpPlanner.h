// JumpPlanner (thesis 3.4.2): given the speed estimate and the next rooftop, decides "not yet",
// "press now for p seconds" or "biggest jump now", with the parabola y(t) = a t^2 + b t it expects
// (for the UI overlay). Input from SpeedEstimator + the agent's rooftop lines; output to the Action.
// Units: working px (x right; heights above the take-off point, up positive), s, px/s.
#pragma once

#include <limits>
#include <vector>

#include "sdk/JumpPhysics.h"
#include "sdk/RansacParabola.h"

namespace saccade::agent::sdk {

struct JumpTarget {
  double runnerFrontX = 0;  // working px: the runner's leading (right) edge, not its centroid
  double takeoffEndX = 0;   // working px: where the current rooftop ends (the last take-off point)
  double landingX = 0;      // working px: where the next rooftop starts (its edge must be cleared)
  double heightPx = 0;      // working px: next rooftop top above the current one (negative: lower)
  // A hallway's window: the feet must pass landingX at most this high and stay under it from there on
  // (the ceiling's underside minus the runner's height, above the current roof). Infinite: no ceiling.
  double ceilingPx = std::numeric_limits<double>::infinity();
};

struct JumpPlannerParams {
  double clearancePx = 6.0;     // extra height over the next roof's edge
  double landingMarginPx = 12.0;// aim this far past the next roof's start
  double latencyS = 0.0;        // time until the press takes effect (capture-to-key latency)
  double framePeriodS = 1.0 / 60.0;  // time to the next decision: take off now if waiting misses the edge
  double maxLeadS = 0.30;       // plan only within this time before the take-off edge ("close enough")
  double windowLeadS = 0.8;     // a window (finite ceilingPx): plan within this time before the edge
  double windowMarginPx = 4.0;  // a window: pass landingX at least this far inside it (floor .. ceiling)
  double windowSpeedError = 0.05;  // a window: the passage must fit with the speed this fraction off
  // The biggest jump holds the key this long past the press limit at the estimated speed: the game
  // ends the rise at its own limit, so holding longer costs nothing, while a hold that ends early
  // (the speed estimate up to ~10% low, a press spanning one 60 Hz step fewer than its length) loses
  // ~8 px of rise per step.
  double maxJumpExtraS = 3.0 / 60.0;
  // A tap: a press shorter than the physics' min press rises at the slow speed only and stops far
  // below the press-height line (rooftop: 1-5 frames held give 25-45 px, 6 frames 85 px). A plan
  // needing at most tapHeightPx presses tapPressS instead of the min press (a shorter, lower flight
  // lands nearer its target); 0: no taps.
  double tapPressS = 0.0;
  double tapHeightPx = 0.0;  // the least apex of a tapPressS press (working px)
};

enum class JumpDecision {
  NotYet,   // too early: wait (thesis: the function returns 0)
  Press,    // press now for pressS
  MaxJump,  // too late for the planned jump: the biggest one now (pressS = the longest useful press)
};
const char* toString(JumpDecision d);

struct JumpPlan {
  JumpDecision decision = JumpDecision::NotYet;
  double pressS = 0;       // press duration (Press, MaxJump)
  double a = 0, b = 0;     // the parabola y(t) = a t^2 + b t, px and s
  double targetT = 0;      // s from take-off until the landing point is reached
  double targetY = 0;      // px above take-off that must be cleared there
  double apexT = 0;        // -b / (2a)
  double apexY = 0;        // needed apex height
  double reachableY = 0;   // the highest apex at this speed
  double speedPxPerS = 0;
};

class JumpPlanner {
 public:
  explicit JumpPlanner(JumpPhysics physics = defaultRooftopPhysics(), JumpPlannerParams params = {})
      : m_physics(physics), m_params(params) {}
  void setPhysics(const JumpPhysics& p) { m_physics = p; }
  void setParams(const JumpPlannerParams& p) { m_params = p; }
  const JumpPhysics& physics() const { return m_physics; }
  const JumpPlannerParams& params() const { return m_params; }

  // A finite target.ceilingPx: the press in [min, max] whose path passes landingX nearest the middle
  // of the window (heightPx .. ceilingPx, windowMarginPx inside both, with the speed windowSpeedError
  // off either way) and stays under the ceiling after it, at the decision where it passes nearest;
  // not yet while none does and the edge is more than a decision away, then the plan without it.
  JumpPlan plan(double speedPxPerS, const JumpTarget& target) const;
  // The hold of the biggest jump at this speed estimate (MaxJump's pressS).
  double maxJumpPressS(double speedPxPerS) const { return m_physics.maxPress(speedPxPerS) + m_params.maxJumpExtraS; }
  // The apex of a press (working px): a tap's tapHeightPx, else the press-height line.
  double apexOf(double pressS, double speedPxPerS) const;
  // The expected path in working-image coordinates (Point2::t holds x, y down), from the take-off point (x0, y0 = the
  // runner's feet) until it falls dropPx below take-off; n points. Empty for NotYet.
  std::vector<Point2> trajectory(const JumpPlan& plan, double x0, double y0, double dropPx, int n) const;

 private:
  JumpPhysics m_physics;
  JumpPlannerParams m_params;
};

}  // namespace saccade::agent::sdk
