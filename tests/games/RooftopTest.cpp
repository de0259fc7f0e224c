// Tests of the reference game rooftop: physics from the spec within 5%, generator invariants,
// special buildings, determinism of frame hashes, each death cause reachable by scripted keys,
// the oracle past a former crate trap.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <string>
#include <set>
#include <utility>
#include <vector>

#include "rooftop/RooftopBaselines.h"
#include "rooftop/RooftopGame.h"
#include "rooftop/RooftopWorld.h"

using namespace saccade::games;
using namespace saccade::games::rooftop;

namespace saccade::games::rooftop {  // printable in doctest messages
std::ostream& operator<<(std::ostream& os, BuildingKind k) { return os << toString(k); }
std::ostream& operator<<(std::ostream& os, DeathCause c) { return os << toString(c); }
}  // namespace saccade::games::rooftop

namespace {

// Apex (px above the roof) of a jump from the arena with the button held for `holdFrames`.
double jumpApex(double vx, int holdFrames) {
  RooftopWorld w = RooftopWorld::flatArena(vx);
  const double start = w.runner().y;
  double minY = start;
  for (int i = 0; i < 200; ++i) {
    w.step(i < holdFrames);
    minY = std::min(minY, w.runner().y);
  }
  return start - minY;
}

// The time (s) at which a runner that never jumps reaches speed v on the arena.
double timeToSpeed(double v) {
  RooftopWorld w = RooftopWorld::flatArena(kStartSpeed);
  for (int i = 0; i < 60 * 120; ++i) {
    if (w.runner().vx >= v) return w.time();
    w.step(false);
  }
  return 1e9;
}

// Plays `keys` from reset(seed), then no presses, until death; returns the cause.
DeathCause playScript(uint64_t seed, const std::vector<bool>& keys) {
  RooftopWorld w(seed);
  for (size_t i = 0; i < keys.size() + 6000 && !w.dead(); ++i) w.step(i < keys.size() && keys[i]);
  return w.runner().cause;
}

// Finds a key script reaching `cause`: the oracle's keys up to some landing, then no presses.
std::vector<bool> scriptFor(DeathCause cause, uint64_t seed) {
  RooftopWorld w(seed);
  OraclePolicy oracle;
  oracle.reset(seed);
  std::vector<bool> keys;
  bool wasGround = true;
  while (!w.dead() && keys.size() < 60 * 600) {
    if (w.runner().onGround && !wasGround) {
      RooftopWorld probe = w;
      for (int i = 0; i < 6000 && !probe.dead(); ++i) probe.step(false);
      if (probe.runner().cause == cause) return keys;
    }
    wasGround = w.runner().onGround;
    const bool j = oracle.act(w).jump;
    keys.push_back(j);
    w.step(j);
  }
  return {};
}

}  // namespace

TEST_CASE("physics: tap apex ~16 px, full hold at 800 px/s ~127 px") {
  CHECK(jumpApex(800, 1) == doctest::Approx(16).epsilon(0.05));
  CHECK(jumpApex(800, 60) == doctest::Approx(127).epsilon(0.05));
}

TEST_CASE("physics: speed 250 px/s at ~5 s, 400 at ~12.5 s, 600 at ~32.5 s") {
  CHECK(timeToSpeed(250) == doctest::Approx(5.0).epsilon(0.05));
  CHECK(timeToSpeed(400) == doctest::Approx(12.5).epsilon(0.05));
  CHECK(timeToSpeed(600) == doctest::Approx(32.5).epsilon(0.05));
}

TEST_CASE("physics: the jump rises only from the ground and only after a release") {
  RooftopWorld w = RooftopWorld::flatArena(400);
  int jumps = 0;
  for (int i = 0; i < 240; ++i) jumps += w.step(true).jumped ? 1 : 0;  // held the whole time
  CHECK(jumps == 1);
}

