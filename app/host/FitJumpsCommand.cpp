// `saccade fit-jumps LOG [--out assets/rooftop/physics.toml]`: learns the jump physics from the
// agent's own perception log (agent/sdk/PerceptionLog.h, JumpFit.h) and writes the physics file
// the JumpPlanner reads; prints the fit and the thesis's correlations (press-height, speed-height).
#include <cstdio>
#include <iostream>

#include "core/Log.h"
#include "host/Command.h"
#include "sdk/JumpFit.h"

namespace saccade::host {

namespace {
struct FitJumpsOptions {
  std::string log;
  std::string out = "assets/rooftop/physics.toml";
  uint64_t seed = 1;
  int minFrames = 10;
  int curvatureOrder = 2;
};

int runFitJumps(const FitJumpsOptions& o) {
  namespace sdk = agent::sdk;
  auto log = sdk::readPerceptionLog(o.log);
  if (!log) return reportError(log.error());
  sdk::JumpFitParams params;
  params.seed = o.seed;
  params.minFrames = o.minFrames;
  params.curvatureOrder = o.curvatureOrder;
  auto fit = sdk::fitJumps(log.value(), params);
  if (!fit) return reportError(core::makeError(fit.error().code, o.log + ": " + fit.error().message));
  const sdk::JumpFitResult& r = fit.value();
  const sdk::JumpPhysics& p = r.physics;
  if (auto s = sdk::saveJumpPhysics(p, o.out); !s) return reportError(s.error());
  std::printf("fit-jumps: %zu frames, %zu jumps used, %d discarded (< %d frames or no landing)\n", log->size(),
              r.jumps.size(), r.discarded, o.minFrames);
  std::printf("  a(v) = %.6g v^2 + %.6g v + %.6g  px/s^2 (r speed-curvature %.3f)\n", p.a1, p.a2, p.a3,
              r.corrSpeedCurvature);
  std::printf("  apex = %.4g * press + %.4g px, press limit = min(%.3g s, %.4g * v)\n", p.heightPerPress,
              p.heightAtZeroPress, p.maxPressS, p.pressPerSpeed);
  std::printf("  correlation press-height %.1f%% (thesis 95%%), speed-height %.1f%% (thesis 97%%)\n",
              100.0 * p.corrPressHeight, 100.0 * p.corrSpeedHeight);
  std::printf("  descent capped at %.4g px/s (median of %d long falls%s)\n", p.maxFallPxPerS, r.fallJumps,
              r.fallJumps >= 3 ? "" : ": too few, the default kept");
  std::printf("wrote %s\n", o.out.c_str());
  return 0;
}
}  // namespace

void addFitJumpsCommand(CLI::App& root, CommandList& out) {
  auto o = std::make_shared<FitJumpsOptions>();
  auto* cmd = root.add_subcommand("fit-jumps", "Fit the jump physics (physics.toml) to a perception log");
  cmd->add_option("log", o->log, "Perception log written by the agent (agent/sdk/PerceptionLog.h)")->required();
  cmd->add_option("--out", o->out, "Physics file to write")->capture_default_str();
  cmd->add_option("--seed", o->seed, "RANSAC seed")->capture_default_str();
  cmd->add_option("--curvature-order", o->curvatureOrder,
                  "Highest power of v in a(v): 2 (thesis eq. 3), 1 (a line: safer beyond the logged speeds) or 0")
      ->check(CLI::Range(0, 2))
      ->capture_default_str();
  cmd->add_option("--min-frames", o->minFrames, "Discard jump sequences shorter than this")->capture_default_str()
      ->check(CLI::Range(4, 1000));
  out.push_back({cmd, [o]() -> int { return runFitJumps(*o); }});
}

}  // namespace saccade::host
