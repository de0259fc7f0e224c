// SpeedEstimator on the rooftop game's own motion, sampled asynchronously (10-15 ms captures of a
// 60 Hz game): landmarks are the truth's rooftop-edge endpoints and crate centres as the vision would
// see them (the frame's whole-pixel camera, resized to working px and rounded), or the rendered
// frames' pixel shift (ScrollShift). The same frames check CharacterPrime against the runner's
// sprite. The runner is kept alive by the planner (PlannerPlay). Ground truth is allowed: a test.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "PlannerPlay.h"
#include "core/Rng.h"
#include "sdk/CharacterPrime.h"
#include "sdk/ScanLine.h"
#include "sdk/ScrollShift.h"
#include "sdk/SpeedEstimator.h"

using namespace saccade::agent::sdk;
namespace rt = saccade::games::rooftop;

namespace {

struct InGameResult {
  int checked = 0, holds = 0;  // holds: frames without a match
  double worst = 0, meanAbs = 0;
  int runnerFrames = 0, runnerFound = 0;  // pixel mode: frames with a live runner, primed within 5 px
};

enum class Source { Landmarks, Pixels };

InGameResult runInGame(const SpeedEstimatorParams& params, uint64_t seed, Source source = Source::Landmarks) {
  InGameResult res;
  const bool pixels = source == Source::Pixels;
  rt::RooftopGame g(pixels ? rt::RenderOptions{} : rt::RenderOptions::none());
  std::vector<uint8_t> frame(pixels ? saccade::games::kFrameBytes : 0);
  ScrollShift shift;
  double lastShiftT = -1;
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
    const int64_t tNs = static_cast<int64_t>(std::llround(agentT * 1e9));
    if (pixels) {
      // As the rooftop plugin does: the runner primed by colour, the roof under it and the next one
      // scanned by the roof colour, the shift measured on those buildings' facades only.
      g.render(frame);
      const int w = saccade::games::kFrameWidth, h = saccade::games::kFrameHeight;
      const auto blob = primeCharacter(frame.data(), w, h, PrimeRegion{0, 0, 300, h}, PrimeParams{});
      if (!g.world().dead()) {
        ++res.runnerFrames;
        const double mx = (t.runnerSprite.x + t.runnerSprite.w / 2) * 2, my = (t.runnerSprite.y + t.runnerSprite.h / 2) * 2;
        if (blob && std::hypot(blob->cx - mx, blob->cy - my) <= 5.0) ++res.runnerFound;
      }
      static constexpr uint32_t kRoof[1] = {0x74747f}, kGirder[1] = {0x1d1d23};
      const ColourSet roof{kRoof, 2}, girder{kGirder, 2};
      const auto roofY = blob ? scanDown(frame.data(), w, h, static_cast<int>(blob->cx), blob->y1 - 4, h, roof) : std::nullopt;
      std::optional<ScrollShiftResult> s;
      if (roofY) {
        const int end = scanRight(frame.data(), w, h, static_cast<int>(blob->cx) - 8, *roofY, roof, 8, &girder);
        std::vector<std::pair<int, int>> spans{{0, end + 1}};
        int lowest = *roofY;
        if (auto next = findRunRight(frame.data(), w, h, end + 1, 0, h, roof, 10)) {
          spans.emplace_back(next->x, scanRight(frame.data(), w, h, next->x, next->y, roof, 8, &girder) + 1);
          lowest = std::max(lowest, next->y);
        }
        ScrollShiftParams sp;
        sp.maxShiftPx = est.valid() ? std::clamp(1.5 * est.speedPxPerS() / kWorkPerScreenX / 60.0 + 8.0, 16.0, 80.0) : 80.0;
        shift.setParams(sp);
        s = shift.update(frame.data(), w, h, lowest + 4, lowest + 124, spans, &girder);
      } else {
        shift.reset();
        lastShiftT = -1;
      }
      if (s && lastShiftT > 0) est.addDisplacement(tNs, agentT - lastShiftT, s->dxPx * kWorkPerScreenX);
      else est.hold();
      if (roofY) lastShiftT = agentT;
    } else {
      est.update(tNs, lm);
    }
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

TEST_CASE("speed from the pixel shift of the rendered building band is within a few percent, and the runner is primed by colour") {
  for (uint64_t seed : {1ull, 2ull}) {
    const InGameResult r = runInGame(SpeedEstimatorParams{}, seed, Source::Pixels);
    const double runnerRate = static_cast<double>(r.runnerFound) / std::max(1, r.runnerFrames);
    MESSAGE("seed " << seed << ": " << r.checked << " frames scored (" << r.holds << " unmeasured), mean error " << r.meanAbs
                    << ", worst " << r.worst << "; runner primed within 5 px in " << runnerRate * 100 << "% of " << r.runnerFrames << " frames");
    // Measured (2026-12-14): mean 0.9-1.3%, worst 4.7-12%, runner 87-89% (the centroid of the dark
    // pixels, not the sprite's middle, during jump poses).
    CHECK(r.checked > 300);
    CHECK(r.meanAbs < 0.04);
    CHECK(r.worst < 0.25);
    CHECK(runnerRate > 0.85);
  }
}

// A periodic facade (a hallway's window grid) matches at every whole period: with something that
// stays put on screen (the runner, a HUD) as much as something that moves, the tie goes to the
// smallest shift, 0, when the world moved by one period. Repeated pictures are flagged, and a
// search that starts at minShiftPx (callers that skip repeats know every new picture moved) finds
// the motion.
TEST_CASE("ScrollShift flags repeated pictures, and minShiftPx resolves a periodic band") {
  const int w = 240, h = 20, period = 12;
  auto band = [&](int offset) {
    std::vector<uint8_t> img(static_cast<size_t>(w * h * 4), 0);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        uint8_t v = ((x + offset) % period + period) % period < 4 ? 200 : 40;
        if (x >= 40 && x < 46) v = 120;                              // stays on screen
        if (x + offset >= 100 && x + offset < 106) v = 120;          // moves with the world
        uint8_t* p = &img[static_cast<size_t>((y * w + x) * 4)];
        p[0] = p[1] = p[2] = v;
        p[3] = 255;
      }
    return img;
  };
  const auto a = band(0), b = band(period);  // the content moved left by one period
  ScrollShiftParams near;
  near.maxShiftPx = period * 1.5;  // the search window around one frame of motion, as the agent sets it
  ScrollShift plain(near);
  plain.update(a.data(), w, h, 0, h);
  plain.update(a.data(), w, h, 0, h);
  CHECK(plain.lastWasRepeat());
  const auto zero = plain.update(b.data(), w, h, 0, h);
  CHECK_FALSE(plain.lastWasRepeat());
  REQUIRE(zero.has_value());
  CHECK(zero->dxPx == doctest::Approx(0));  // aliased: the tie goes to the smallest shift
  ScrollShiftParams sp = near;
  sp.minShiftPx = period / 2.0;
  ScrollShift bounded(sp);
  bounded.update(a.data(), w, h, 0, h);
  const auto moved = bounded.update(b.data(), w, h, 0, h);
  REQUIRE(moved.has_value());
  CHECK(moved->dxPx == doctest::Approx(-period));
}
