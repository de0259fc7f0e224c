// Headless evaluator core: see Evaluate.h.
#include "Evaluate.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <nlohmann/json.hpp>
#include <thread>
#include <tuple>
#include <unistd.h>

#include "core/FileIO.h"
#include "rooftop/RooftopBaselines.h"
#include "rooftop/RooftopWorld.h"

namespace saccade::games {

namespace {
constexpr int64_t kMaxFrames = 60LL * 60 * 60 * 4;  // 4 h of game time: a guard, never reached
}

SeedSlice shardSlice(int games, int shard, int shards) {
  const auto bound = [&](int k) { return static_cast<int>(static_cast<int64_t>(games) * k / shards); };
  return {bound(shard - 1), bound(shard) - bound(shard - 1)};
}

core::Result<std::pair<int, int>> parseShard(const std::string& text) {
  const auto bad = [&] {
    return core::makeError(core::ErrorCode::Usage, "--shard: expected K/N with 1 <= K <= N, got '" + text + "'");
  };
  const size_t slash = text.find('/');
  if (slash == std::string::npos) return bad();
  try {
    size_t usedK = 0, usedN = 0;
    const int k = std::stoi(text.substr(0, slash), &usedK);
    const int n = std::stoi(text.substr(slash + 1), &usedN);
    if (usedK != slash || usedN != text.size() - slash - 1 || k < 1 || n < 1 || k > n) return bad();
    return std::pair{k, n};
  } catch (...) {
    return bad();
  }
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
  if (options.shards > options.games)
    return core::makeError(core::ErrorCode::Usage, "--shard: " + std::to_string(options.shards) +
                                                       " shards for only " + std::to_string(options.games) + " games");
  const SeedSlice slice = shardSlice(options.games, options.shard, options.shards);
  const uint64_t firstSeed = options.seed + static_cast<uint64_t>(slice.first);

  const size_t n = static_cast<size_t>(slice.count);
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
      auto r = play(firstSeed + i, workerIndex);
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
  const int threads = std::min<int>(options.jobs, slice.count);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& t : pool) t.join();
  if (failure) return *failure;

  return summarize(std::move(results));
}

core::Result<EvalSummary> summarize(std::vector<GameResult> perGame) {
  if (perGame.empty()) return core::makeError(core::ErrorCode::Usage, "no games to summarise");
  std::sort(perGame.begin(), perGame.end(), [](const GameResult& a, const GameResult& b) { return a.seed < b.seed; });
  EvalSummary s;
  s.perGame = std::move(perGame);
  const size_t n = s.perGame.size();
  std::vector<int> d;
  double sum = 0;
  for (const auto& r : s.perGame) {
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

std::string summaryJson(const EvalOptions& o, const EvalSummary& s) {
  nlohmann::json j;
  j["game"] = o.game;
  j["agent"] = o.agent;
  j["seed"] = o.seed;
  j["games_total"] = o.games;
  j["cap_m"] = o.capM;
  j["shard"] = std::to_string(o.shard) + "/" + std::to_string(o.shards);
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
  app.add_option_function<std::string>(
         "--shard",
         [&o](const std::string& text) {
           auto kn = parseShard(text);
           if (!kn) throw CLI::ValidationError("--shard", kn.error().message);
           std::tie(o.shard, o.shards) = kn.value();
         },
         "K/N: play only the K-th of N contiguous slices of the seeds (join the JSONs with saccade eval-merge)")
      ->type_name("K/N");
  app.add_option("--json", o.jsonPath, "write the JSON summary to this file");
}

void printSummary(std::ostream& out, const EvalSummary& s) {
  out << std::fixed << std::setprecision(1);
  out << "games " << s.perGame.size() << "  mean " << s.meanM << " m  median " << s.medianM
      << " m  min " << s.minM << " m  max " << s.maxM << " m\n";
  out << "deaths: wall " << s.wall << ", fall " << s.fall << ", bomb " << s.bomb << "; capped "
      << s.capped << "\n";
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
      << o.seed << ", cap " << o.capM << " m, jobs " << o.jobs;
  if (o.shards > 1) {
    const SeedSlice slice = shardSlice(o.games, o.shard, o.shards);
    out << ", shard " << o.shard << "/" << o.shards << ": seeds " << o.seed + static_cast<uint64_t>(slice.first)
        << ".." << o.seed + static_cast<uint64_t>(slice.first + slice.count - 1);
  }
  out << "\n";
  out << std::fixed << std::setprecision(1);
  auto summary = evaluate(o, play, [&](const GameResult& r, int done) {
    if (tty) err << "\r" << std::string(40, ' ') << "\r";
    out << "seed " << r.seed << "  distance " << r.distanceM << " m  cause " << r.cause
        << "  duration " << r.durationS << " s";
    for (const auto& [k, v] : r.metrics) out << "  " << k << " " << v;
    out << "\n" << std::flush;
    if (tty) err << "[" << done << "/" << shardSlice(o.games, o.shard, o.shards).count << " games done]" << std::flush;
  });
  if (tty) err << "\r" << std::string(40, ' ') << "\r" << std::flush;
  if (!summary.ok()) {
    err << "saccade: eval: " << summary.error().message << "\n";
    return core::exitCode(summary.error());
  }
  const EvalSummary& s = summary.value();
  printSummary(out, s);
  if (!o.jsonPath.empty()) {
    const std::string json = summaryJson(o, s);
    if (auto st = core::writeFileAtomic(o.jsonPath, (extendJson ? extendJson(s, json) : json) + "\n", "JSON file"); !st) {
      err << "saccade: eval: " << st.error().message << "\n";
      return core::exitCode(st.error());
    }
  }
  return 0;
}

}  // namespace saccade::games
