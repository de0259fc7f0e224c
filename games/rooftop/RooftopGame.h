// rooftop headless facade (the Game interface): reset(seed), step(keys), render into a caller-owned
// 960x320 RGBA8 buffer, and the per-frame ground truth. Only the evaluator and training-data tools
// may read truth(); the agent sees pixels only.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "Game.h"
#include "rooftop/RooftopFx.h"
#include "rooftop/RooftopRenderer.h"
#include "rooftop/RooftopWorld.h"

namespace saccade::games::rooftop {

enum class ObjectClass : uint8_t { Crate, Bomb };

struct TruthBox {
  float x = 0, y = 0, w = 0, h = 0;  // logical screen px (480x160); multiply by 2 for the frame
};

struct TruthObject {
  ObjectClass cls = ObjectClass::Crate;
  int look = 0;          // crate look 0..6 (bombs: 0)
  bool hit = false;      // crate already hit (flying off) / bomb landed (lethal)
  TruthBox box;
};

struct TruthEdge {
  float x0 = 0, x1 = 0, y = 0;  // logical screen px: a building's solid top edge (ledge included)
  BuildingKind kind = BuildingKind::Roof;
};

struct RooftopTruth {
  int64_t frame = 0;
  TruthBox runner;            // hitbox
  TruthBox runnerSprite;      // the drawn 24x24 sprite (hitbox origin - (6, 10)): what the eye sees
  RunnerState state = RunnerState::Running;
  std::vector<TruthObject> objects;
  std::vector<TruthEdge> edges;  // oldest building first
  float cameraX = 0, cameraY = 0;  // world px of the screen's top-left as drawn (shake included)
  float speed = 0;            // px/s (logical px)
  int distanceM = 0;
  DeathCause cause = DeathCause::None;
  bool gameOver = false;
  bool paused = false;
};

class RooftopGame final : public Game {
 public:
  explicit RooftopGame(RenderOptions options = {}) : m_options(options) {}
  void reset(uint64_t seed) override;
  // One 1/60 s tick. While game over, a fresh jump press (>= 0.35 s after it) restarts with the next seed.
  void step(const GameKeys& keys) override;
  void render(std::span<uint8_t> rgba) override;
  bool isOver() const override { return m_world.dead(); }
  double distanceM() const override { return m_world.distanceM(); }

  RooftopTruth truth() const;
  const RooftopWorld& world() const { return m_world; }
  const StepEvents& lastEvents() const { return m_events; }
  bool gameOverShown() const;
  bool paused() const { return m_paused; }
  void setOptions(const RenderOptions& o) { m_options = o; }
  uint64_t seed() const { return m_seed; }

 private:
  RenderOptions m_options;
  RooftopWorld m_world;
  RooftopFx m_fx;
  RooftopRenderer m_renderer;
  StepEvents m_events;
  uint64_t m_seed = 1;
  bool m_paused = false;
  bool m_prevPause = false;
  bool m_prevJump = false;
};

}  // namespace saccade::games::rooftop
