// JumpPlanner implementation: thesis equations (1)-(4) plus the early/late decision.
#include "sdk/JumpPlanner.h"

#include <algorithm>
#include <cmath>

namespace saccade::agent::sdk {

const char* toString(JumpDecision d) {
  switch (d) {
    case JumpDecision::NotYet: return "not-yet";
    case JumpDecision::Press: return "press";
    case JumpDecision::MaxJump: return "max-jump";
  }
  return "?";
}

double JumpPlanner::apexOf(double pressS, double v) const {
  if (m_params.tapPressS > 0 && pressS <= m_params.tapPressS) return m_params.tapHeightPx;
  return m_physics.heightForPress(pressS, v);
}

JumpPlan JumpPlanner::plan(double v, const JumpTarget& tg) const {
  JumpPlan p;
  p.speedPxPerS = v;
  if (!(v > 1.0)) return p;  // no speed estimate yet: nothing sensible to plan
  const double x0 = tg.runnerFrontX + v * m_params.latencyS;  // where the press takes effect
  const double tDeadline = (tg.takeoffEndX - x0) / v;         // s of roof left for take-off
  const double tTarget = (tg.landingX + m_params.landingMarginPx - x0) / v;
  p.targetT = tTarget;
  p.targetY = tg.heightPx + m_params.clearancePx;
  p.reachableY = m_physics.maxHeight(v);
  double a = m_physics.curvature(v);
  if (!(a < -1.0)) a = -1.0;  // a fitted model must curve down; guard against a bad file
  p.a = a;
  const double fullPress = m_physics.maxPress(v);
  auto maxJump = [&] {
    p.decision = JumpDecision::MaxJump;
    p.pressS = maxJumpPressS(v);
    // The parabola of the biggest jump: apex reachableY, curvature a.
    p.b = std::sqrt(std::max(0.0, -4.0 * a * p.reachableY));
    p.apexT = -p.b / (2 * a);
    p.apexY = p.reachableY;
    return p;
  };
  if (std::isfinite(tg.ceilingPx) && tDeadline <= m_params.windowLeadS) {
    // A window: each press is a parabola through the take-off point with curvature a and its apex.
    const double lo = tg.heightPx + m_params.windowMarginPx, hi = tg.ceilingPx - m_params.windowMarginPx;
    struct Fit { double press = -1, miss = 0; };
    auto bestFrom = [&](double from) {  // the press passing the wall nearest the window's middle, from x = from
      Fit f;
      const double tWall = (tg.landingX - from) / v;
      constexpr int kSteps = 16;
      for (int i = m_params.tapPressS > 0 ? -1 : 0; i <= kSteps && tWall > 0 && lo <= hi; ++i) {  // -1: the tap
        const double press = i < 0 ? m_params.tapPressS : m_physics.minPressS + (fullPress - m_physics.minPressS) * i / kSteps;
        const double h = apexOf(press, v), b = std::sqrt(std::max(0.0, -4.0 * a * h));
        const double y = m_physics.heightAt(a, b, tWall);  // past the apex the fall is capped
        const double highest = -b / (2 * a) > tWall ? h : y;  // the path's highest point from the wall on
        // A speed error of windowSpeedError moves the passage by that fraction of tWall along the path.
        const double slope = std::max(2 * a * tWall + b, -m_physics.maxFallPxPerS);
        const double err = std::abs(slope) * tWall * m_params.windowSpeedError;
        if (y - err < lo || std::max(highest, y + err) > hi) continue;
        const double miss = std::abs(y - 0.5 * (lo + hi)) + err;
        if (f.press < 0 || miss < f.miss) f = {press, miss};
      }
      return f;
    };
    const Fit now = bestFrom(x0), next = bestFrom(x0 + v * m_params.framePeriodS);
    // Take off at the best moment: feasible now, and the next decision would not pass nearer the middle.
    if (now.press >= 0 && (next.press < 0 || now.miss <= next.miss || tDeadline <= m_params.framePeriodS)) {
      p.decision = JumpDecision::Press;
      p.pressS = now.press;
      p.apexY = apexOf(now.press, v);
      p.b = std::sqrt(std::max(0.0, -4.0 * a * p.apexY));
      p.apexT = -p.b / (2 * a);
      p.targetT = (tg.landingX - x0) / v;
      p.targetY = lo;
      return p;
    }
    if (tDeadline > m_params.framePeriodS) return p;  // not yet: a better (or any) window passage comes
  }
  if (tDeadline > m_params.maxLeadS) return p;  // far from the edge: not yet
  if (tTarget <= 1e-3) return maxJump();
  p.b = (p.targetY - a * tTarget * tTarget) / tTarget;  // eq. (4)
  if (p.b <= 0) {  // the target is reachable without rising: the smallest jump
    p.b = 0;
    p.apexT = 0;
    p.apexY = 0;
  } else {
    p.apexT = -p.b / (2 * a);                  // eq. (2)
    p.apexY = -p.b * p.b / (4 * a);
  }
  if (p.apexY <= p.reachableY) {
    p.decision = JumpDecision::Press;
    p.pressS = m_params.tapPressS > 0 && p.apexY <= m_params.tapHeightPx
                   ? m_params.tapPressS
                   : std::clamp(m_physics.pressForHeight(p.apexY), m_physics.minPressS, fullPress);
    return p;
  }
  // Not reachable. Needed apex height is smallest at tStar = sqrt(-y/a): farther than that,
  // waiting lowers it (too early); nearer, waiting raises it (too late: the biggest jump now).
  const double tStar = p.targetY > 0 ? std::sqrt(-p.targetY / a) : 0.0;
  if (tTarget > tStar && tDeadline > m_params.framePeriodS) return p;  // not yet
  return maxJump();
}

std::vector<Point2> JumpPlanner::trajectory(const JumpPlan& plan, double x0, double y0, double dropPx, int n) const {
  std::vector<Point2> out;
  if (plan.decision == JumpDecision::NotYet || n < 2 || plan.a >= 0) return out;
  // y(t) = a t^2 + b t reaches -dropPx at the positive root.
  const double disc = plan.b * plan.b + 4 * plan.a * dropPx;
  const double tEnd = disc >= 0 ? (-plan.b - std::sqrt(disc)) / (2 * plan.a) : plan.apexT * 2;
  out.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double t = tEnd * i / (n - 1);
    out.push_back(Point2{x0 + plan.speedPxPerS * t, y0 - (plan.a * t * t + plan.b * t)});
  }
  return out;
}

}  // namespace saccade::agent::sdk
