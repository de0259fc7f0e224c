// The main job: `saccade` with no subcommand opens the debugger (ui/DebuggerApp.h). Top-level
// options: --screenshot OUT.png --frames N, --backend, --agent, --seed, --preset, --set,
// --recording FILE.srec [--seek K], --window NAME, --all-overlays. With no DISPLAY and no --screenshot it plays a few games
// headless through HeadlessAgent and prints per-game scores (what `./run` shows on a server).
#include <cstdlib>
#include <iostream>

#include "core/Log.h"
#include "host/Command.h"
#include "host/HeadlessAgent.h"
#include "host/ParamOptions.h"
#include "host/Session.h"
#include "ui/DebuggerApp.h"
#include "vision/VisionParams.h"

namespace saccade::host {

namespace {

struct DebuggerCliOptions {
  std::string screenshot, backend = "vulkan", agent = "rooftop", recording, window;
  int frames = 120;
  int64_t seek = 0;
  uint64_t seed = 1;
  int headlessGames = 3;
  ParamOptions params;
};

int headlessAutoplay(const DebuggerCliOptions& o) {
  std::cout << "saccade: no DISPLAY: headless autoplay of " << o.headlessGames
            << " games (open the debugger with a display, or: xvfb-run -a ./run --screenshot shot.png)" << std::endl;
  core::ParamRegistry params;
  if (auto st = vision::declareVisionParams(params); !st) return reportError(st.error());
  auto plugin = AgentPlugin::load(o.agent, params, o.seed);
  if (!plugin) return reportError(plugin.error());
  if (auto st = o.params.apply(params); !st) return reportError(st.error());
  bool synthetic = false;
  auto models = loadModelsOrSynthetic("", "", o.seed, synthetic);
  if (!models) return reportError(models.error());
  if (synthetic) std::cout << "(synthetic models: assets/rooftop/aim_basis.bin and cnn.bin are missing)" << std::endl;
  auto backend = vision::parseBackend(o.backend);
  if (!backend) return reportError(backend.error());
  auto pipeline = vision::VisionPipeline::open(*backend, std::move(models.value()), params, o.seed);
  if (!pipeline) return reportError(pipeline.error());
  HeadlessOptions ho;
  int game = 0;
  ho.onProgress = [&game](double distanceM, double gameS) {
    std::cout << "game " << game << "  ... " << static_cast<int>(distanceM) << " m after " << static_cast<int>(gameS)
              << " s of play\n" << std::flush;
  };
  HeadlessAgent agent(std::move(pipeline.value()), std::move(plugin.value()), params, ho);
  for (int g = 0; g < o.headlessGames; ++g) {
    game = g + 1;
    const uint64_t seed = o.seed + static_cast<uint64_t>(g);
    auto r = agent.play(seed);
    if (!r) return reportError(r.error());
    std::cout << "game " << g + 1 << "  seed " << seed << "  " << r->distanceM << " m  (" << r->cause << ", "
              << r->durationS << " s)\n" << std::flush;
  }
  return 0;
}

}  // namespace

// Registers the top-level options on the root app and returns the runner for the no-subcommand case.
std::function<int()> addDebuggerOptions(CLI::App& root) {
  auto o = std::make_shared<DebuggerCliOptions>();
  auto all = std::make_shared<bool>(false);
  root.add_option("--screenshot", o->screenshot, "Run the debugger for --frames frames, save the window as PNG, exit");
  root.add_option("--frames", o->frames, "UI frames before --screenshot is taken")->check(CLI::PositiveNumber);
  auto* backendOpt = root.add_option("--backend", o->backend, "Vision backend: vulkan (default; the headless autoplay: cpu) or cpu")
                         ->check(CLI::IsMember({"vulkan", "cpu"}));
  root.add_option("--agent", o->agent, "Agent plugin name or path (default rooftop)");
  root.add_option("--seed", o->seed, "Seed of the built-in game and the pipeline");
  auto* rec = root.add_option("--recording", o->recording, "Open a .srec recording (saccade record, dump-frames) instead of the game");
  root.add_option("--window", o->window, "Play a live X11 window (first visible title containing NAME) through XTest")
      ->excludes(rec);
  root.add_option("--seek", o->seek, "With --recording: start on this frame (0-based position)")->needs(rec)
      ->check(CLI::NonNegativeNumber);
  root.add_option("--headless-games", o->headlessGames, "Games of the no-DISPLAY autoplay")->check(CLI::PositiveNumber);
  auto view = std::make_shared<std::string>("frame");
  root.add_option("--view", *view, "Initial Frame view tab")
      ->check(CLI::IsMember({"frame", "fovea", "edges", "hough", "saliency", "patches"}));
  root.add_flag("--all-overlays", *all, "Start with every overlay layer on (benchmarks)");
  o->params.addTo(root);
  return [o, all, backendOpt, view]() -> int {
    const char* display = std::getenv("DISPLAY");
    if (o->screenshot.empty() && (display == nullptr || *display == '\0')) {
      DebuggerCliOptions h = *o;
      if (backendOpt->count() == 0) h.backend = "cpu";  // faster than lavapipe for whole games
      return headlessAutoplay(h);
    }
    ui::DebuggerOptions d;
    auto backend = vision::parseBackend(o->backend);
    if (!backend) return reportError(backend.error());
    d.session.backend = *backend;
    d.session.agent = o->agent;
    d.session.seed = o->seed;
    d.preset = o->params.preset;
    d.sets = o->params.sets;
    d.screenshot = o->screenshot;
    d.frames = o->frames;
    d.recording = o->recording;
    d.window = o->window;
    d.seek = o->seek;
    d.allOverlays = *all;
    const char* views[] = {"frame", "fovea", "edges", "hough", "saliency", "patches"};
    for (int i = 0; i < 6; ++i)
      if (*view == views[i]) d.view = i;
    return ui::runDebugger(d);
  };
}

}  // namespace saccade::host
