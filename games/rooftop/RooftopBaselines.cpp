// Baseline policies for rooftop: see RooftopBaselines.h.
#include "rooftop/RooftopBaselines.h"

#include <algorithm>
#include <cmath>
#include <array>
#include <iterator>
#include <memory>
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
// place are the same state: the search is memoised on (frame, x, y, vx, level) and evaluates each
// at most once per plan; the simulated options of a state do not depend on the horizon and are kept
// (OraclePolicy::Cache) until the runner has passed it, so a plan mostly simulates only the states
// that the previous one did not reach. A value is (frame survived to, capped at the horizon; crate
// hits), lexicographic: surviving longer first, then fewer crates (a hit slows the runner below the
// speed the level was built for). The search stops at the first option that survives the horizon
// crate-free, trying the landings with the most roof left ahead first.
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
  int64_t frame, x, y, vx, world;
  bool operator==(const Key&) const = default;
};
struct KeyHash {
  size_t operator()(const Key& k) const {
    uint64_t h = static_cast<uint64_t>(k.frame) * 0x9E3779B97F4A7C15ull;
    for (const int64_t v : {k.x, k.y, k.vx, k.world})
      h ^= static_cast<uint64_t>(v) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    return static_cast<size_t>(h);
  }
};
Key keyOf(const RooftopWorld& s) {
  const Runner& r = s.runner();
  int64_t world = s.buildingsGenerated();  // + which crates are gone
  for (const Building& b : s.buildings())
    for (int i = 0; i < b.crateCount; ++i) world = world * 2 + (b.crates[static_cast<size_t>(i)].hit ? 1 : 0);
  return Key{s.frame(), std::llround(r.x * 64.0), std::llround(r.y * 64.0), std::llround(r.vx * 64.0), world};
}

}  // namespace

// The option chosen at the root: press after `wait` frames for `hold` frames; hold 0 = no press.
struct OraclePolicy::Choice {
  int wait = 0;
  int hold = 0;
};

// Every option of one decision state, simulated once and kept while it lies ahead (the options do
// not depend on the horizon, so the next plans reuse them).
struct OraclePolicy::Node {
  struct Child {
    RooftopWorld state;  // the landing: the next decision state
    int crates = 0;      // crate hits on the way
    Choice choice;
    double room = 0;     // px of roof left ahead of the landing
  };
  struct Leaf {          // an option that dies (or never lands)
    int64_t frame = 0;
    int crates = 0;
    Choice choice;
  };
  int64_t frame = 0;
  std::vector<int> pathCrates;  // crate hits running on without pressing, before each step
  bool runOnDies = false;       // running on ends in a death at runOnEnd (else it runs off the edge)
  int64_t runOnEnd = 0;
  int runOnCrates = 0;
  std::vector<Leaf> leaves;
  std::vector<Child> kids;      // landings, fewest crates then roomiest first
};

struct OraclePolicy::Cache {
  std::unordered_map<Key, std::unique_ptr<Node>, KeyHash> nodes;
};

