// Implementation of the headless vision-agent player (HeadlessAgent.h).
#include "host/HeadlessAgent.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>

#include <nlohmann/json.hpp>

#include "core/Clock.h"
#include "rooftop/RooftopGame.h"

namespace saccade::host {

namespace {
int64_t tickTimeNs(int64_t k) { return k * 1'000'000'000LL / 60; }
}  // namespace

HeadlessAgent::HeadlessAgent(std::unique_ptr<vision::VisionPipeline> pipeline, std::unique_ptr<AgentPlugin> plugin,
                             core::ParamRegistry& params, HeadlessOptions options)
    : m_pipeline(std::move(pipeline)), m_plugin(std::move(plugin)), m_params(params), m_options(options) {}

core::Result<games::GameResult> HeadlessAgent::play(uint64_t seed) {
  using games::rooftop::RooftopGame;
  RooftopGame game;
  game.reset(seed);
  m_pipeline->reseed(seed);
  SACCADE_TRY(m_plugin->reset());
  core::Frame frame;
  frame.width = games::kFrameWidth;
  frame.height = games::kFrameHeight;
  frame.rgba.resize(games::kFrameBytes);

  constexpr int64_t kNever = std::numeric_limits<int64_t>::max();
  int64_t pressAt = kNever, releaseAt = kNever;  // the jump key's current press interval
  int64_t ticks = 0;                             // game steps done; the state is at time tickTimeNs(ticks)
  int64_t t = 0;                                 // virtual clock, ns
  core::Point2f gaze{120, 150};
  int frames = 0, runnerSeen = 0, jumps = 0, gameOverSeen = 0;
  double pressSum = 0;
  double nextProgressS = m_options.progressEveryS;
  const int capM = static_cast<int>(m_options.capM);
  saccade_action action{};
  auto held = [&](int64_t at) { return at >= pressAt && at < releaseAt; };
  std::ofstream trace;
  if (!m_options.tracePath.empty()) {
    trace.open(m_options.tracePath, std::ios::app);
    if (!trace) return core::makeError(core::ErrorCode::BadInput, m_options.tracePath + ": cannot write trace file");
  }

  for (;;) {
    // Advance the game to the capture time: every tick due by t, with the keys as they are then.
    while (tickTimeNs(ticks + 1) <= t) {
      ++ticks;
      games::GameKeys keys;
      keys.jump = held(tickTimeNs(ticks));
      game.step(keys);
      if (game.world().dead() && game.gameOverShown()) break;
    }
    const auto& world = game.world();
    const bool over = world.dead() && game.gameOverShown();
    if (world.distanceM() >= capM || world.time() >= m_options.maxGameS) break;
    if (over && (gameOverSeen > 0 || world.runner().deadTime > 2.0)) break;
    if (m_options.onProgress && world.time() >= nextProgressS) {
      m_options.onProgress(world.distanceM(), world.time());
      nextProgressS += m_options.progressEveryS;
    }

    game.render(frame.rgba);
    frame.index = ticks;
    frame.tCaptureNs = t;
    core::Result<core::Blackboard> bb = core::Blackboard{};
    if (m_options.runPipeline) {
      bb = m_pipeline->run(frame, gaze, m_params);
      if (!bb) return bb.error();
    } else {  // no vision stages: only what the percept needs besides their output
      bb->frameIndex = frame.index;
      bb->tCaptureNs = frame.tCaptureNs;
      vision::VisionPipeline::workingSize(m_params, bb->workWidth, bb->workHeight);
      bb->frameWidth = frame.width;
      bb->frameHeight = frame.height;
      bb->gaze = gaze;
    }
    const double costMs = m_options.frameMs > 0 ? m_options.frameMs : bb->totalWallMs;
    const int64_t now = t + static_cast<int64_t>(std::llround(costMs * 1e6));
    ++frames;

    // Perception figure (thesis 4.1): a runner centroid within 5 px of the runner's middle.
    if (!world.dead()) {
      const auto truth = game.truth();
      // The runner's middle: the middle of its drawn sprite (the hitbox is the lower part of it).
      const float mx = (truth.runnerSprite.x + truth.runnerSprite.w * 0.5f) * 2.0f,
                  my = (truth.runnerSprite.y + truth.runnerSprite.h * 0.5f) * 2.0f;
      for (const auto& o : bb->objects) {
        if (o.cls != core::ObjectClass::Runner) continue;
        const core::Point2f f = bb->toFrame({o.x, o.y});
        if (std::hypot(f.x - mx, f.y - my) <= 5.0f) { ++runnerSeen; break; }
      }
    }

    const int64_t cpu0 = core::threadCpuNs();  // the agent's share: what the live loop pays after the pipeline
    const saccade_percept& percept = m_percept.build(*bb, frame, now, held(now) ? 1 : 0);
    if (auto st = m_plugin->tick(percept, action); !st) return st.error();
    m_agentCpuNs += core::threadCpuNs() - cpu0;
    ++m_agentFrames;
    for (uint32_t i = 0; i < action.key_count && i < SACCADE_MAX_KEY_EVENTS; ++i) {
      const auto& k = action.keys[i];
      if (k.action != SACCADE_ACTION_JUMP) continue;
      if (k.op == SACCADE_KEY_PRESS) { pressAt = now; releaseAt = kNever; }
      if (k.op == SACCADE_KEY_RELEASE) releaseAt = now;
      if (k.op == SACCADE_KEY_HOLD && k.duration_ns > 0) {
        pressAt = now;
        releaseAt = now + k.duration_ns;
        ++jumps;
        pressSum += static_cast<double>(k.duration_ns) * 1e-6;
        m_pressMs.push_back(static_cast<double>(k.duration_ns) * 1e-6);
      }
    }
    if (action.game_over) ++gameOverSeen;
    if (trace) {
      const auto truth = game.truth();
      nlohmann::json j{{"seed", seed}, {"t_ms", static_cast<double>(t) * 1e-6}, {"tick", ticks},
                       {"truth_runner_frame_px", {(truth.runnerSprite.x + 12) * 2, (truth.runnerSprite.y + 12) * 2}},
                       {"truth_speed", truth.speed}, {"dead", world.dead()}, {"gaze", {gaze.x, gaze.y}},
                       {"edges", bb->edgeCount}, {"salient", bb->salient.size()}};
      nlohmann::json objs = nlohmann::json::array(), lines = nlohmann::json::array(), notes = nlohmann::json::object();
      for (const auto& o : bb->objects) objs.push_back({core::objectClassName(o.cls), o.x, o.y, o.support});
      for (const auto& l : bb->lines) lines.push_back({l.horizontal ? "h" : "v", l.x0, l.y0, l.x1, l.y1});
      for (uint32_t i = 0; i < action.note_count; ++i) notes[action.notes[i].key] = action.notes[i].value;
      nlohmann::json edges = nlohmann::json::array();
      for (const auto& e : truth.edges) edges.push_back({e.x0 * 2, e.x1 * 2, e.y * 2});
      j["truth_edges_frame_px"] = edges;
      nlohmann::json crates = nlohmann::json::array();  // [hit, x, y, w, h] of each crate, frame px
      for (const auto& o : truth.objects)
        if (o.cls == games::rooftop::ObjectClass::Crate) crates.push_back({o.hit, o.box.x * 2, o.box.y * 2, o.box.w * 2, o.box.h * 2});
      j["truth_crates_frame_px"] = crates;
      j["objects"] = objs;
      j["lines"] = lines;
      j["notes"] = notes;
      j["keys"] = action.key_count;
      static std::mutex traceMutex;  // games on several workers append to one file, a line at a time
      const std::string line = j.dump() + "\n";
      std::lock_guard lock(traceMutex);
      trace << line << std::flush;
    }
    gaze = {action.next_gaze_x, action.next_gaze_y};
    t = std::max(now, t + 1);
  }

  const auto& world = game.world();
  games::GameResult r;
  r.seed = seed;
  r.distanceM = std::min(world.distanceM(), capM);
  r.cause = world.dead() ? games::rooftop::toString(world.runner().cause) : "capped";
  r.durationS = world.time();
  const double alive = std::max(1.0, static_cast<double>(frames));
  r.metrics = {{"jumps", jumps},
               {"press_ms_mean", jumps ? pressSum / jumps : 0.0},
               {"frames", frames},
               {"agent_fps", world.time() > 0 ? frames / world.time() : 0.0},
               {"game_over_seen", gameOverSeen > 0 ? 1.0 : 0.0}};
  // Without the pipeline (--vision off) there is no runner detection to score.
  if (m_options.runPipeline) r.metrics.push_back({"runner_rate", static_cast<double>(runnerSeen) / alive});
  return r;
}

}  // namespace saccade::host
