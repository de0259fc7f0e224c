// `saccade live --window NAME --agent rooftop [--seconds T] [--record FILE] [--json FILE]`: headless
// autoplay of a game in a real X11 window (LiveRunner.h): one line per game with the distance read
// from the screen, then a summary with capture time, pipeline time and capture-to-key latency.
// Ends after --seconds, on Ctrl-C/SIGTERM (keys released, recording closed), when the window closes,
// on focus loss or the panic key (F12).
#include <algorithm>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "core/Log.h"
#include "host/CaptureTargetOptions.h"
#include "host/Command.h"
#include "host/LiveRunner.h"
#include "host/ParamOptions.h"
#include "input/KeyGuard.h"

namespace saccade::host {

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double p90(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() * 9 / 10];
}

nlohmann::json gameJson(const LiveGame& g) {
  auto opt = [](const std::optional<int>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  return {{"game", g.index}, {"distance_m", opt(g.distanceM)}, {"start_m", opt(g.startM)},
          {"duration_s", g.durationS}, {"jumps", g.jumps}, {"game_over_seen", g.gameOverSeen}};
}

std::string metres(const std::optional<int>& v) { return v ? std::to_string(*v) + " m" : std::string("? m (HUD unread)"); }

}  // namespace

void addLiveCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("live", "Autoplay a game in an X11 window: capture, vision, agent, XTest keys");
  struct Opts {
    CaptureTargetOptions target;
    LiveOptions live;
    ParamOptions params;
    std::string backend = "cpu", json;
    double seconds = 0;
    bool noShm = false;
  };
  auto o = std::make_shared<Opts>();
  o->target.addTo(*cmd);
  cmd->add_option("--agent", o->live.agent, "Agent plugin: rooftop or PATH.so (default rooftop)");
  cmd->add_option("--seconds", o->seconds, "Stop after this many seconds (default: until stopped)")->check(CLI::PositiveNumber);
  cmd->add_option("--record", o->live.recordPath, "Record frames, keys and percepts to this .srec file");
  cmd->add_option("--hash-log", o->live.hashLogPath, "Write 'index t_capture_ns fnv1a32' per recorded frame (replay checks)");
  cmd->add_option("--json", o->json, "Write the results as JSON");
  cmd->add_option("--backend", o->backend, "Vision backend: cpu (default) or vulkan")->check(CLI::IsMember({"vulkan", "cpu"}));
  cmd->add_option("--keymap", o->live.keymapPath, "Keymap TOML (default: assets/keymaps/<game>.toml)");
  cmd->add_option("--hud-font", o->live.hudFontPath, "HUD font (default: assets/<game>/hud_font.txt)");
  cmd->add_option("--panic-key", o->live.panicKey, "Keysym that stops the autopilot (default F12; '' none)");
  cmd->add_option("--seed", o->live.seed, "Agent and sampling seed (default 1)");
  cmd->add_option("--aim-basis", o->live.aimBasis, "AIM basis file (default: the shipped rooftop basis)");
  cmd->add_option("--cnn-weights", o->live.cnnWeights, "CNN weights file (default: the shipped rooftop weights)");
  cmd->add_flag("--no-shm", o->noShm, "Capture with XGetImage instead of MIT-SHM");
  o->params.addTo(*cmd);
  out.push_back({cmd, [o]() -> int {
    auto target = o->target.target();
    if (!target) return reportError(target.error());
    auto backend = vision::parseBackend(o->backend);
    if (!backend) return reportError(backend.error());
    o->live.target = target.value();
    o->live.display = o->target.display;
    o->live.useShm = !o->noShm;
    o->live.backend = backend.value();
    core::ParamRegistry params;
    auto runner = LiveRunner::create(o->live, params, o->params.preset, o->params.sets);
    if (!runner) return reportError(runner.error());
    LiveRunner& live = *runner.value();
    // Ctrl-C/SIGTERM: keys are released at once by the guard, then the loop ends normally.
    input::KeyGuard::setCooperative(true);
    live.setGameListener([](const LiveGame& g) {
      std::printf("game %d: %s%s, %.1f s, %d jumps%s\n", g.index, metres(g.distanceM).c_str(),
                  g.startM && *g.startM > 0 ? (" (joined at " + std::to_string(*g.startM) + " m)").c_str() : "",
                  g.durationS, g.jumps, g.gameOverSeen ? "" : " (no game-over screen seen: the number reset)");
      std::fflush(stdout);
    });
    std::printf("live: %s, agent %s, %s backend on %s (Ctrl-C or F12 stops)\n", live.describeSource().c_str(),
                o->live.agent.c_str(), o->backend.c_str(), live.deviceName().c_str());
    std::fflush(stdout);

    int rc = 0;
    for (;;) {
      if (o->seconds > 0 && live.stats().seconds >= o->seconds) break;
      auto more = live.step();
      if (!more) {
        core::logError(more.error().message);
        rc = core::exitCode(more.error());
        break;
      }
      if (!more.value()) break;
    }
    const auto closed = live.finish();
    if (!live.endReason().empty()) {
      if (live.endedOnFailure()) {
        core::logError(live.endReason());
        rc = 1;
      } else {
        core::logInfo(live.endReason(), ": live run ended");
      }
    }
    if (!closed) {  // a recording failure that ended the run was reported above
      if (closed.error().message != live.endReason()) core::logError(closed.error().message);
      rc = 1;
    }
    const LiveStats& s = live.stats();
    double sum = 0;
    int read = 0;
    for (const auto& g : s.games)
      if (g.distanceM) { sum += *g.distanceM; ++read; }
    const double captureMed = median(s.captureMs), pipeMed = median(s.pipelineMs), agentMed = median(s.agentMs),
                 perceptMed = median(s.perceptMs), sendMed = median(s.keySendMs), latencyMed = median(s.latencyMs),
                 overheadMed = median(s.keyOverheadMs), overPipeMed = median(s.latencyOverPipelineMs),
                 keyAgentMed = median(s.keyFrameAgentMs), keyTailMed = median(s.keyFrameCaptureTailMs);
    std::printf("live: %zu games finished, mean %.1f m (read from the screen)%s; %lld frames in %.1f s (%.1f fps)\n",
                s.games.size(), read ? sum / read : 0.0,
                s.current ? (", game " + std::to_string(s.current->index) + " unfinished at " + metres(s.current->distanceM)).c_str() : "",
                static_cast<long long>(s.frames), s.seconds, s.seconds > 0 ? double(s.frames) / s.seconds : 0.0);
    std::printf("live: capture median %.3f ms (p90 %.3f), pipeline median %.2f ms, percept %.3f ms, agent %.3f ms, "
                "capture-to-key latency median %.2f ms (p90 %.2f, %zu frames with a key; pipeline done to key "
                "acknowledged median %.3f ms; on those frames white count + percept + tick %.3f ms, key send %.3f ms; latency minus the frame's own pipeline "
                "time median %.3f ms, target <= 1 ms: %s; capture after its timestamp on those frames %.3f ms), "
                "%lld keys sent\n",
                captureMed, p90(s.captureMs), pipeMed, perceptMed, agentMed, latencyMed, p90(s.latencyMs),
                s.latencyMs.size(), overheadMed, keyAgentMed, sendMed, overPipeMed,
                s.latencyMs.empty() ? "no key" : overPipeMed <= 1.0 ? "met" : "NOT met", keyTailMed,
                static_cast<long long>(s.keysSent));
    if (!o->live.recordPath.empty())
      std::printf("live: recorded %lld frames to %s (%lld dropped)\n", static_cast<long long>(s.recordedFrames),
                  o->live.recordPath.c_str(), static_cast<long long>(s.droppedFrames));
    if (!o->json.empty()) {
      nlohmann::json per = nlohmann::json::array();
      for (const auto& g : s.games) per.push_back(gameJson(g));
      nlohmann::json j{{"source", live.describeSource()}, {"agent", o->live.agent}, {"backend", o->backend},
                       {"device", live.deviceName()}, {"games", s.games.size()}, {"per_game", per},
                       {"mean_m", read ? sum / read : 0.0}, {"unfinished", s.current ? gameJson(*s.current) : nlohmann::json(nullptr)},
                       {"frames", s.frames}, {"seconds", s.seconds},
                       {"capture_ms_median", captureMed}, {"capture_ms_p90", p90(s.captureMs)},
                       {"pipeline_ms_median", pipeMed}, {"agent_ms_median", agentMed},
                       {"latency_ms_median", latencyMed}, {"latency_ms_p90", p90(s.latencyMs)},
                       {"percept_ms_median", perceptMed}, {"key_send_ms_median", sendMed},
                       {"key_frame_agent_ms_median", keyAgentMed},
                       {"key_overhead_ms_median", overheadMed}, {"latency_over_pipeline_ms_median", overPipeMed},
                       {"key_frame_capture_tail_ms_median", keyTailMed},
                       {"keys_sent", s.keysSent}, {"recorded_frames", s.recordedFrames},
                       {"dropped_frames", s.droppedFrames}, {"ended", live.endReason()}};
      if (auto st = writeJsonFile(o->json, j.dump(2)); !st) return reportError(st.error());
    }
    return rc;
  }});
}

}  // namespace saccade::host
