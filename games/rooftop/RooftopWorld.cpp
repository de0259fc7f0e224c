// rooftop simulation: see RooftopWorld.h. Every rule and number follows shared/spec/rooftop.md,
// including its "Choices fixed where the sources are silent" section.
#include "rooftop/RooftopWorld.h"

#include <algorithm>
#include <cmath>

namespace saccade::games::rooftop {

namespace {
constexpr double kEps = 1e-6;
constexpr uint64_t kGenStream = 1;     // level generation
constexpr uint64_t kFxStream = 2;      // crate flight
constexpr uint64_t kCosmeticStream = 3;  // per-building art seeds
constexpr double kCamLerp = 15.0;      // 1/s

double accelerationAt(double vx) {
  if (vx < 250) return 30;
  if (vx < 400) return 20;
  if (vx < 600) return 10;
  return 4;
}
int hallTilesAt(double vx) {
  if (vx > 640) return 6;
  if (vx > 480) return 5;
  if (vx > 320) return 4;
  return 3;
}
}  // namespace

const char* toString(DeathCause c) {
  switch (c) {
    case DeathCause::None: return "none";
    case DeathCause::Wall: return "wall";
    case DeathCause::Fall: return "fall";
    case DeathCause::Bomb: return "bomb";
  }
  return "none";
}
const char* toString(BuildingKind k) {
  switch (k) {
    case BuildingKind::Roof: return "roof";
    case BuildingKind::Hallway: return "hallway";
    case BuildingKind::Collapse: return "collapse";
    case BuildingKind::Bomb: return "bomb";
    case BuildingKind::Crane: return "crane";
  }
  return "roof";
}

bool overlaps(const Box& a, const Box& b) {
  return a.x < b.right() - kEps && a.right() > b.x + kEps && a.y < b.bottom() - kEps &&
         a.bottom() > b.y + kEps;
}

Box crateSize(int look) {
  static constexpr double kSizes[kCrateLooks][2] = {
      {16, 16}, {20, 12}, {12, 18}, {24, 10}, {14, 14}, {18, 14}, {22, 16}};
  const int i = std::clamp(look, 0, kCrateLooks - 1);
  return Box{0, 0, kSizes[i][0], kSizes[i][1]};
}

int Building::solids(std::array<Box, 2>& out) const {
  if (kind == BuildingKind::Crane) {
    out[0] = Box{x, y, w + kLedge, kCraneBeamH};
    return 1;
  }
  out[0] = Box{x, y, w + kLedge, kWorldH + 200.0 - y};  // down past the bottom of the world
  if (kind != BuildingKind::Hallway) return 1;
  const double ceilBottom = y - hallTiles * kTile;
  out[1] = Box{x, -128.0, w, ceilBottom + 128.0};  // the ceiling has no ledge
  return 2;
}

RunnerState Runner::state() const {
  if (dead) return RunnerState::Dead;
  if (stumbleTime > 0) return RunnerState::Stumbling;
  if (onGround) return RunnerState::Running;
  return vy < 0 ? RunnerState::Jumping : RunnerState::Falling;
}

double RooftopWorld::jumpLimit() const { return std::min(0.35, m_runner.vx / (2.5 * kMaxSpeed)); }

void RooftopWorld::reset(uint64_t seed) {
  m_seed = seed;
  const core::Rng root(seed);
  m_gen = root.fork(kGenStream);
  m_fx = root.fork(kFxStream);
  m_cosmeticRoot = root.fork(kCosmeticStream).next();
  m_runner = Runner{};
  m_frame = 0;

  Building& launch = m_buildings[0];
  launch = Building{};
  launch.kind = BuildingKind::Hallway;
  launch.index = 0;
  launch.x = -64;
  launch.y = launch.baseY = 80;
  launch.w = 960;
  launch.hallTiles = 3;
  launch.cosmeticSeed = core::Rng(m_cosmeticRoot).fork(0).next();
  for (int i = 0; i < 2; ++i) {
    Crate& c = launch.crates[static_cast<size_t>(i)];
    c = Crate{};
    c.look = i;
    const Box s = crateSize(c.look);
    c.box = Box{i == 0 ? 512.0 : 768.0, launch.y - s.h, s.w, s.h};
  }
  launch.crateCount = 2;

  Building& first = m_buildings[1];
  first = Building{};
  first.kind = BuildingKind::Roof;
  first.index = 1;
  first.gapTiles = 8;
  first.x = launch.right() + 8 * kTile;
  first.y = first.baseY = 240;
  first.w = 672;
  first.cosmeticSeed = core::Rng(m_cosmeticRoot).fork(1).next();

  m_nextIndex = 2;
  m_nextSpecialIndex = static_cast<int>(m_gen.uniformInt(3, 6));
  m_nextSpecialKind = BuildingKind::Collapse;
  m_runner.groundBuilding = 0;
  updateCamera(true);
}

Building RooftopWorld::makeBuilding(const Building& prev, int index, double vx) {
  Building b;
  b.index = index;
  b.cosmeticSeed = core::Rng(m_cosmeticRoot).fork(static_cast<uint64_t>(index)).next();
  const double jumpLimitNow = std::min(0.35, vx / (2.5 * kMaxSpeed));
  const int hallTiles = hallTilesAt(vx);
  BuildingKind kind = index == m_nextSpecialIndex ? m_nextSpecialKind : BuildingKind::Roof;

  // Gap (tiles).
  const double f = m_gen.uniform();
  const int maxGap = static_cast<int>(vx * 0.75 / 16.0 * 0.75);
  const int minGap = static_cast<int>(0.4 * maxGap);
  int gap = static_cast<int>(minGap + f * (maxGap - minGap));
  if (kind == BuildingKind::Hallway) gap = std::min(gap, 12);

  // Width (tiles).
  int minW = 32 - gap;
  if (minW < 12) minW = vx < 0.8 * kMaxSpeed ? 12 : std::max(minW, 6);
  const int widthTiles = static_cast<int>(std::floor(minW + m_gen.uniform() * 2 * minW));

  // Height change (tiles, positive = lower). A collapse counts as already lowered.
  double prevY = prev.baseY;
  if (prev.kind == BuildingKind::Collapse) {
    const int wTiles = static_cast<int>(prev.w / kTile);
    const int hTiles = static_cast<int>((kWorldH - prev.baseY) / kTile);
    prevY += std::min(wTiles / 2, hTiles - 1) * kTile;
  }
  const double prevHeight = kWorldH - prevY;
  double maxRise = prevY / kTile - 2 - hallTiles;
  maxRise = std::min(maxRise, 6.0 * jumpLimitNow / 0.35);
  if (maxRise > 0) maxRise = std::ceil(maxRise * (1.0 - f));
  const double maxDrop = std::min(static_cast<double>(static_cast<int>(prevHeight / kTile) - 1), 10.0);
  int drop = static_cast<int>(m_gen.uniform() * maxDrop - maxRise);
  if (kind == BuildingKind::Hallway && gap > 10) drop = 0;
  if (drop == 0) drop = -1;
  if (kind == BuildingKind::Hallway) drop = std::min(drop, std::min(gap, 8));

  b.gapTiles = gap;
  b.x = prev.right() + gap * kTile;
  b.w = widthTiles * kTile;
  b.y = b.baseY = prevY + drop * kTile;
  b.hallTiles = hallTiles;

  // Specials: a failed rule gives a plain roof and hands the drawn type to the next building.
  if (index == m_nextSpecialIndex) {
    bool fits = true;
    const double h = b.heightPx();
    switch (kind) {
      case BuildingKind::Collapse: fits = b.w / h <= vx / 75.0; break;
      case BuildingKind::Bomb: fits = b.w >= vx; break;
      case BuildingKind::Crane: fits = h >= 32 && b.w >= 400; break;
      default: break;
    }
    if (fits) {
      m_nextSpecialIndex = index + static_cast<int>(m_gen.uniformInt(3, 8));
      static constexpr BuildingKind kKinds[4] = {BuildingKind::Hallway, BuildingKind::Collapse,
                                                 BuildingKind::Bomb, BuildingKind::Crane};
      m_nextSpecialKind = kKinds[m_gen.uniformInt(0, 3)];
    } else {
      kind = BuildingKind::Roof;
      m_nextSpecialIndex = index + 1;
    }
  }
  b.kind = kind;

  // Crates: plain roofs three tries at 15%, hallways three at 65%; none on the other specials.
  const double p = kind == BuildingKind::Roof ? 0.15 : kind == BuildingKind::Hallway ? 0.65 : 0.0;
  if (p > 0) {
    for (int t = 0; t < 3; ++t) {
      if (!m_gen.chance(p)) continue;
      Crate& c = b.crates[static_cast<size_t>(b.crateCount++)];
      c = Crate{};
      c.look = static_cast<int>(m_gen.uniformInt(0, kCrateLooks - 1));
      const Box s = crateSize(c.look);
      c.box = Box{b.x + b.w / 8 + m_gen.uniform() * b.w / 2, b.y - s.h, s.w, s.h};
    }
  }
  if (kind == BuildingKind::Bomb) b.bombY = -64;
  return b;
}

const Building& RooftopWorld::generateNext(double vx) {
  const int older = olderSlot();
  const Building& newer = m_buildings[static_cast<size_t>(1 - older)];
  Building next = makeBuilding(newer, m_nextIndex++, vx);
  if (m_runner.groundBuilding == older) m_runner.groundBuilding = -1;
  m_buildings[static_cast<size_t>(older)] = next;
  return m_buildings[static_cast<size_t>(older)];
}

RooftopWorld RooftopWorld::flatArena(double vx) {
  RooftopWorld w(1);
  for (int s = 0; s < 2; ++s) {
    Building& b = w.m_buildings[static_cast<size_t>(s)];
    b = Building{};
    b.index = s;
    b.x = s == 0 ? -1000.0 : 1.0e8;
    b.w = 1.0e8 - 2000.0;
    b.y = b.baseY = 240;
  }
  w.m_runner = Runner{};
  w.m_runner.y = 240 - kRunnerH;
  w.m_runner.vx = vx;
  w.m_runner.groundBuilding = 0;
  w.updateCamera(true);
  return w;
}

void RooftopWorld::updateBuildings(StepEvents& ev) {
  for (int s = 0; s < 2; ++s) {
    Building& b = m_buildings[static_cast<size_t>(s)];
    if (b.kind == BuildingKind::Collapse) {
      if (!b.sinking && m_runner.x >= b.x && !m_runner.dead) {
        b.sinking = true;
        b.sinkV = 60;
        ev.collapseStarted = true;
      }
      if (b.sinking) {
        const double v0 = b.sinkV;
        b.sinkV = std::min(300.0, b.sinkV + 40.0 * kDt);
        const double dy = 0.5 * (v0 + b.sinkV) * kDt;
        b.y += dy;
        // A runner standing on it sinks with it and keeps floor contact.
        if (m_runner.onGround && m_runner.groundBuilding == s) m_runner.y += dy;
      }
    } else if (b.kind == BuildingKind::Bomb) {
      if (b.bombState == BombState::Waiting && m_runner.x >= b.x + b.w / 2 - 480.0)
        b.bombState = BombState::Falling;
      if (b.bombState == BombState::Falling) {
        b.bombY += 800.0 * kDt;
        if (b.bombY + kBombH >= b.y + kBombH / 2) {
          b.bombY = b.y - kBombH / 2;
          b.bombState = BombState::Landed;
          ev.bombLanded = true;
          ev.bombSlot = s;
        }
      } else if (b.bombState == BombState::Landed) {
        b.bombWobble += kDt;
      }
    }
    // Crates that were hit fly off (visual only).
    for (int i = 0; i < b.crateCount; ++i) {
      Crate& c = b.crates[static_cast<size_t>(i)];
      if (!c.hit) continue;
      c.vy += 320.0 * kDt;
      c.box.x += c.vx * kDt;
      c.box.y += c.vy * kDt;
      c.angle += c.spin * kDt;
    }
  }
}

void RooftopWorld::updateCamera(bool snap) {
  const Runner& r = m_runner;
  const double focusX = r.x + 0.5 * kScreenW;
  const double focusY = r.y + 0.18 * kScreenH + (r.onGround ? 0.0 : 20.0);
  const double targetX = focusX - 0.5 * kScreenW;
  double targetY = focusY - 0.5 * kScreenH;
  if (snap) {
    m_camX = targetX;
    m_camY = targetY;
  } else {
    const double k = kCamLerp * kDt;
    m_camX += (targetX - m_camX) * k;
    m_camY += (targetY - m_camY) * k;
  }
  m_camY = std::clamp(m_camY, 0.0, kWorldH - kScreenH);
}

StepEvents RooftopWorld::step(bool jumpHeld) {
  StepEvents ev;
  ++m_frame;
  Runner& r = m_runner;
  updateBuildings(ev);

  if (r.dead) {
    // After death the body just falls (for the picture); nothing else is simulated.
    r.deadTime += kDt;
    if (r.y < kWorldH + 100) {
      r.vy = std::min(kMaxFallSpeed, r.vy + kGravity * kDt);
      r.y += r.vy * kDt;
      std::array<Box, 2> blocks;
      for (const Building& b : m_buildings) {
        const int n = b.solids(blocks);
        for (int i = 0; i < n; ++i)
          if (overlaps(r.box(), blocks[static_cast<size_t>(i)]) && r.vy > 0 &&
              r.y + kRunnerH - r.vy * kDt <= blocks[static_cast<size_t>(i)].y + kEps) {
            r.y = blocks[static_cast<size_t>(i)].y - kRunnerH;
            r.vy = 0;
          }
      }
    }
    return ev;
  }

  // Jump: only from the ground, only after a release since the last jump.
  if (jumpHeld && r.onGround && r.armed && r.jumpTime < 0) {
    r.jumpTime = 0;
    r.armed = false;
    ev.jumped = true;
  }
  if (!jumpHeld) r.armed = true;
  if (r.jumpTime >= 0) {
    if (jumpHeld && r.jumpTime < jumpLimit()) {
      r.vy = -(r.jumpTime < 0.08 ? 0.65 * kMaxFallSpeed : kMaxFallSpeed);
      r.jumpTime += kDt;
    } else {
      r.jumpTime = -1;  // the rise is over for good
    }
  }

  // Integrate: half the velocity change before the position step, half after.
  const double ax = accelerationAt(r.vx);
  r.vx = std::min(kMaxSpeed, r.vx + 0.5 * ax * kDt);
  const double newX = r.x + r.vx * kDt;
  r.vx = std::min(kMaxSpeed, r.vx + 0.5 * ax * kDt);
  r.vy = std::clamp(r.vy + 0.5 * kGravity * kDt, -kMaxFallSpeed, kMaxFallSpeed);
  double newY = r.y + r.vy * kDt;
  r.vy = std::clamp(r.vy + 0.5 * kGravity * kDt, -kMaxFallSpeed, kMaxFallSpeed);

  // Collisions: horizontal at the previous y first, then vertical.
  std::array<Box, 2> blocks;
  const double prevX = r.x, prevY = r.y;
  const Box hBox{newX, prevY, kRunnerW, kRunnerH};
  double x = newX;
  for (const Building& b : m_buildings) {
    const int n = b.solids(blocks);
    for (int i = 0; i < n; ++i) {
      const Box& blk = blocks[static_cast<size_t>(i)];
      if (overlaps(hBox, blk) && prevX + kRunnerW <= blk.x + kEps) {
        x = std::min(x, blk.x - kRunnerW);
        r.vx = 0;
        r.dead = true;
        r.cause = DeathCause::Wall;
      }
    }
  }
  r.x = x;
  const bool wasOnGround = r.onGround;
  r.onGround = false;
  r.groundBuilding = -1;
  const Box vBox{r.x, newY, kRunnerW, kRunnerH};
  for (int s = 0; s < 2; ++s) {
    const int n = m_buildings[static_cast<size_t>(s)].solids(blocks);
    for (int i = 0; i < n; ++i) {
      const Box& blk = blocks[static_cast<size_t>(i)];
      if (!overlaps(vBox, blk)) continue;
      if (prevY + kRunnerH <= blk.y + 0.5) {  // from above (0.5 px slack for a sinking roof)
        newY = blk.y - kRunnerH;
        r.vy = 0;
        r.onGround = true;
        r.groundBuilding = s;
      } else if (prevY >= blk.bottom() - kEps) {  // head bump under a ceiling
        newY = blk.bottom();
        r.vy = std::max(r.vy, 0.0);
        r.jumpTime = -1;
      }
    }
  }
  r.y = newY;
  if (r.onGround && !wasOnGround) {
    if (r.terminalTime > 0.235) {
      r.stumbleTime = std::max(r.stumbleTime, 0.4);
      ev.landedHard = true;
    }
  }
  if (!r.onGround && r.vy >= kMaxFallSpeed - kEps) r.terminalTime += kDt;
  else if (r.onGround) r.terminalTime = 0;
  r.stumbleTime = std::max(0.0, r.stumbleTime - kDt);
  r.runPhase = std::fmod(r.runPhase + kDt * (10.0 + r.vx / 25.0), 16.0);

  // Crates (one hit each) and landed bombs.
  for (int s = 0; s < 2 && !r.dead; ++s) {
    Building& b = m_buildings[static_cast<size_t>(s)];
    for (int i = 0; i < b.crateCount; ++i) {
      Crate& c = b.crates[static_cast<size_t>(i)];
      if (c.hit || !overlaps(r.box(), c.box)) continue;
      c.hit = true;
      r.vx *= kCrateSlowdown;
      r.stumbleTime = std::max(r.stumbleTime, 0.3);
      c.vx = r.vx + (m_fx.chance(0.5) ? 50.0 : -50.0);
      c.vy = -120;
      c.spin = m_fx.uniform(-8.0, 8.0);
      ev.crateHit = true;
      ev.crateSlot = s;
      ev.crateIndex = i;
    }
    if (b.kind == BuildingKind::Bomb && b.bombState == BombState::Landed &&
        overlaps(r.box(), b.bombBox())) {
      r.dead = true;
      r.cause = DeathCause::Bomb;
      r.vx = 0;
    }
  }
  if (!r.dead && r.y > kDeathY) {
    r.dead = true;
    r.cause = DeathCause::Fall;
  }
  if (r.dead) {
    ev.died = true;
    r.onGround = false;
  }

  updateCamera(false);
  // A new building appears when the camera's left edge passes the end of the older one's art.
  const int older = olderSlot();
  if (m_camX > m_buildings[static_cast<size_t>(older)].right()) {
    generateNext(r.vx);
    ev.newBuilding = true;
  }
  return ev;
}

}  // namespace saccade::games::rooftop
