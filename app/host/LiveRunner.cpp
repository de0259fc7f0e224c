// The live frame loop (LiveRunner.h): capture, pipeline, plugin, keys, screen-read game results,
// latency and the background recording.
#include "host/LiveRunner.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/Assets.h"
#include "core/Bytes.h"
#include "core/Clock.h"
#include "core/Log.h"
#include "host/AgentPlugin.h"
#include "host/PerceptBuilder.h"
#include "input/KeyGuard.h"
#include "input/XTestKeySink.h"
#include "record/RecordingWriter.h"
#include "vision/HudReader.h"
#include "vision/VisionParams.h"

namespace saccade::host {

namespace {
double msSince(int64_t t0, int64_t t1) { return static_cast<double>(t1 - t0) * 1e-6; }
// A number that falls this low from at least this much higher is a new game (a missed game over).
constexpr int kNewGameBelowM = 20, kDropM = 20;
}  // namespace

struct LiveRunner::State {
  LiveOptions options;
  core::ParamRegistry& params;
  std::unique_ptr<vision::VisionPipeline> pipeline;
  std::unique_ptr<AgentPlugin> plugin;
  std::unique_ptr<capture::X11WindowSource> source;
  std::unique_ptr<input::XTestKeySink> sink;
  std::unique_ptr<record::RecordingWriter> rec;
  std::ofstream hashLog;
  vision::HudFont font;
  bool hasRestartKey = false;
  PerceptBuilder percept;
  saccade_action action{};

  core::Frame frame;
  core::Point2f gaze{120, 150};
  LiveStats stats;
  std::atomic<int64_t> keysDown{0};  // counted by the sink's listener (frame loop and timer thread)
  std::function<void(const LiveGame&)> gameListener;
  int64_t gameT0 = 0;                // capture time of the current game's first frame
  std::optional<int> lastHud;        // the latest HUD reading of the current game
  bool restartWanted = false;
  int64_t nextRestartNs = 0;
  int64_t startNs = 0;
  int skippedCaptures = 0;
  std::string endReason;
  bool failure = false;
  bool finished = false;

  State(const LiveOptions& o, core::ParamRegistry& p) : options(o), params(p) {}

  bool end(std::string why, bool isFailure) {
    if (endReason.empty()) {
      endReason = std::move(why);
      failure = isFailure;
    }
    if (sink) sink->releaseAll();
    return false;
  }

  void finishGame(bool gameOverSeen, std::optional<int> distance) {
    if (!stats.current) return;
    LiveGame g = *stats.current;
    g.gameOverSeen = gameOverSeen;
    g.distanceM = distance ? distance : lastHud;
    stats.games.push_back(g);
    stats.current.reset();
    lastHud.reset();
    if (gameListener) gameListener(g);
  }

