// saccade-game: play a reference game in an X11 window (`rooftop`), run the headless evaluator
// (`eval`), the renderer benchmark (`bench`) or write frames as PPM images (`shot`). Bad options: one
// line, exit 2.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "Evaluate.h"
#include "rooftop/RooftopBaselines.h"
#include "rooftop/RooftopGame.h"
#include "tools/X11Play.h"

namespace {

using namespace saccade::games;

int runBench(int frames, uint64_t seed) {
  if (frames <= 0) { std::cerr << "saccade-game: --frames must be > 0\n"; return 2; }
  using Clock = std::chrono::steady_clock;
  std::vector<uint8_t> rgba(kFrameBytes);
  rooftop::RooftopGame game;
  rooftop::OraclePolicy policy;  // keeps the runner alive so the scene stays busy
  game.reset(seed);
  policy.reset(seed);
  // Record the oracle's key timeline first so the timed loop measures only step + render.
  std::vector<bool> keys;
  {
    rooftop::RooftopWorld w(seed);
    for (int i = 0; i < frames; ++i) { const bool j = !w.dead() && policy.act(w).jump; keys.push_back(j); w.step(j); }
  }
  uint64_t sink = 0;
  const auto t0 = Clock::now();
  for (int i = 0; i < frames; ++i) {
    game.step(GameKeys{keys[static_cast<size_t>(i)], false});
    game.render(rgba);
    sink += rgba[static_cast<size_t>(i) % rgba.size()];
  }
  const double renderS = std::chrono::duration<double>(Clock::now() - t0).count();
  rooftop::RooftopWorld w(seed);
  const auto t1 = Clock::now();
  for (int i = 0; i < frames; ++i) w.step(keys[static_cast<size_t>(i)]);
  const double simS = std::chrono::duration<double>(Clock::now() - t1).count();
  std::printf("bench: %d frames at %dx%d, seed %llu, one thread\n", frames, kFrameWidth, kFrameHeight,
              static_cast<unsigned long long>(seed));
  std::printf("rendered frames/s: %.0f (step + render + 2x scale)\n", frames / renderS);
  std::printf("sim-only steps/s: %.0f\n", frames / std::max(simS, 1e-9));
  if (sink == 1) std::printf(" ");
  return 0;
}

int runShot(uint64_t seed, int frame, const std::string& path, bool plain, const std::string& agent) {
  std::vector<uint8_t> rgba(kFrameBytes);
  rooftop::RooftopGame game(plain ? rooftop::RenderOptions::none() : rooftop::RenderOptions{});
  auto policy = rooftop::makePolicy(agent);
  if (!policy) { std::cerr << "saccade-game: unknown agent '" << agent << "'\n"; return 2; }
  game.reset(seed);
  policy->reset(seed);
  for (int i = 0; i < frame; ++i) game.step(GameKeys{policy->act(game.world()).jump, false});
  game.render(rgba);
  std::ofstream f(path, std::ios::binary);
  if (!f) { std::cerr << "saccade-game: cannot write " << path << "\n"; return 2; }
  f << "P6\n" << kFrameWidth << " " << kFrameHeight << "\n255\n";
  for (size_t i = 0; i < rgba.size(); i += 4) f.write(reinterpret_cast<const char*>(&rgba[i]), 3);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"saccade-game: reference games for Saccade"};
  app.require_subcommand(1);

  EvalOptions evalOptions;
  CLI::App* eval = app.add_subcommand("eval", "run N headless games with a baseline policy");
  addEvalOptions(*eval, evalOptions);

  PlayOptions play;
  CLI::App* rooftopCmd = app.add_subcommand("rooftop", "play rooftop in an X11 window (X or C jump, P pause)");
  rooftopCmd->add_option("--seed", play.seed, "level seed (64-bit unsigned)");
  rooftopCmd->add_flag("--no-distractors", play.noDistractors, "switch every distractor family off");
  rooftopCmd->add_flag("--verbose", play.verbose, "print jumps, deaths and restarts on stderr");

  int benchFrames = 3000;
  uint64_t benchSeed = 1;
  CLI::App* bench = app.add_subcommand("bench", "headless speed: rendered frames/s and sim steps/s");
  bench->add_option("--frames", benchFrames, "frames to render");
  bench->add_option("--seed", benchSeed, "level seed");

  uint64_t shotSeed = 1;
  int shotFrame = 600;
  std::string shotPath = "rooftop.ppm", shotAgent = "oracle";
  bool shotPlain = false;
  CLI::App* shot = app.add_subcommand("shot", "write one rendered frame as a PPM image");
  shot->add_option("--seed", shotSeed, "level seed");
  shot->add_option("--frame", shotFrame, "frames to play (with --agent) before the shot");
  shot->add_option("--agent", shotAgent, "random | oracle");
  shot->add_option("--out", shotPath, "output .ppm path");
  shot->add_flag("--no-distractors", shotPlain, "switch every distractor family off");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "saccade-game: " << e.what() << "\n";
    return 2;
  }
  if (*eval) return runEvalCli(evalOptions, std::cout, std::cerr);
  if (*bench) return runBench(benchFrames, benchSeed);
  if (*shot) return runShot(shotSeed, shotFrame, shotPath, shotPlain, shotAgent);
  if (*rooftopCmd) return playRooftop(play);
  return 2;
}
