// Headless evaluator core: runs N games of a reference game with a baseline policy (seeds S, S+1, ...),
// collects per-game results and the summary, writes the JSON. `saccade eval` and `saccade-game eval`
// only parse options (addEvalOptions) and call runEvalCli. Results do not depend on --jobs.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "core/Result.h"

namespace CLI { class App; }

namespace saccade::games {

struct EvalOptions {
  std::string game = "rooftop";
  std::string agent = "random";   // random | oracle
  int games = 100;
  uint64_t seed = 1;
  double capM = 50000;            // a game reaching this distance ends, counted as capped
  int jobs = 1;                   // worker threads
  std::string jsonPath;           // empty = no JSON file
  // --shard K/N: this run plays the K-th (1-based) of N contiguous slices of the seed range
  // [seed, seed + games), so N runs on a cluster cover it exactly once (saccade eval-merge joins them).
  int shard = 1, shards = 1;
};

// The contiguous slice of the `games` seeds that shard k of n plays: [first, first + count).
struct SeedSlice { int first = 0, count = 0; };
SeedSlice shardSlice(int games, int shard, int shards);
// Parses "K/N" (1 <= K <= N); Usage error otherwise.
core::Result<std::pair<int, int>> parseShard(const std::string& text);

struct GameResult {
  uint64_t seed = 0;
  int distanceM = 0;
  std::string cause;              // wall | fall | bomb | capped
  double durationS = 0;           // game time, s
  // Extra per-game figures a player reports (vision agent: jumps, press times, detection rates).
  std::vector<std::pair<std::string, double>> metrics;
};

// Plays the game of `seed` on worker thread `worker` (0..jobs-1) and returns its result.
using PlayFn = std::function<core::Result<GameResult>(uint64_t seed, int worker)>;

struct EvalSummary {
  std::vector<GameResult> perGame;  // in seed order
  double meanM = 0, medianM = 0;
  int minM = 0, maxM = 0;
  int wall = 0, fall = 0, bomb = 0, capped = 0;
};

// Plays one headless game (no rendering) and returns its result.
core::Result<GameResult> playGame(const EvalOptions& options, uint64_t seed);
// The baselines' player (options.agent: random | oracle); Usage error for unknown names.
core::Result<PlayFn> baselinePlayer(const EvalOptions& options);
// Plays this shard's games with `play`; onResult is called (serialised, in seed order) as each result
// becomes final. The first failing game's error is returned.
core::Result<EvalSummary> evaluate(const EvalOptions& options, const PlayFn& play,
                                   const std::function<void(const GameResult&, int done)>& onResult);
// Summary statistics of per-game results (sorted by seed here); Usage error when empty.
core::Result<EvalSummary> summarize(std::vector<GameResult> perGame);
// The JSON document of a run: the options that define it (game, agent, seed, games, cap_m, shard)
// and the summary. `saccade eval-merge` reads it back (host/EvalMergeCommand.cpp).
std::string summaryJson(const EvalOptions& options, const EvalSummary& summary);
// The two summary lines (distances, death causes) that eval and eval-merge print.
void printSummary(std::ostream& out, const EvalSummary& summary);

// CLI glue shared by `saccade eval` and `saccade-game eval`.
void addEvalOptions(CLI::App& app, EvalOptions& options);
// Validates, runs, prints one line per game + the summary to out, progress to err; returns the exit
// code. `play` defaults to the baselines; `extendJson` may add fields to the JSON summary text.
int runEvalCli(const EvalOptions& options, std::ostream& out, std::ostream& err, PlayFn play = {},
               const std::function<std::string(const EvalSummary&, const std::string& json)>& extendJson = {});

}  // namespace saccade::games
