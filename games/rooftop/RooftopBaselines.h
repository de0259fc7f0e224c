// Baseline policies for rooftop, independent of any UI: `random` (thesis 4.1: presses of 0.05-0.35 s
// at random intervals of up to 3 s, blind) and `oracle` (reads the simulation state and plans by
// cloning it; the upper bound the vision agent is compared with). Only the evaluator uses them.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>

#include "Game.h"
#include "core/Rng.h"
#include "rooftop/RooftopWorld.h"

namespace saccade::games::rooftop {

class Policy {
 public:
  virtual ~Policy() = default;
  virtual void reset(uint64_t gameSeed) = 0;
  // Keys to hold during the next step of `world`.
  virtual GameKeys act(const RooftopWorld& world) = 0;
};

class RandomPolicy final : public Policy {
 public:
  void reset(uint64_t gameSeed) override;
  GameKeys act(const RooftopWorld& world) override;

 private:
  core::Rng m_rng;
  double m_pressAt = 0;    // s of game time
  double m_releaseAt = 0;  // s of game time
};

// Plans at every landing (and every 10 frames while running on is best): a memoised depth-first
// search over every (start frame, hold frames) jump on cloned worlds, 4 s ahead, preferring
// surviving longest, then fewest crate hits (RooftopBaselines.cpp). Deterministic; one instance
// per game thread (it keeps a cache of simulated states).
class OraclePolicy final : public Policy {
 public:
  OraclePolicy();
  ~OraclePolicy() override;
  OraclePolicy(const OraclePolicy&) = delete;
  OraclePolicy& operator=(const OraclePolicy&) = delete;
  void reset(uint64_t gameSeed) override;
  GameKeys act(const RooftopWorld& world) override;

  struct Choice;
  struct Node;
  struct Cache;  // simulated options of the decision states ahead, reused across plans

 private:
  std::unique_ptr<Cache> m_cache;
  void plan(const RooftopWorld& world);
  int m_waitFrames = -1;    // frames until the planned press; -1 = no plan
  int m_holdFrames = 0;     // planned hold length
  int m_holdLeft = 0;       // frames of the current press still to hold
  int64_t m_idleUntil = 0;  // frame before which no replanning is needed
};

// "random" or "oracle"; nullptr for an unknown name.
std::unique_ptr<Policy> makePolicy(std::string_view name);

}  // namespace saccade::games::rooftop
