// SpeedEstimator on the rooftop game's own motion: landmarks are the truth's rooftop-edge endpoints
// and crate centres as the vision would see them (the frame's whole-pixel camera, resized to working
// px and rounded), sampled asynchronously (10-15 ms captures of a 60 Hz game). The runner is kept
// alive by the planner (PlannerPlay). Ground truth is allowed here: this is a test.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "PlannerPlay.h"
#include "core/Rng.h"
#include "sdk/SpeedEstimator.h"

using namespace saccade::agent::sdk;
namespace rt = saccade::games::rooftop;

namespace {

struct InGameResult {
  int checked = 0, holds = 0;  // holds: frames without a match
  double worst = 0, meanAbs = 0;
};

InGameResult runInGame(const SpeedEstimatorParams& params, uint64_t seed) {
  InGameResult res;
  rt::RooftopGame g(rt::RenderOptions::none());
  g.reset(seed);
  saccade::core::Rng rng(seed * 31);
  SpeedEstimator est(params);
  const JumpPlanner planner;
  double gameT = 0, agentT = 0.02, lastSlowdownT = -10;
  int holdLeft = 0, matchedRun = 0;
  double sumAbs = 0;
  while (gameT < 40.0 && !g.isOver()) {
    // Game steps up to the capture time (the agent sees the last frame rendered before it).
    while (gameT + rt::kDt <= agentT) {
      const rt::RooftopWorld& w = g.world();
      const rt::Runner& r = w.runner();
      bool jump = holdLeft > 0;
      if (holdLeft > 0) --holdLeft;
      if (!jump && r.onGround && r.groundBuilding >= 0) {
        const rt::Building& b = w.buildings()[static_cast<size_t>(r.groundBuilding)];
        const rt::Building& n = w.buildings()[static_cast<size_t>(1 - r.groundBuilding)];
        if (n.index == b.index + 1) {
          const JumpTarget tg{(r.x + rt::kRunnerW) * kWorkPerLogicalX, b.right() * kWorkPerLogicalX,
                              n.x * kWorkPerLogicalX, (b.y - n.y) * kWorkPerLogicalY};
          const JumpPlan p = planner.plan(r.vx * kWorkPerLogicalX, tg);
          if (p.decision != JumpDecision::NotYet) {
            holdLeft = std::max(1, static_cast<int>(std::lround(p.pressS * 60))) - 1;
            jump = true;
          }
        }
      }
      g.step(saccade::games::GameKeys{jump, false});
      gameT += rt::kDt;
      if (g.lastEvents().crateHit) lastSlowdownT = gameT;
    }
    const rt::RooftopTruth t = g.truth();
    std::vector<Landmark> lm;
    auto add = [&](double xLogical, LandmarkKind k) {
      const double x = std::round(xLogical * kWorkPerLogicalX);
      if (x >= 0 && x < 1024) lm.push_back(Landmark{static_cast<float>(x), k});
    };
    for (const auto& e : t.edges) { add(e.x0, LandmarkKind::EdgeStart); add(e.x1, LandmarkKind::EdgeEnd); }
    for (const auto& o : t.objects)
      if (!o.hit) add(o.box.x + o.box.w / 2, LandmarkKind::Object);
    est.update(static_cast<int64_t>(std::llround(agentT * 1e9)), lm);
    // Score when the scene is in steady motion: 3 s in, no crate slowdown in the last second (the
    // camera lerps behind a sudden change), something was matched.
    const double truthV = t.speed * kWorkPerLogicalX;
    // The speed is held while nothing is in view (thesis 3.4.1); score only once the estimator has
    // matched enough consecutive frames to refill both windows (15 + 10) after such a stretch.
    matchedRun = est.lastSupport() > 0 ? matchedRun + 1 : 0;
    if (matchedRun == 0) ++res.holds;
    if (agentT > 3.0 && agentT - lastSlowdownT > 1.0 && matchedRun >= 25 && !g.world().dead() && truthV > 1) {
      const double err = std::abs(est.speedPxPerS() - truthV) / truthV;
      res.worst = std::max(res.worst, err);
      sumAbs += err;
      ++res.checked;
    }
    agentT += rng.uniform(0.010, 0.015);
  }
  res.meanAbs = res.checked ? sumAbs / res.checked : 0;
  return res;
}

}  // namespace

TEST_CASE("speed from the game's own rendering, sampled asynchronously, is within a few percent") {
  SpeedEstimatorParams plain;
  plain.gameFrameS = 0;  // the outlier floor and the gate without the one-game-frame allowance
  plain.gatePx = 1e9;
  for (uint64_t seed : {1ull, 2ull, 3ull}) {
    const InGameResult r = runInGame(SpeedEstimatorParams{}, seed);
    const InGameResult p = runInGame(plain, seed);
    MESSAGE("seed " << seed << ": " << r.checked << " frames scored (" << r.holds << " unmatched), mean error " << r.meanAbs << ", worst " << r.worst
                    << " (without the game-frame allowance: mean " << p.meanAbs << ", worst " << p.worst << ")");
    CHECK(r.checked > 300);
    CHECK(r.meanAbs < 0.015);
    CHECK(r.worst < 0.10);  // right after crate slowdowns and holds the averages still lag
    CHECK(p.meanAbs > 3 * r.meanAbs);  // the allowance is what makes asynchronous sampling work
  }
}
