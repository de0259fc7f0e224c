// JumpPlanner against the game it models: plans from ground truth converted to working px (the
// planner's input, without vision noise), executes the press with its exact duration in the
// headless RooftopGame and checks where the runner lands. Ground truth is allowed here (a test).
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "rooftop/RooftopGame.h"
#include "rooftop/RooftopWorld.h"
#include "sdk/JumpPlanner.h"
#include "sdk/Units.h"
#include "PlannerPlay.h"

using namespace saccade::agent::sdk;
using saccade::games::GameKeys;
using saccade::tests::apexOfHold;

TEST_CASE("decision logic: far -> not yet, reachable -> press, too close -> biggest jump") {
  const JumpPlanner planner;
  const double v = 800;  // working px/s
  JumpTarget tg{100, 600, 760, 30};
  CHECK(std::string(toString(planner.plan(v, tg).decision)) == toString(JumpDecision::NotYet));  // 0.6 s before the edge
  tg.runnerFrontX = 450;  // 0.19 s before the edge
  const JumpPlan p = planner.plan(v, tg);
  CHECK(std::string(toString(p.decision)) == toString(JumpDecision::Press));
  CHECK(p.pressS >= planner.physics().minPressS);
  CHECK(p.pressS <= planner.physics().maxPress(v));
  CHECK(p.apexT > 0);
  CHECK(p.apexY <= p.reachableY);
  // A very high target close to the edge: not reachable and no time left -> the biggest jump.
  JumpTarget high{590, 600, 700, 500};
  const JumpPlan m = planner.plan(v, high);
  CHECK(std::string(toString(m.decision)) == toString(JumpDecision::MaxJump));
  CHECK(m.pressS == doctest::Approx(planner.maxJumpPressS(v)));
  // The same high target far before the edge (but within the lead): wait.
  JumpTarget highFar{420, 600, 1400, 20};
  CHECK(std::string(toString(planner.plan(v, highFar).decision)) == toString(JumpDecision::NotYet));
  CHECK(std::string(toString(planner.plan(0, tg).decision)) == toString(JumpDecision::NotYet));  // no speed: nothing to plan
  // The overlay trajectory starts at the feet and rises.
  const auto path = planner.trajectory(p, 450, 200, 0, 20);
  REQUIRE(path.size() == 20);
  CHECK(path[0].t == doctest::Approx(450));
  CHECK(path[0].y == doctest::Approx(200));
  CHECK(path[5].y < 200);
}

TEST_CASE("planned presses reproduce the apex heights of the game (flat roof, several speeds)") {
  const JumpPlanner planner;
  const JumpPhysics& ph = planner.physics();
  double worst = 0;
  for (double vLogical : {250.0, 350.0, 500.0, 650.0, 800.0}) {
    const double v = vLogical * kWorkPerLogicalX;
    for (double needed : {90.0, 110.0, 130.0, 160.0, 190.0}) {
      if (needed > ph.maxHeight(v)) continue;
      const double press = ph.pressForHeight(needed);
      if (press < ph.minPressS) continue;
      const double apex = apexOfHold(vLogical, static_cast<int>(std::lround(press * 60.0)));
      worst = std::max(worst, std::abs(apex - needed));
      CHECK(apex == doctest::Approx(needed).epsilon(0.12));
    }
  }
  MESSAGE("largest apex error " << worst << " working px (frame quantization: 1/60 s of rise = 8 px)");
}

TEST_CASE("a tap for a target the min press overflies: the game's tap rises as high as planned, lower than the min press") {
  JumpPlannerParams params;
  params.tapPressS = 0.06;
  params.tapHeightPx = 35;
  const JumpPlanner planner(defaultRooftopPhysics(), params);
  const double vLogical = 300, v = vLogical * kWorkPerLogicalX;
  // A roof 60 px lower, 0.1 s before the edge: no rise needed, the smallest jump is a tap.
  const JumpPlan p = planner.plan(v, JumpTarget{100, 100 + 0.1 * v, 200 + 0.1 * v, -60});
  REQUIRE(std::string(toString(p.decision)) == toString(JumpDecision::Press));
  CHECK(p.pressS == doctest::Approx(0.06));
  CHECK(planner.apexOf(p.pressS, v) == doctest::Approx(35));
  // Without taps: the min press.
  CHECK(JumpPlanner().plan(v, JumpTarget{100, 100 + 0.1 * v, 200 + 0.1 * v, -60}).pressS == doctest::Approx(0.1));
  // In the game a 0.06 s press spans 3 or 4 steps: at least tapHeightPx, well below the 6-step min press.
  for (int frames : {static_cast<int>(std::floor(p.pressS * 60.0)), static_cast<int>(std::ceil(p.pressS * 60.0))}) {
    CAPTURE(frames);
    CHECK(apexOfHold(vLogical, frames) >= params.tapHeightPx);
    CHECK(apexOfHold(vLogical, frames) < apexOfHold(vLogical, 6) - 30);
  }
}

