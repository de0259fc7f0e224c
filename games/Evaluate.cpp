// Headless evaluator core: see Evaluate.h.
#include "Evaluate.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <nlohmann/json.hpp>
#include <thread>
#include <unistd.h>

#include "rooftop/RooftopBaselines.h"
#include "rooftop/RooftopWorld.h"

namespace saccade::games {

namespace {
constexpr int64_t kMaxFrames = 60LL * 60 * 60 * 4;  // 4 h of game time: a guard, never reached
}

core::Result<GameResult> playGame(const EvalOptions& options, uint64_t seed) {
  using namespace rooftop;
  if (options.game != "rooftop")
    return core::makeError(core::ErrorCode::Usage, "unknown game '" + options.game + "' (known: rooftop)");
  auto policy = makePolicy(options.agent);
  if (!policy)
    return core::makeError(core::ErrorCode::Usage,
                           "unknown agent '" + options.agent + "' (known: random, oracle)");
  RooftopWorld world(seed);
  policy->reset(seed);
  GameResult r;
  r.seed = seed;
  const int capM = static_cast<int>(options.capM);
  while (!world.dead() && world.distanceM() < capM && world.frame() < kMaxFrames) {
    world.step(policy->act(world).jump);
  }
  r.distanceM = std::min(world.distanceM(), capM);
  r.cause = world.dead() ? toString(world.runner().cause) : "capped";
  r.durationS = world.time();
  return r;
}

core::Result<PlayFn> baselinePlayer(const EvalOptions& options) {
  SACCADE_TRY(playGame(EvalOptions{options.game, options.agent, 1, 0, 1, 1, {}}, 0));  // validates names
  return PlayFn([options](uint64_t seed, int) { return playGame(options, seed); });
}

core::Result<EvalSummary> evaluate(const EvalOptions& options, const PlayFn& play,
                                   const std::function<void(const GameResult&, int done)>& onResult) {
  if (options.games <= 0) return core::makeError(core::ErrorCode::Usage, "--games must be > 0");
  if (options.jobs <= 0) return core::makeError(core::ErrorCode::Usage, "--jobs must be > 0");
  if (!(options.capM > 0)) return core::makeError(core::ErrorCode::Usage, "--cap-m must be > 0");

  const size_t n = static_cast<size_t>(options.games);
  std::vector<GameResult> results(n);
  std::vector<bool> ready(n, false);
  std::atomic<size_t> nextGame{0};
  std::mutex mutex;
  size_t nextToReport = 0;
  int done = 0;
  std::optional<core::Error> failure;
  auto worker = [&](int workerIndex) {
    for (;;) {
      const size_t i = nextGame.fetch_add(1);
      if (i >= n) return;
      auto r = play(options.seed + i, workerIndex);
      std::lock_guard lock(mutex);
      if (!r.ok()) {
        if (!failure) failure = r.error();
        nextGame.store(n);  // stop handing out games
        return;
      }
      results[i] = r.value();
      ready[i] = true;
      ++done;
      while (nextToReport < n && ready[nextToReport]) {
        if (onResult) onResult(results[nextToReport], done);
        ++nextToReport;
      }
    }
  };
  const int threads = std::min<int>(options.jobs, options.games);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& t : pool) t.join();
  if (failure) return *failure;

  EvalSummary s;
  s.perGame = results;
  std::vector<int> d;
  double sum = 0;
  for (const auto& r : results) {
    d.push_back(r.distanceM);
    sum += r.distanceM;
    if (r.cause == "wall") ++s.wall;
    else if (r.cause == "fall") ++s.fall;
    else if (r.cause == "bomb") ++s.bomb;
    else ++s.capped;
  }
  std::sort(d.begin(), d.end());
  s.meanM = sum / static_cast<double>(n);
  s.medianM = n % 2 ? d[n / 2] : 0.5 * (d[n / 2 - 1] + d[n / 2]);
  s.minM = d.front();
  s.maxM = d.back();
  return s;
}

