// Baseline policies for rooftop: see RooftopBaselines.h.
#include "rooftop/RooftopBaselines.h"

#include <algorithm>
#include <cmath>
#include <array>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace saccade::games::rooftop {

namespace {
constexpr uint64_t kRandomPolicyStream = 101;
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

// ---- oracle: a memoised depth-first search over jumps (see OraclePolicy in the header) ----
//
// A decision state is the runner on the ground with the button released. Its options: run on
// without pressing (until the horizon, a death, or running off the edge onto a lower roof), or press
// at one of the frames it is still on the ground for 1..limit+1 frames. Each option is simulated on
// a copy of the world until the next decision state (a landing) or a death. Without crate hits the
// runner's x(t) and therefore the whole level are fixed, so landings at the same frame at the same
// place are the same state: the search is memoised on (frame, x, y, vx) and explores each at most
// once. A value is (frame survived to, capped at the horizon; crate hits), lexicographic: surviving
// longer first, then fewer crates (a hit slows the runner below the speed the level was built for).
constexpr int kHorizonFrames = 240;  // look-ahead from the decision, frames (4 s)
constexpr int kMaxDepth = 16;        // jumps (a guard; the horizon ends the search first)
constexpr int kNodeBudget = 6000;    // expanded decision states per plan (a guard)
constexpr int kMaxAirFrames = 400;

struct Value {
  int64_t survive = -1;  // frame reached alive (the horizon when it survives the look-ahead)
  int crates = 1 << 20;
};
bool better(const Value& a, const Value& b) {
  return a.survive != b.survive ? a.survive > b.survive : a.crates < b.crates;
}

struct Key {
  int64_t frame, x, y, vx;
  bool operator==(const Key&) const = default;
};
struct KeyHash {
  size_t operator()(const Key& k) const {
    uint64_t h = static_cast<uint64_t>(k.frame) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<uint64_t>(k.x) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    h ^= static_cast<uint64_t>(k.y) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    h ^= static_cast<uint64_t>(k.vx) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    return static_cast<size_t>(h);
  }
};
Key keyOf(const RooftopWorld& s) {
  const Runner& r = s.runner();
  return Key{s.frame(), std::llround(r.x * 64.0), std::llround(r.y * 64.0), std::llround(r.vx * 64.0)};
}

// The option chosen at the root: press after `wait` frames for `hold` frames; hold 0 = no press.
struct Choice {
  int wait = 0;
  int hold = 0;
};

class Planner {
 public:
  explicit Planner(int64_t horizon) : m_horizon(horizon) {}

  Value search(const RooftopWorld& s, int depth, Choice* choice) {
    if (s.frame() >= m_horizon) return Value{m_horizon, 0};
    if (depth >= kMaxDepth) return Value{m_horizon, 0};
    const Key key = keyOf(s);
    if (!choice) {
      const auto it = m_memo.find(key);
      if (it != m_memo.end()) return it->second;
    }
    if (++m_expanded > kNodeBudget) return Value{s.frame(), 0};
    const Value v = expand(s, depth, choice);
    m_memo[key] = v;
    return v;
  }

 private:
  struct Child {
    RooftopWorld state;
    int crates = 0;
    Choice choice;
    double room = 0;  // px of roof left ahead of the landing
  };

  bool perfect(const Value& v) const { return v.survive >= m_horizon && v.crates == 0; }

  // Flies `sim` (airborne, button released) until it lands, dies or reaches the horizon.
  // Returns false when it died or stayed in the air (its value is then in *leaf).
  bool fly(RooftopWorld& sim, int& crates, Value* leaf) const {
    for (int i = 0; i < kMaxAirFrames && !sim.runner().onGround; ++i) {
      if (sim.frame() >= m_horizon) { *leaf = Value{m_horizon, crates}; return false; }
      crates += sim.step(false).crateHit ? 1 : 0;
      if (sim.dead()) { *leaf = Value{sim.frame(), crates}; return false; }
    }
    if (!sim.runner().onGround) { *leaf = Value{sim.frame(), crates}; return false; }
    return true;
  }

  void addChild(std::vector<Child>& kids, RooftopWorld&& sim, int crates, Choice c) {
    const Runner& r = sim.runner();
    const Building& b = sim.buildings()[static_cast<size_t>(std::max(0, r.groundBuilding))];
    const double room = b.right() + kLedge - r.x;
    if (!m_kidKeys.insert(keyOf(sim)).second) return;  // the same landing as an earlier option
    kids.push_back(Child{std::move(sim), crates, c, room});
  }