namespace {

using Choice = OraclePolicy::Choice;
using Node = OraclePolicy::Node;

// Flies `sim` (airborne, button released) until it lands or dies; false if it did not land.
bool fly(RooftopWorld& sim, int& crates) {
  for (int i = 0; i < kMaxAirFrames && !sim.runner().onGround; ++i) {
    crates += sim.step(false).crateHit ? 1 : 0;
    if (sim.dead()) return false;
  }
  return sim.runner().onGround;
}

// Simulates every option of the decision state `s`.
std::unique_ptr<Node> expandNode(const RooftopWorld& s) {
  auto node = std::make_unique<Node>();
  node->frame = s.frame();
  std::unordered_set<Key, KeyHash> seen;
  auto addChild = [&](RooftopWorld&& sim, int crates, Choice c) {
    if (!seen.insert(keyOf(sim)).second) return;  // the same landing as an earlier option
    const Runner& r = sim.runner();
    const Building& b = sim.buildings()[static_cast<size_t>(std::max(0, r.groundBuilding))];
    const double room = b.right() + kLedge - r.x;
    node->kids.push_back(Node::Child{std::move(sim), crates, c, room});
  };

  // Run on without pressing; path[k] = the state before step k (all on the ground).
  std::vector<RooftopWorld> path;
  {
    RooftopWorld sim = s;
    int c = 0;
    for (;;) {
      if (static_cast<int>(path.size()) > kHorizonFrames) break;  // alive past any horizon
      if (!sim.runner().onGround) {
        const int64_t left = sim.frame();
        if (fly(sim, c)) addChild(std::move(sim), c, Choice{});
        else node->leaves.push_back(Node::Leaf{sim.dead() ? sim.frame() : left, c, Choice{}});
        break;
      }
      path.push_back(sim);
      node->pathCrates.push_back(c);
      c += sim.step(false).crateHit ? 1 : 0;
      if (sim.dead()) {
        node->runOnDies = true;
        node->runOnEnd = sim.frame();
        node->runOnCrates = c;
        break;
      }
    }
  }

  // Jumps from every frame on the ground, every distinct hold.
  for (size_t k = 0; k < path.size(); ++k) {
    RooftopWorld pressed = path[k];
    int cp = node->pathCrates[k];
    const int limitFrames = static_cast<int>(std::ceil(pressed.jumpLimit() / kDt)) + 1;
    for (int h = 1; h <= limitFrames; ++h) {
      const Choice choice{static_cast<int>(k), h};
      cp += pressed.step(true).crateHit ? 1 : 0;
      if (pressed.dead()) { node->leaves.push_back(Node::Leaf{pressed.frame(), cp, choice}); break; }
      RooftopWorld sim = pressed;
      int c = cp;
      if (!fly(sim, c)) { node->leaves.push_back(Node::Leaf{sim.frame(), c, choice}); continue; }
      // A landing back on the run-on path with no fewer crates changes nothing: skip it.
      const int64_t idx = sim.frame() - s.frame();
      if (idx >= 0 && idx < static_cast<int64_t>(path.size()) &&
          node->pathCrates[static_cast<size_t>(idx)] <= c) {
        const Runner& pr = path[static_cast<size_t>(idx)].runner();
        if (std::abs(pr.x - sim.runner().x) < 1e-6 && std::abs(pr.y - sim.runner().y) < 1e-6) continue;
      }
      addChild(std::move(sim), c, choice);
    }
  }
  std::stable_sort(node->kids.begin(), node->kids.end(), [](const Node::Child& a, const Node::Child& b) {
    return a.crates != b.crates ? a.crates < b.crates : a.room > b.room;
  });
  return node;
}

class Planner {
 public:
  Planner(int64_t horizon, OraclePolicy::Cache& cache) : m_horizon(horizon), m_cache(cache) {}

  Value search(const RooftopWorld& s, int depth, Choice* choice) {
    if (s.frame() >= m_horizon) return Value{m_horizon, 0};
    if (depth >= kMaxDepth) return Value{m_horizon, 0};
    const Key key = keyOf(s);
    if (!choice) {
      const auto it = m_memo.find(key);
      if (it != m_memo.end()) return it->second;
    }
    if (++m_expanded > kNodeBudget) return Value{s.frame(), 0};
    std::unique_ptr<Node>& node = m_cache.nodes[key];
    if (!node) node = expandNode(s);
    const Value v = evaluate(*node, depth, choice);
    m_memo[key] = v;
    return v;
  }

 private:
  bool perfect(const Value& v) const { return v.survive >= m_horizon && v.crates == 0; }

  Value evaluate(const Node& node, int depth, Choice* choice) {
    Value best;
    Choice bestChoice;
    auto consider = [&](const Value& v, Choice c) {
      if (better(v, best)) { best = v; bestChoice = c; }
    };
    const int64_t atHorizon = m_horizon - node.frame;  // path index of the horizon
    if (atHorizon < static_cast<int64_t>(node.pathCrates.size()))
      consider(Value{m_horizon, node.pathCrates[static_cast<size_t>(atHorizon)]}, Choice{});
    else if (node.runOnDies)
      consider(Value{std::min(node.runOnEnd, m_horizon), node.runOnCrates}, Choice{});
    if (!perfect(best)) {
      for (const Node::Leaf& l : node.leaves) consider(Value{std::min(l.frame, m_horizon), l.crates}, l.choice);
      for (const Node::Child& kid : node.kids) {
        if (perfect(best) || (best.survive >= m_horizon && kid.crates >= best.crates)) break;
        Value v = search(kid.state, depth + 1, nullptr);
        v.crates += kid.crates;
        consider(v, kid.choice);
      }
    }
    if (choice) *choice = bestChoice;
    return best;
  }

  int64_t m_horizon;
  OraclePolicy::Cache& m_cache;
  int m_expanded = 0;
  std::unordered_map<Key, Value, KeyHash> m_memo;
};

}  // namespace

OraclePolicy::OraclePolicy() : m_cache(std::make_unique<Cache>()) {}
OraclePolicy::~OraclePolicy() = default;

void OraclePolicy::reset(uint64_t /*gameSeed*/) {
  m_cache->nodes.clear();
  m_waitFrames = -1;
  m_holdLeft = 0;
  m_idleUntil = 0;
}

void OraclePolicy::plan(const RooftopWorld& world) {
  // Forget the states behind us (the runner cannot get back to them).
  for (auto it = m_cache->nodes.begin(); it != m_cache->nodes.end();)
    it = it->second && it->second->frame >= world.frame() ? std::next(it) : m_cache->nodes.erase(it);
  Planner planner(world.frame() + kHorizonFrames, *m_cache);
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