std::string summaryJson(const EvalSummary& s) {
  nlohmann::json j;
  j["games"] = s.perGame.size();
  j["mean_m"] = s.meanM;
  j["median_m"] = s.medianM;
  j["min_m"] = s.minM;
  j["max_m"] = s.maxM;
  j["deaths"] = {{"wall", s.wall}, {"fall", s.fall}, {"bomb", s.bomb}};
  j["capped"] = s.capped;
  j["per_game"] = nlohmann::json::array();
  for (const auto& r : s.perGame) {
    nlohmann::json g{{"seed", r.seed}, {"distance_m", r.distanceM}, {"cause", r.cause}, {"duration_s", r.durationS}};
    for (const auto& [k, v] : r.metrics) g[k] = v;
    j["per_game"].push_back(g);
  }
  return j.dump(2);
}

void addEvalOptions(CLI::App& app, EvalOptions& o) {
  app.add_option("--game", o.game, "reference game (rooftop)");
  app.add_option("--agent", o.agent, "policy: random | oracle")->required();
  app.add_option("--games", o.games, "number of games (seeds S, S+1, ...)");
  app.add_option("--seed", o.seed, "first seed (64-bit unsigned)");
  app.add_option("--cap-m", o.capM, "end a game at this distance, counted as capped (m)");
  app.add_option("--jobs", o.jobs, "worker threads (results do not depend on it)");
  app.add_option("--json", o.jsonPath, "write the JSON summary to this file");
}

int runEvalCli(const EvalOptions& o, std::ostream& out, std::ostream& err, PlayFn play,
               const std::function<std::string(const EvalSummary&, const std::string& json)>& extendJson) {
  const bool tty = isatty(STDERR_FILENO) != 0;
  if (!play) {
    auto baseline = baselinePlayer(o);
    if (!baseline.ok()) {
      err << "saccade: eval: " << baseline.error().message << "\n";
      return core::exitCode(baseline.error());
    }
    play = baseline.value();
  }
  if (o.games <= 0 || o.jobs <= 0 || !(o.capM > 0)) {
    err << "saccade: eval: --games, --jobs and --cap-m must be > 0\n";
    return 2;
  }
  out << "eval: game " << o.game << ", agent " << o.agent << ", " << o.games << " games from seed "
      << o.seed << ", cap " << o.capM << " m, jobs " << o.jobs << "\n";
  out << std::fixed << std::setprecision(1);
  auto summary = evaluate(o, play, [&](const GameResult& r, int done) {
    if (tty) err << "\r" << std::string(40, ' ') << "\r";
    out << "seed " << r.seed << "  distance " << r.distanceM << " m  cause " << r.cause
        << "  duration " << r.durationS << " s";
    for (const auto& [k, v] : r.metrics) out << "  " << k << " " << v;
    out << "\n" << std::flush;
    if (tty) err << "[" << done << "/" << o.games << " games done]" << std::flush;
  });
  if (tty) err << "\r" << std::string(40, ' ') << "\r" << std::flush;
  if (!summary.ok()) {
    err << "saccade: eval: " << summary.error().message << "\n";
    return core::exitCode(summary.error());
  }
  const EvalSummary& s = summary.value();
  out << "games " << s.perGame.size() << "  mean " << s.meanM << " m  median " << s.medianM
      << " m  min " << s.minM << " m  max " << s.maxM << " m\n";
  out << "deaths: wall " << s.wall << ", fall " << s.fall << ", bomb " << s.bomb << "; capped "
      << s.capped << "\n";
  if (!o.jsonPath.empty()) {
    std::ofstream f(o.jsonPath);
    if (!f) {
      err << "saccade: eval: cannot write " << o.jsonPath << "\n";
      return 2;
    }
    const std::string json = summaryJson(s);
    f << (extendJson ? extendJson(s, json) : json) << "\n";
  }
  return 0;
}

}  // namespace saccade::games