TEST_CASE("generator: gaps, widths and height changes within the formula ranges") {
  for (double vx : {150.0, 300.0, 450.0, 600.0, 700.0, 800.0}) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      RooftopWorld w(seed);
      for (int n = 0; n < 200; ++n) {
        const Building prev = w.buildings()[static_cast<size_t>(1 - w.olderSlot())];
        const Building& b = w.generateNext(vx);
        CAPTURE(vx); CAPTURE(seed); CAPTURE(n); CAPTURE(toString(b.kind));
        const int maxGap = static_cast<int>(vx * 0.75 / 16.0 * 0.75);
        const int minGap = static_cast<int>(0.4 * maxGap);
        CHECK(b.gapTiles >= minGap);
        CHECK(b.gapTiles <= (b.kind == BuildingKind::Hallway ? std::min(12, maxGap) : maxGap));
        CHECK(b.x == doctest::Approx(prev.right() + b.gapTiles * kTile));
        int minW = 32 - b.gapTiles;
        if (minW < 12) minW = vx < 640 ? 12 : std::max(minW, 6);
        const double wTiles = b.w / kTile;
        CHECK(wTiles >= minW);
        CHECK(wTiles < 3 * minW);
        double prevY = prev.baseY;
        if (prev.kind == BuildingKind::Collapse)
          prevY += std::min(static_cast<int>(prev.w / kTile) / 2, static_cast<int>((kWorldH - prev.baseY) / kTile) - 1) * kTile;
        const double drop = (b.baseY - prevY) / kTile;
        CHECK(drop != 0);
        CHECK(drop <= std::min(static_cast<int>((kWorldH - prevY) / kTile) - 1, 10));
        CHECK(-drop <= std::ceil(6.0 * std::min(0.35, vx / 2000.0) / 0.35));
        if (b.kind == BuildingKind::Hallway) CHECK(drop <= std::min(b.gapTiles, 8));
        CHECK(b.baseY > 0);
        CHECK(b.baseY < kWorldH);
        if (b.kind == BuildingKind::Bomb) CHECK(b.w >= vx);
        if (b.kind == BuildingKind::Crane) CHECK((b.w >= 400 && b.heightPx() >= 32));
        if (b.kind == BuildingKind::Collapse) CHECK(b.w / b.heightPx() <= vx / 75.0);
      }
    }
  }
}

TEST_CASE("generator: each special type appears within 200 buildings") {
  for (double vx : {400.0, 500.0, 600.0, 700.0}) {
    for (uint64_t seed = 1; seed <= 5; ++seed) {
      RooftopWorld w(seed);
      std::set<BuildingKind> seen;
      for (int n = 0; n < 200; ++n) seen.insert(w.generateNext(vx).kind);
      CAPTURE(vx); CAPTURE(seed);
      CHECK(seen.count(BuildingKind::Hallway) == 1);
      CHECK(seen.count(BuildingKind::Collapse) == 1);
      CHECK(seen.count(BuildingKind::Bomb) == 1);
      CHECK(seen.count(BuildingKind::Crane) == 1);
    }
  }
}

TEST_CASE("generator: the first special (index 3..6) is a collapse, and the launch is as specified") {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    RooftopWorld w(seed);
    const Building& launch = w.buildings()[0];
    CHECK(std::string(toString(launch.kind)) == toString(BuildingKind::Hallway));
    CHECK(launch.x == -64);
    CHECK(launch.y == 80);
    CHECK(launch.crateCount == 2);
    CHECK(w.buildings()[1].x == 1024);
    CHECK(w.buildings()[1].y == 240);
    // The first special is drawn at index 3..6 and is a COLLAPSE; when its rule (width/height <=
    // vx/75) fails the building is a plain roof and the next one retries (spec), so a plain roof at
    // index 7 or later before the first special must have failed that rule.
    constexpr double kVx = 400;
    int firstSpecial = -1;
    for (int n = 2; n < 40 && firstSpecial < 0; ++n) {
      const Building& b = w.generateNext(kVx);
      if (b.kind != BuildingKind::Roof) {
        firstSpecial = b.index;
        CHECK(std::string(toString(b.kind)) == toString(BuildingKind::Collapse));
      } else if (b.index >= 7) {
        CHECK(b.w / b.heightPx() > kVx / 75.0);
      }
    }
    CHECK(firstSpecial >= 3);
  }
}