TEST_CASE("the biggest jump rises as high as the game allows with the speed estimate up to 10% low") {
  const JumpPlanner planner;
  // The game's own limit ends the rise; the hold of a biggest jump may span one 60 Hz step fewer
  // than its length (the press's phase against the game's steps): count the fewest steps.
  for (double vLogical : {250.0, 350.0, 500.0, 650.0}) {
    const double full = apexOfHold(vLogical, 60);  // held far past any limit
    for (double low : {0.0, 0.05, 0.10}) {
      const double vEstimate = vLogical * kWorkPerLogicalX * (1.0 - low);
      const JumpPlan m = planner.plan(vEstimate, JumpTarget{590, 600, 700, 500});
      REQUIRE(std::string(toString(m.decision)) == toString(JumpDecision::MaxJump));
      const int fewest = static_cast<int>(std::floor(m.pressS * 60.0));
      CAPTURE(vLogical);
      CAPTURE(low);
      CHECK(apexOfHold(vLogical, fewest) == doctest::Approx(full));
    }
  }
}

TEST_CASE("the planner clears the gaps of real rooftop levels and lands near the next roof's start") {
  const JumpPlanner planner;
  const saccade::tests::JumpOutcome o = saccade::tests::playWithPlanner(planner, 12, 60 * 120);
  MESSAGE("scored jumps " << o.scored << ", landed on target " << o.landed << ", wall deaths " << o.walls << ", falls "
                          << o.falls << "; speeds " << o.minSpeed << ".." << o.maxSpeed
                          << " working px/s; landing error vs plan mean "
                          << (o.landed ? o.sumLandingErr / o.landed : 0) << " max " << o.worstLandingErr << " px");
  CHECK(o.scored >= 60);
  CHECK(o.landed >= 0.9 * o.scored);
  CHECK(o.maxSpeed > 2.0 * o.minSpeed);  // several speeds were exercised
}

TEST_CASE("the descent is capped: past the cap the path falls on a line, above the parabola") {
  const JumpPhysics ph = defaultRooftopPhysics();
  const double a = -900, b = 500;  // apex at 0.28 s; y' = -480 at (500 + 480) / 1800 = 0.544 s
  CHECK(ph.heightAt(a, b, 0.3) == doctest::Approx(a * 0.09 + b * 0.3));
  const double tCap = (b + ph.maxFallPxPerS) / (-2 * a);
  CHECK(ph.heightAt(a, b, tCap + 0.2) == doctest::Approx(ph.heightAt(a, b, tCap) - 0.2 * ph.maxFallPxPerS));
  CHECK(ph.heightAt(a, b, tCap + 0.2) > a * (tCap + 0.2) * (tCap + 0.2) + b * (tCap + 0.2));
}

TEST_CASE("a hallway's window: the press passes the wall inside it, where the plan without the ceiling is too high") {
  const JumpPlanner planner;
  const JumpPhysics& ph = planner.physics();
  const double v = 750;  // working px/s; decisions every 12 ms
  // The floor 102 px below the take-off, the feet must stay under -48 (the ceiling minus the runner).
  auto firstPress = [&](JumpTarget tg) {
    for (double front = 0; front < tg.takeoffEndX; front += v * 0.012) {
      tg.runnerFrontX = front;
      const JumpPlan p = planner.plan(v, tg);
      if (p.decision != JumpDecision::NotYet) return std::make_pair(p, (tg.landingX - front) / v);
    }
    return std::make_pair(JumpPlan{}, 0.0);
  };
  JumpTarget window{0, 600, 740, -102, -48};
  const auto [p, tWall] = firstPress(window);
  REQUIRE(std::string(toString(p.decision)) == toString(JumpDecision::Press));
  const double y = ph.heightAt(p.a, p.b, tWall);
  MESSAGE("window passage " << y << " px at " << tWall << " s, press " << p.pressS << " s");
  CHECK(y >= -102 + planner.params().windowMarginPx);
  CHECK(y <= -48 - planner.params().windowMarginPx);
  CHECK((p.apexT <= tWall || p.apexY <= -48));  // and under the ceiling from the wall on
  // Without the ceiling the same target is planned over the floor's edge: it misses the window.
  JumpTarget open = window;
  open.ceilingPx = std::numeric_limits<double>::infinity();
  const auto [q, tq] = firstPress(open);
  REQUIRE(std::string(toString(q.decision)) != toString(JumpDecision::NotYet));
  const double hOpen = ph.heightForPress(q.pressS, v), bOpen = std::sqrt(-4 * q.a * hOpen);  // the press's own path
  const double yOpen = ph.heightAt(q.a, bOpen, tq), highestOpen = -bOpen / (2 * q.a) > tq ? hOpen : yOpen;
  MESSAGE("without the ceiling: " << yOpen << " px at " << tq << " s, highest from there " << highestOpen);
  CHECK(highestOpen > -48);
  // A window no press fits (a floor 90 px below, the ceiling 4 px above it): the plan without it, at the edge.
  const auto [r, tr] = firstPress(JumpTarget{0, 600, 740, -90, -86});
  CHECK(std::string(toString(r.decision)) != toString(JumpDecision::NotYet));
  CHECK(tr <= (740.0 - 600.0) / v + 0.03);
}
