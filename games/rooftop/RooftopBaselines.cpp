// Baseline policies for rooftop: see RooftopBaselines.h.
#include "rooftop/RooftopBaselines.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace saccade::games::rooftop {

namespace {
constexpr uint64_t kRandomPolicyStream = 101;
constexpr int kHorizon = 150;       // frames of look-ahead for "is running on safe?"
constexpr int kHolds[] = {21, 14, 10, 7, 5, 3, 1};  // candidate hold lengths, frames
constexpr int kMaxAirFrames = 240;
constexpr int kPlanDepth = 2;      // jumps searched beyond the next one
}  // namespace

void RandomPolicy::reset(uint64_t gameSeed) {
  m_rng = core::Rng(gameSeed).fork(kRandomPolicyStream);
  m_pressAt = m_rng.uniform(0.0, 3.0);
  m_releaseAt = m_pressAt + m_rng.uniform(0.05, 0.35);
}

GameKeys RandomPolicy::act(const RooftopWorld& world) {
  const double t = world.time();  // s at the start of the step about to run
  while (t >= m_releaseAt) {
    m_pressAt = m_releaseAt + m_rng.uniform(0.0, 3.0);
    m_releaseAt = m_pressAt + m_rng.uniform(0.05, 0.35);
  }
  GameKeys k;
  k.jump = t >= m_pressAt;
  return k;
}

namespace {

struct Outcome {
  bool alive = false;
  int crates = 0;
};

Outcome bestJump(const std::vector<RooftopWorld>& path, int trouble, int depth, int* bestT,
                 int* bestHold);

struct Run {
  int death = -1;       // frame of death, -1 if none
  int firstCrate = -1;  // frame of the first crate hit, -1 if none
  int crates = 0;
  int trouble() const { return firstCrate >= 0 && (death < 0 || firstCrate < death) ? firstCrate : death; }
};

// Runs without pressing for up to `frames` (path[k] = the state before step k, if asked).
Run runOn(RooftopWorld& sim, int frames, std::vector<RooftopWorld>* path) {
  Run run;
  for (int k = 0; k < frames; ++k) {
    if (path) path->push_back(sim);
    const StepEvents ev = sim.step(false);
    if (ev.crateHit) {
      if (run.firstCrate < 0) run.firstCrate = k;
      ++run.crates;
    }
    if (sim.dead()) { run.death = k; return run; }
  }
  return run;
}

// Is the state `s` (on the ground, button released) survivable with jumps searched `depth` deep?
// Crates count against an outcome: a hit slows the runner below the speed the level was built for.
Outcome viable(const RooftopWorld& s, int depth) {
  RooftopWorld sim = s;
  std::vector<RooftopWorld> path;
  if (depth > 0) path.reserve(kHorizon);
  const Run run = runOn(sim, depth > 0 ? kHorizon : 20, depth > 0 ? &path : nullptr);
  if (run.death < 0 && run.crates == 0) return Outcome{true, 0};
  if (depth == 0) return Outcome{run.death < 0, run.crates};
  int t = 0, h = 0;
  const Outcome o = bestJump(path, run.trouble(), depth - 1, &t, &h);
  if (run.death < 0 && (!o.alive || o.crates >= run.crates)) return Outcome{true, run.crates};
  return o;
}

// From state s on the ground: hold for `hold` frames, release, fly until landing, then judge.
Outcome tryJump(const RooftopWorld& s, int hold, int depth) {
  RooftopWorld sim = s;
  int crates = 0;
  for (int i = 0; i < hold; ++i) {
    crates += sim.step(true).crateHit ? 1 : 0;
    if (sim.dead()) return Outcome{};
  }
  for (int i = 0; i < kMaxAirFrames && !sim.runner().onGround; ++i) {
    crates += sim.step(false).crateHit ? 1 : 0;
    if (sim.dead()) return Outcome{};
  }
  if (!sim.runner().onGround) return Outcome{};
  Outcome o = viable(sim, depth);
  o.crates += crates;
  return o;
}

// Searches jump starts along `path` (no-press states, path[k] = before step k) before `trouble`,
// latest first; returns the best outcome and its (start frame, hold).
Outcome bestJump(const std::vector<RooftopWorld>& path, int trouble, int depth, int* bestT,
                 int* bestHold) {
  Outcome best;
  best.crates = 1 << 20;
  *bestT = -1;
  const int last = std::min(trouble, static_cast<int>(path.size()) - 1);
  int tried = 0;
  for (int t = last; t >= 0; --t) {
    // Dense near the trouble, sparser further back.
    if (last - t > 24 && (last - t) % 4 != 0) continue;
    const RooftopWorld& s = path[static_cast<size_t>(t)];
    if (!s.runner().onGround || s.dead()) continue;
    if (++tried > (depth >= 2 ? 30 : depth == 1 ? 14 : 8)) break;
    const int limitFrames = static_cast<int>(std::ceil(s.jumpLimit() / kDt)) + 1;
    int prevHold = -1;
    for (int hold : kHolds) {
      hold = std::min(hold, limitFrames);
      if (hold == prevHold) continue;
      prevHold = hold;
      const Outcome o = tryJump(s, hold, depth);
      if (o.alive && (!best.alive || o.crates < best.crates)) {
        best = o;
        *bestT = t;
        *bestHold = hold;
      }
    }
    if (best.alive && best.crates == 0) break;
  }
  return best;
}

}  // namespace

void OraclePolicy::reset(uint64_t /*gameSeed*/) {
  m_waitFrames = -1;
  m_holdLeft = 0;
  m_idleUntil = 0;
}

void OraclePolicy::plan(const RooftopWorld& world) {
  RooftopWorld sim = world;
  std::vector<RooftopWorld> path;
  path.reserve(kHorizon);
  const Run run = runOn(sim, kHorizon, &path);
  if (run.death < 0 && run.crates == 0) {
    m_idleUntil = world.frame() + kHorizon / 3;
    return;
  }
  // The first trouble ahead: a crate (hop over it, then the rest) or the death.
  const int trouble = run.trouble();
  int t = -1, hold = 0;
  const Outcome o = bestJump(path, trouble, kPlanDepth, &t, &hold);
  if (!o.alive || t < 0) {
    if (run.death < 0) { m_idleUntil = world.frame() + 10; return; }  // accept the crate
    // Nothing survives the search: take the longest jump at the last moment as a best effort.
    t = std::max(0, trouble - 1);
    hold = kHolds[0];
  } else if (run.death < 0 && o.crates >= run.crates) {
    m_idleUntil = world.frame() + 10;  // jumping does not avoid any crate
    return;
  }
  m_waitFrames = t;
  m_holdFrames = hold;
}

GameKeys OraclePolicy::act(const RooftopWorld& world) {
  GameKeys k;
  if (m_holdLeft > 0) {
    --m_holdLeft;
    k.jump = true;
    return k;
  }
  if (m_waitFrames < 0) {
    const Runner& r = world.runner();
    if (!r.onGround || r.dead || world.frame() < m_idleUntil) return k;
    plan(world);
    if (m_waitFrames < 0) return k;
  }
  if (m_waitFrames > 0) {
    --m_waitFrames;
    return k;
  }
  m_waitFrames = -1;
  m_holdLeft = m_holdFrames - 1;
  k.jump = true;
  return k;
}

std::unique_ptr<Policy> makePolicy(std::string_view name) {
  if (name == "random") return std::make_unique<RandomPolicy>();
  if (name == "oracle") return std::make_unique<OraclePolicy>();
  return nullptr;
}

}  // namespace saccade::games::rooftop