TEST_CASE("determinism: a fixed seed and key script give the same frame hashes") {
  auto hashes = [](const RenderOptions& o) {
    RooftopGame game(o);
    game.reset(42);
    std::vector<uint8_t> rgba(kFrameBytes);
    std::vector<uint64_t> out;
    for (int i = 0; i < 900; ++i) {
      game.step(GameKeys{(i % 70) < 12, false});
      if (i % 30 == 0) { game.render(rgba); out.push_back(frameHash(rgba)); }
    }
    out.push_back(static_cast<uint64_t>(game.world().runner().x * 1000));
    return out;
  };
  const auto a = hashes(RenderOptions{});
  CHECK(a == hashes(RenderOptions{}));
  // Switching the distractors off changes the pixels but never the level or the physics.
  const auto b = hashes(RenderOptions::none());
  CHECK(a.back() == b.back());
  CHECK(a[10] != b[10]);
}

TEST_CASE("death: wall, fall and bomb are each reachable by a scripted key sequence") {
  CHECK(std::string(toString(playScript(1, {}))) == toString(DeathCause::Wall));  // never jumping ends at building 1's wall
  for (DeathCause cause : {DeathCause::Fall, DeathCause::Bomb}) {
    std::vector<bool> keys;
    for (uint64_t seed = 1; seed <= 5 && keys.empty(); ++seed) {
      keys = scriptFor(cause, seed);
      if (!keys.empty()) CHECK(std::string(toString(playScript(seed, keys))) == toString(cause));
    }
    CAPTURE(toString(cause));
    CHECK(!keys.empty());
  }
}

TEST_CASE("truth: runner box, edges and objects are in logical screen coordinates") {
  RooftopGame game(RenderOptions::none());
  game.reset(3);
  for (int i = 0; i < 100; ++i) game.step(GameKeys{});
  const RooftopTruth t = game.truth();
  const Runner& r = game.world().runner();
  CHECK(t.runner.x == doctest::Approx(r.x - std::floor(game.world().cameraX())));
  CHECK(t.runner.w == doctest::Approx(kRunnerW));
  CHECK(t.edges.size() == 2);
  CHECK(t.objects.size() >= 2);  // the two launch crates
  CHECK(t.speed == doctest::Approx(r.vx));
  CHECK(std::string(toString(t.cause)) == toString(DeathCause::None));
}

TEST_CASE("game over: the band shows after death and a jump press restarts with the next seed") {
  RooftopGame game;
  game.reset(1);
  int guard = 0;
  while (!game.gameOverShown() && guard++ < 60 * 60) game.step(GameKeys{});
  REQUIRE(game.gameOverShown());
  game.step(GameKeys{true, false});  // too early: ignored
  CHECK(game.seed() == 1);
  for (int i = 0; i < 30; ++i) game.step(GameKeys{});
  game.step(GameKeys{true, false});
  CHECK(game.seed() == 2);
  CHECK(!game.isOver());
}

TEST_CASE("oracle: passes seed 19's crate trap (the former search died there at 4,763 m), deterministically") {
  auto play = [] {
    RooftopWorld w(19);
    OraclePolicy oracle;
    oracle.reset(19);
    while (!w.dead() && w.distanceM() < 5500) w.step(oracle.act(w).jump);
    return std::pair<int, int64_t>{w.distanceM(), w.frame()};
  };
  const auto a = play();
  CHECK(a.first >= 5500);
  CHECK(a == play());
}