  Value expand(const RooftopWorld& s, int depth, Choice* choice) {
    Value best;
    Choice bestChoice;
    auto consider = [&](const Value& v, Choice c) {
      if (better(v, best)) { best = v; bestChoice = c; }
    };

    // Run on without pressing; path[k] = the state before step k (all on the ground).
    std::vector<RooftopWorld>& path = m_pathPool[static_cast<size_t>(depth)];
    std::vector<int>& pathCrates = m_cratePool[static_cast<size_t>(depth)];
    path.clear();
    pathCrates.clear();
    std::vector<Child> kids;
    m_kidKeys.clear();
    {
      RooftopWorld sim = s;
      int c = 0;
      for (;;) {
        if (sim.frame() >= m_horizon) { consider(Value{m_horizon, c}, Choice{}); break; }
        if (!sim.runner().onGround) {
          Value leaf;
          if (fly(sim, c, &leaf)) addChild(kids, std::move(sim), c, Choice{});
          else consider(leaf, Choice{});
          break;
        }
        path.push_back(sim);
        pathCrates.push_back(c);
        c += sim.step(false).crateHit ? 1 : 0;
        if (sim.dead()) { consider(Value{sim.frame(), c}, Choice{}); break; }
      }
    }
    if (perfect(best)) {
      if (choice) *choice = bestChoice;
      return best;
    }

    // Jumps from every frame on the ground, every distinct hold.
    for (size_t k = 0; k < path.size(); ++k) {
      RooftopWorld pressed = path[k];
      int cp = pathCrates[k];
      const int limitFrames = static_cast<int>(std::ceil(pressed.jumpLimit() / kDt)) + 1;
      for (int h = 1; h <= limitFrames; ++h) {
        cp += pressed.step(true).crateHit ? 1 : 0;
        if (pressed.dead()) { consider(Value{pressed.frame(), cp}, Choice{static_cast<int>(k), h}); break; }
        RooftopWorld sim = pressed;
        int c = cp;
        Value leaf;
        if (!fly(sim, c, &leaf)) { consider(leaf, Choice{static_cast<int>(k), h}); continue; }
        // A landing back on the run-on path with no fewer crates changes nothing: skip it.
        const int64_t idx = sim.frame() - s.frame();
        if (idx >= 0 && idx < static_cast<int64_t>(path.size()) && pathCrates[static_cast<size_t>(idx)] <= c) {
          const Runner& pr = path[static_cast<size_t>(idx)].runner();
          if (std::abs(pr.x - sim.runner().x) < 1e-6 && std::abs(pr.y - sim.runner().y) < 1e-6) continue;
        }
        addChild(kids, std::move(sim), c, Choice{static_cast<int>(k), h});
      }
    }

    std::stable_sort(kids.begin(), kids.end(), [](const Child& a, const Child& b) {
      return a.crates != b.crates ? a.crates < b.crates : a.room > b.room;
    });
    for (Child& kid : kids) {
      if (best.survive >= m_horizon && kid.crates >= best.crates) break;  // cannot do better
      Value v = search(kid.state, depth + 1, nullptr);
      v.crates += kid.crates;
      consider(v, kid.choice);
      if (perfect(best)) break;
    }
    if (choice) *choice = bestChoice;
    return best;
  }

  int64_t m_horizon;
  int m_expanded = 0;
  std::unordered_map<Key, Value, KeyHash> m_memo;
  std::unordered_set<Key, KeyHash> m_kidKeys;
  std::array<std::vector<RooftopWorld>, kMaxDepth + 1> m_pathPool;
  std::array<std::vector<int>, kMaxDepth + 1> m_cratePool;
};

}  // namespace

void OraclePolicy::reset(uint64_t /*gameSeed*/) {
  m_waitFrames = -1;
  m_holdLeft = 0;
  m_idleUntil = 0;
}

void OraclePolicy::plan(const RooftopWorld& world) {
  Planner planner(world.frame() + kHorizonFrames);
  Choice c;
  planner.search(world, 0, &c);
  if (c.hold == 0) {  // running on is best for now
    m_idleUntil = world.frame() + 10;
    return;
  }
  m_waitFrames = c.wait;
  m_holdFrames = c.hold;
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
