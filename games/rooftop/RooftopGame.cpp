// rooftop headless facade: see RooftopGame.h.
#include "rooftop/RooftopGame.h"

#include <cmath>

namespace saccade::games::rooftop {

namespace {
constexpr double kGameOverDelay = 0.6;   // s after death before the band shows (the body falls)
constexpr double kRestartDelay = 0.35;   // s the band shows before the jump key restarts
}

void RooftopGame::reset(uint64_t seed) {
  m_seed = seed;
  m_world.reset(seed);
  m_fx.reset(seed, m_world);
  m_events = StepEvents{};
  m_paused = false;
}

bool RooftopGame::gameOverShown() const {
  const Runner& r = m_world.runner();
  return r.dead && (r.deadTime >= kGameOverDelay || r.cause == DeathCause::Fall);
}

void RooftopGame::step(const GameKeys& keys) {
  const bool pausePressed = keys.pause && !m_prevPause;
  const bool jumpPressed = keys.jump && !m_prevJump;
  m_prevPause = keys.pause;
  m_prevJump = keys.jump;
  if (pausePressed && !m_world.dead()) m_paused = !m_paused;
  if (m_paused) return;
  if (gameOverShown()) {
    const Runner& r = m_world.runner();
    const double shownFor = r.cause == DeathCause::Fall ? r.deadTime : r.deadTime - kGameOverDelay;
    if (jumpPressed && shownFor >= kRestartDelay) {
      reset(m_seed + 1);
      return;
    }
  }
  m_events = m_world.step(keys.jump);
  m_fx.step(m_world, m_events);
}

void RooftopGame::render(std::span<uint8_t> rgba) {
  m_renderer.render(m_world, m_fx, m_options, Overlay{gameOverShown(), m_paused}, rgba);
}

RooftopTruth RooftopGame::truth() const {
  RooftopTruth t;
  const double ox = std::floor(m_world.cameraX());
  const double oy = std::floor(m_world.cameraY() + (m_options.shake ? m_fx.shakeOffset() : 0.0));
  auto toScreen = [&](const Box& b) {
    return TruthBox{static_cast<float>(b.x - ox), static_cast<float>(b.y - oy), static_cast<float>(b.w),
                    static_cast<float>(b.h)};
  };
  const Runner& r = m_world.runner();
  t.frame = m_world.frame();
  t.runner = toScreen(r.box());
  t.runnerSprite = TruthBox{t.runner.x - 6, t.runner.y - 10, 24, 24};  // as RooftopRenderer draws it
  t.state = r.state();
  t.cameraX = static_cast<float>(ox);
  t.cameraY = static_cast<float>(oy);
  t.speed = static_cast<float>(r.vx);
  t.distanceM = m_world.distanceM();
  t.cause = r.cause;
  t.gameOver = gameOverShown();
  t.paused = m_paused;
  const int older = m_world.olderSlot();
  for (int k = 0; k < 2; ++k) {
    const Building& b = m_world.buildings()[static_cast<size_t>(k == 0 ? older : 1 - older)];
    std::array<Box, 2> solids;
    b.solids(solids);
    t.edges.push_back(TruthEdge{static_cast<float>(solids[0].x - ox), static_cast<float>(solids[0].right() - ox),
                                static_cast<float>(solids[0].y - oy), b.kind});
    for (int i = 0; i < b.crateCount; ++i) {
      const Crate& c = b.crates[static_cast<size_t>(i)];
      t.objects.push_back(TruthObject{ObjectClass::Crate, c.look, c.hit, toScreen(c.box)});
    }
    if (b.kind == BuildingKind::Bomb && b.bombState != BombState::Waiting)
      t.objects.push_back(TruthObject{ObjectClass::Bomb, 0, b.bombState == BombState::Landed, toScreen(b.bombBox())});
  }
  return t;
}

}  // namespace saccade::games::rooftop
