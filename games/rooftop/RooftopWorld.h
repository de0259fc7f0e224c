// rooftop simulation: runner physics, the two-building leapfrog generator with specials, crates,
// bombs, collapses, camera. Pure, cheap-to-copy state (the oracle clones it to plan ahead).
// Units: world px of the logical 480x160 screen (world is 320 px tall, y grows downwards), seconds.
#pragma once

#include <array>
#include <cstdint>

#include "core/Rng.h"

namespace saccade::games::rooftop {

// [SECTION] Constants (all from shared/spec/rooftop.md)
inline constexpr double kDt = 1.0 / 60.0;          // s, fixed step
inline constexpr int kScreenW = 480;               // logical px
inline constexpr int kScreenH = 160;               // logical px
inline constexpr double kWorldH = 320.0;           // px
inline constexpr double kTile = 16.0;              // px
inline constexpr double kStartSpeed = 100.0;       // px/s
inline constexpr double kMaxSpeed = 800.0;         // px/s
inline constexpr double kGravity = 1200.0;         // px/s^2
inline constexpr double kMaxFallSpeed = 300.0;     // px/s (also the jump rise speed)
inline constexpr double kRunnerW = 12.0;           // px hitbox
inline constexpr double kRunnerH = 14.0;           // px hitbox
inline constexpr double kLedge = 8.0;              // px invisible solid beyond each roof's art
inline constexpr double kCrateSlowdown = 0.7;      // speed factor on a crate hit
inline constexpr double kDeathY = 340.0;           // px: below this the runner has fallen
inline constexpr double kBombW = 20.0;             // px hitbox
inline constexpr double kBombH = 48.0;             // px hitbox (24 px of it above the roof)
inline constexpr double kCraneBeamH = 32.0;        // px solid beam
inline constexpr int kCrateLooks = 7;

enum class BuildingKind : uint8_t { Roof, Hallway, Collapse, Bomb, Crane };
enum class DeathCause : uint8_t { None, Wall, Fall, Bomb };
enum class RunnerState : uint8_t { Running, Jumping, Falling, Stumbling, Dead };
enum class BombState : uint8_t { Waiting, Falling, Landed };

const char* toString(DeathCause c);    // "none", "wall", "fall", "bomb"
const char* toString(BuildingKind k);  // "roof", "hallway", ...

struct Box {
  double x = 0, y = 0, w = 0, h = 0;  // world px, (x, y) = top-left
  double right() const { return x + w; }
  double bottom() const { return y + h; }
};
bool overlaps(const Box& a, const Box& b);

// Crate size per look (px): the hitbox equals the drawn art's outline.
Box crateSize(int look);

struct Crate {
  Box box;              // world px; after a hit it flies off (visual only)
  int look = 0;         // 0..kCrateLooks-1
  bool hit = false;
  double vx = 0, vy = 0, angle = 0, spin = 0;  // flight after a hit (px/s, rad, rad/s)
};

struct Building {
  BuildingKind kind = BuildingKind::Roof;
  int index = 0;            // 0 = launch hallway, 1 = first drop, ...
  double x = 0;             // px, left edge of the art
  double y = 0;             // px, current roof (floor for hallways) top
  double baseY = 0;         // px, roof top when generated (collapses sink below it)
  double w = 0;             // px, art width (solid is w + kLedge)
  int hallTiles = 0;        // hallways: floor-to-ceiling height in tiles
  int gapTiles = 0;         // gap before this building
  bool sinking = false;     // collapse started
  double sinkV = 0;         // px/s
  BombState bombState = BombState::Waiting;
  double bombY = -64;       // px, top of the bomb hitbox
  double bombWobble = 0;    // s since landing (visual)
  std::array<Crate, 3> crates{};
  int crateCount = 0;
  uint64_t cosmeticSeed = 0;  // seeds the art/clutter/birds of this building (never physics)

  double right() const { return x + w; }
  double heightPx() const { return kWorldH - y; }
  // Solid blocks: [0] floor/roof/beam, [1] hallway ceiling (if any). Returns the count.
  int solids(std::array<Box, 2>& out) const;
  Box bombBox() const { return Box{x + w / 2 - kBombW / 2, bombY, kBombW, kBombH}; }
};

struct Runner {
  double x = 0, y = 66;       // px, top-left of the 12x14 hitbox
  double vx = kStartSpeed, vy = 0;
  bool onGround = true;
  bool armed = true;          // the button was released since the last jump
  double jumpTime = -1;       // s held in the current rise; < 0 when not rising
  double terminalTime = 0;    // s spent falling at terminal speed
  double stumbleTime = 0;     // s of stumble animation left
  int groundBuilding = -1;    // slot (0/1) of the building stood on, -1 in the air
  double runPhase = 0;        // run-cycle phase in frames (0..16), grows with speed
  bool dead = false;
  DeathCause cause = DeathCause::None;
  double deadTime = 0;        // s since death
  Box box() const { return Box{x, y, kRunnerW, kRunnerH}; }
  RunnerState state() const;
};

// Things that happened during one step; the cosmetic layer (RooftopFx) turns them into effects.
struct StepEvents {
  bool jumped = false;
  bool landedHard = false;
  bool crateHit = false;
  int crateSlot = -1, crateIndex = -1;
  bool bombLanded = false;
  int bombSlot = -1;
  bool collapseStarted = false;
  bool died = false;
  bool newBuilding = false;
};

class RooftopWorld {
 public:
  explicit RooftopWorld(uint64_t seed = 1) { reset(seed); }
  void reset(uint64_t seed);
  // One 1/60 s tick with the jump button held (true) or not.
  StepEvents step(bool jumpHeld);

  const Runner& runner() const { return m_runner; }
  // The two live buildings; older() is the one the runner is leaving.
  const std::array<Building, 2>& buildings() const { return m_buildings; }
  int olderSlot() const { return m_buildings[0].index < m_buildings[1].index ? 0 : 1; }
  double cameraX() const { return m_camX; }  // px, world x of the screen's left edge (no shake)
  double cameraY() const { return m_camY; }  // px, world y of the screen's top edge (no shake)
  int64_t frame() const { return m_frame; }
  double time() const { return static_cast<double>(m_frame) * kDt; }
  int distanceM() const { return static_cast<int>(m_runner.x / 10.0); }
  bool dead() const { return m_runner.dead; }
  uint64_t seed() const { return m_seed; }
  int buildingsGenerated() const { return m_nextIndex; }
  // Jump hold limit at the current speed (s).
  double jumpLimit() const;

  // Generator access for tests: replaces the older building by a new one generated at speed vx.
  const Building& generateNext(double vx);
  // Test arena: one endless plain roof at y = 240 (no crates), the runner standing on it at x = 0
  // with speed vx. For physics tests only; never produced by reset().
  static RooftopWorld flatArena(double vx);

 private:
  Building makeBuilding(const Building& prev, int index, double vx);
  void updateBuildings(StepEvents& ev);
  void updateCamera(bool snap);

  uint64_t m_seed = 1;
  core::Rng m_gen;      // level generation (physics-relevant)
  core::Rng m_fx;       // crate flight (visual only, never read by physics)
  uint64_t m_cosmeticRoot = 0;
  Runner m_runner;
  std::array<Building, 2> m_buildings{};
  int m_nextIndex = 2;
  int m_nextSpecialIndex = 3;
  BuildingKind m_nextSpecialKind = BuildingKind::Collapse;
  double m_camX = 0, m_camY = 0;
  int64_t m_frame = 0;
};

}  // namespace saccade::games::rooftop