  // Game accounting from the screen: the agent says when a game-over screen is up; the HUD says the
  // distance. A playing frame after a game over (or with the number fallen back near 0) opens a game.
  void updateGames(bool gameOver, std::optional<int> hud, int64_t tNs) {
    if (gameOver) {
      if (stats.current) finishGame(true, hud);
      return;
    }
    if (stats.current && hud && lastHud && *hud < kNewGameBelowM && *hud + kDropM < *lastHud) finishGame(false, lastHud);
    if (!stats.current) {
      LiveGame g;
      g.index = static_cast<int>(stats.games.size()) + 1;
      g.startM = hud;
      stats.current = g;
      gameT0 = tNs;
    }
    if (hud) lastHud = hud;
    stats.current->durationS = msSince(gameT0, tNs) * 1e-3;
    stats.current->distanceM = lastHud;
  }
};

LiveRunner::LiveRunner(std::unique_ptr<State> state) : m_state(std::move(state)) {}

LiveRunner::~LiveRunner() {
  if (auto st = finish(); !st) core::logError(st.error().message);
}

core::Result<std::unique_ptr<LiveRunner>> LiveRunner::create(const LiveOptions& options, core::ParamRegistry& params,
                                                             const std::string& presetPath,
                                                             const std::vector<std::string>& sets) {
  auto s = std::make_unique<State>(options, params);
  // The cheap checks that need no window first (plugin, keymap, HUD font, models), then X11.
  SACCADE_TRY(vision::declareVisionParams(params));
  auto plugin = AgentPlugin::load(options.agent, params, options.seed);
  if (!plugin) return plugin.error();
  s->plugin = std::move(plugin.value());
  if (!presetPath.empty()) SACCADE_TRY(params.loadTomlFile(presetPath));
  SACCADE_TRY(params.applyOverrides(sets));
  const std::string game = s->plugin->game();
  const std::string keymapPath =
      options.keymapPath.empty() ? core::assetPath("keymaps/" + game + ".toml") : options.keymapPath;
  auto keymap = input::Keymap::loadFile(keymapPath);
  if (!keymap) return keymap.error();
  s->hasRestartKey = !keymap->keysym(core::Key::Restart).empty();
  if (!s->hasRestartKey) core::logWarn(keymapPath, ": no RESTART key: a game over ends the run's playing");
  auto font = vision::HudFont::loadFile(options.hudFontPath.empty() ? vision::defaultHudFontPath(game) : options.hudFontPath);
  if (!font) return font.error();
  s->font = std::move(font.value());
  auto models = vision::loadPipelineModels(options.aimBasis, options.cnnWeights);
  if (!models) return models.error();
  auto pipeline = vision::VisionPipeline::open(options.backend, std::move(models.value()), params, options.seed * 7919u);
  if (!pipeline) return pipeline.error();
  s->pipeline = std::move(pipeline.value());

  auto source = capture::X11WindowSource::open(options.target, {options.display, options.useShm});
  if (!source) return source.error();
  s->source = std::move(source.value());
  input::XTestOptions xo;
  xo.display = options.display;
  xo.targetWindow = s->source->windowId();
  xo.panicKey = options.panicKey;
  auto sink = input::XTestKeySink::create(*keymap, xo);
  if (!sink) return sink.error();
  s->sink = std::move(sink.value());

  if (!options.recordPath.empty()) {
    // The first capture gives the frame size of the header.
    auto first = s->source->next(s->frame);
    if (!first) return first.error();
    if (!first.value()) return core::makeError(core::ErrorCode::BadInput, s->source->endReason());
    auto rec = record::RecordingWriter::create(options.recordPath,
                                               {game, options.seed, s->frame.width, s->frame.height, params.toToml()});
    if (!rec) return rec.error();
    s->rec = std::move(rec.value());
  }
  if (!options.hashLogPath.empty()) {
    s->hashLog.open(options.hashLogPath, std::ios::trunc);
    if (!s->hashLog) return core::makeError(core::ErrorCode::BadInput, options.hashLogPath + ": cannot write hash log");
  }
  State* st = s.get();
  s->sink->setListener([st](const core::KeyEvent& e) {
    if (e.down) st->keysDown.fetch_add(1, std::memory_order_relaxed);
    if (st->rec) st->rec->addKey(e);
  });
  s->startNs = core::monotonicNs();
  return std::unique_ptr<LiveRunner>(new LiveRunner(std::move(s)));
}

core::Result<bool> LiveRunner::step() {
  State& s = *m_state;
  if (!s.endReason.empty() || s.finished) return false;
  if (input::KeyGuard::stopRequested()) return s.end(input::KeyGuard::stopReason(), false);
  if (s.rec && s.rec->failed()) return s.end(s.rec->failure(), true);

  const int64_t c0 = core::monotonicNs();
  auto got = s.source->next(s.frame);
  if (!got) {  // unmapped or off-screen for now: wait a little and try again
    if (s.skippedCaptures++ == 0) core::logWarn(got.error().message, " (frames skipped until it recovers)");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return true;
  }
  const std::string& ended = s.source->endReason();
  if (!got.value()) return s.end(ended, ended.find("lost the connection") != std::string::npos);
  if (s.sink->autopilotStopped()) {
    // A lost server or a closed window ends the run with the same line whichever connection
    // (capture or key sink) noticed it first.
    const std::string why = s.sink->stopReason();
    if (why.find("lost the connection") != std::string::npos) return s.end(why, true);
    if (why.find(" was closed") != std::string::npos) return s.end(s.source->name() + " was closed", false);
    return s.end("autopilot stopped: " + why, false);
  }
  const int64_t c1 = core::monotonicNs();
  s.stats.captureMs.push_back(msSince(c0, c1));
  // The host's white count for the percept: counted by the capture's conversion pass.
  const uint32_t white = s.source->lastWhitePixels();
  const int64_t w1 = core::monotonicNs();

  auto bb = s.pipeline->run(s.frame, s.gaze, s.params);
  if (!bb) {
    s.sink->releaseAll();
    return bb.error();
  }
  const int64_t p1 = core::monotonicNs();
  s.stats.pipelineMs.push_back(msSince(w1, p1));
  const int32_t held = (s.sink->isDown(core::Key::Jump) ? 1 : 0) | (s.sink->isDown(core::Key::Dash) ? 2 : 0);
  const saccade_percept& percept = s.percept.build(*bb, s.frame, p1, held, white);
  const int64_t b1 = core::monotonicNs();
  s.stats.perceptMs.push_back(msSince(c1, w1) + msSince(p1, b1));
  if (auto st = s.plugin->tick(percept, s.action); !st) {
    s.sink->releaseAll();
    return st.error();
  }
  const int64_t a1 = core::monotonicNs();
  s.stats.agentMs.push_back(msSince(b1, a1));

  // Keys: the agent's logical actions; a HOLD is released by the sink's timer at its exact time.
  bool pressed = false;
  const saccade_action& a = s.action;
  for (uint32_t i = 0; i < a.key_count && i < SACCADE_MAX_KEY_EVENTS; ++i) {
    const auto& k = a.keys[i];
    if (k.action != SACCADE_ACTION_JUMP && k.action != SACCADE_ACTION_DASH) continue;
    const core::Key key = k.action == SACCADE_ACTION_JUMP ? core::Key::Jump : core::Key::Dash;
    core::Status st;
    if (k.op == SACCADE_KEY_PRESS) st = s.sink->press(key);
    else if (k.op == SACCADE_KEY_RELEASE) st = s.sink->release(key);
    else if (k.op == SACCADE_KEY_HOLD && k.duration_ns > 0) st = s.sink->hold(key, k.duration_ns);
    else continue;
    if (st && k.op != SACCADE_KEY_RELEASE) {
      pressed = true;
      if (s.stats.current) ++s.stats.current->jumps;
    }
  }
  // Restart: the agent asked once; the game may need the key again once its band accepts it.
  const int64_t now = core::monotonicNs();
  if (a.request_restart) s.restartWanted = true;
  if (!a.game_over) s.restartWanted = false;
  if (s.restartWanted && s.hasRestartKey && now >= s.nextRestartNs) {
    (void)s.sink->release(core::Key::Jump);
    if (s.sink->hold(core::Key::Restart, s.options.restartHoldNs)) pressed = true;
    s.nextRestartNs = now + s.options.restartRetryNs;
  }
  if (pressed) {
    const int64_t acked = core::monotonicNs();  // the sink XSyncs: the server has the key down
    s.stats.latencyMs.push_back(msSince(s.frame.tCaptureNs, acked));
    s.stats.keyOverheadMs.push_back(msSince(p1, acked));
    s.stats.keySendMs.push_back(msSince(a1, acked));
    s.stats.keyFrameAgentMs.push_back(msSince(c1, w1) + msSince(p1, a1));
    s.stats.latencyOverPipelineMs.push_back(msSince(s.frame.tCaptureNs, acked) - msSince(w1, p1));
    s.stats.keyFrameCaptureTailMs.push_back(msSince(s.frame.tCaptureNs, c1));
  }
  s.stats.keysSent = s.keysDown.load(std::memory_order_relaxed);

  const auto hud = vision::readHudNumber(s.frame, s.font);
  s.updateGames(a.game_over != 0, hud, s.frame.tCaptureNs);
  ++s.stats.frames;
  s.gaze = {a.next_gaze_x, a.next_gaze_y};

  if (s.rec) {
    nlohmann::json j{{"hud_m", hud ? nlohmann::json(*hud) : nlohmann::json(nullptr)},
                     {"game_over", a.game_over != 0},
                     {"objects", bb->objects.size()},
                     {"lines", bb->lines.size()},
                     {"edges", bb->edgeCount},
                     {"gaze", {bb->gaze.x, bb->gaze.y}},
                     {"pipeline_ms", s.stats.pipelineMs.back()},
                     {"keys", a.key_count}};
    s.rec->addPercept(s.frame.tCaptureNs, s.frame.index, j.dump());
    const uint32_t hash = s.hashLog ? core::fnv1a32(s.frame.rgba.data(), s.frame.rgba.size()) : 0;
    const int64_t index = s.frame.index, t = s.frame.tCaptureNs;
    if (s.rec->addFrame(std::move(s.frame))) {  // zero-copy: the frame gets a recycled buffer
      ++s.stats.recordedFrames;
      if (s.hashLog) {
        char line[64];
        std::snprintf(line, sizeof line, "%lld %lld %08x\n", static_cast<long long>(index), static_cast<long long>(t), hash);
        s.hashLog << line;
      }
    } else {
      ++s.stats.droppedFrames;
    }
  }
  s.stats.seconds = msSince(s.startNs, core::monotonicNs()) * 1e-3;
  return true;
}

core::Status LiveRunner::finish() {
  State& s = *m_state;
  if (s.finished) return {};
  s.finished = true;
  s.stats.seconds = msSince(s.startNs, core::monotonicNs()) * 1e-3;
  s.sink.reset();  // releases every key; its last events still reach the recording
  s.stats.keysSent = s.keysDown.load();
  s.hashLog.close();
  if (!s.rec) return {};
  const auto closed = s.rec->close();
  const auto ws = s.rec->stats();
  s.stats.droppedFrames = ws.droppedFrames;
  return closed;
}

void LiveRunner::setGameListener(std::function<void(const LiveGame&)> listener) { m_state->gameListener = std::move(listener); }
const LiveStats& LiveRunner::stats() const { return m_state->stats; }
const std::string& LiveRunner::endReason() const { return m_state->endReason; }
bool LiveRunner::endedOnFailure() const { return m_state->failure; }
std::string LiveRunner::describeSource() const { return m_state->source->describe(); }
std::string LiveRunner::deviceName() const { return m_state->pipeline->deviceName(); }

}  // namespace saccade::host
