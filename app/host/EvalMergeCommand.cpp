// `saccade eval-merge A.json B.json ... [--json OUT] [--allow-partial]`: joins the JSON results of
// sharded `saccade eval --shard K/N` runs (a cluster sweep through GNU parallel or a Slurm array,
// docs/cluster.md) into the document one run over all the seeds would have written, and prints its
// summary. The shards must describe the same evaluation (game, agent, first seed, games, cap, and
// for vision agents backend and frame time); every seed must appear exactly once, and all of them
// must be there unless --allow-partial.
#include <algorithm>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "Evaluate.h"
#include "host/Command.h"
#include "host/EvalReport.h"

namespace saccade::host {

namespace {

using nlohmann::json;

struct Shard {
  std::string path;
  json doc;
};

core::Result<Shard> readShard(const std::string& path) {
  std::ifstream f(path);
  if (!f) return core::makeError(core::ErrorCode::BadInput, path + ": cannot open eval JSON");
  Shard s{path, json::parse(f, nullptr, false)};
  if (s.doc.is_discarded() || !s.doc.is_object())
    return core::makeError(core::ErrorCode::BadInput, path + ": not a JSON document");
  for (const char* key : {"game", "agent", "seed", "games_total", "cap_m", "per_game"})
    if (!s.doc.contains(key))
      return core::makeError(core::ErrorCode::BadInput,
                             path + ": not a saccade eval result (no '" + key + "'; written by an older saccade?)");
  const json& d = s.doc;
  if (!d["per_game"].is_array() || !d["seed"].is_number_unsigned() || !d["games_total"].is_number_integer() ||
      d["games_total"].get<int64_t>() < 1 || !d["game"].is_string() || !d["agent"].is_string() || !d["cap_m"].is_number())
    return core::makeError(core::ErrorCode::BadInput, path + ": malformed eval result");
  if (d.contains("press_histogram_20ms")) {
    const json& h = d["press_histogram_20ms"];
    if (!h.is_array() || h.size() != static_cast<size_t>(kPressBins) ||
        !std::all_of(h.begin(), h.end(), [](const json& v) { return v.is_number_integer(); }))
      return core::makeError(core::ErrorCode::BadInput,
                             path + ": press_histogram_20ms needs " + std::to_string(kPressBins) + " integer bins");
  }
  return s;
}

core::Result<games::GameResult> readGame(const Shard& s, const json& g) {
  const auto bad = [&](const std::string& what) {
    return core::makeError(core::ErrorCode::BadInput, s.path + ": per_game entry " + g.dump() + ": " + what);
  };
  if (!g.is_object() || !g.contains("seed") || !g["seed"].is_number_unsigned() || !g.contains("distance_m") ||
      !g["distance_m"].is_number_integer() || !g.contains("cause") || !g["cause"].is_string() ||
      !g.contains("duration_s") || !g["duration_s"].is_number())
    return bad("needs seed, distance_m, cause and duration_s");
  games::GameResult r;
  r.seed = g["seed"].get<uint64_t>();
  r.distanceM = g["distance_m"].get<int>();
  r.cause = g["cause"].get<std::string>();
  r.durationS = g["duration_s"].get<double>();
  for (const auto& [k, v] : g.items()) {
    if (k == "seed" || k == "distance_m" || k == "cause" || k == "duration_s") continue;
    if (!v.is_number()) return bad("'" + k + "' is not a number");
    r.metrics.emplace_back(k, v.get<double>());
  }
  return r;
}

// The keys that define an evaluation: shards that differ in one are not parts of the same sweep.
core::Status sameEvaluation(const Shard& a, const Shard& b) {
  for (const char* key : {"game", "agent", "seed", "games_total", "cap_m", "backend", "frame_ms"}) {
    const json none;
    const json& va = a.doc.contains(key) ? a.doc[key] : none;
    const json& vb = b.doc.contains(key) ? b.doc[key] : none;
    if (va != vb)
      return core::makeError(core::ErrorCode::BadInput, a.path + " and " + b.path + " are not the same evaluation: '" +
                                                            key + "' is " + va.dump() + " vs " + vb.dump());
  }
  return {};
}

int runMerge(const std::vector<std::string>& paths, const std::string& out, bool allowPartial) {
  std::vector<Shard> shards;
  for (const auto& p : paths) {
    auto s = readShard(p);
    if (!s) return reportError(s.error());
    if (!shards.empty())
      if (auto st = sameEvaluation(shards.front(), s.value()); !st) return reportError(st.error());
    shards.push_back(std::move(s.value()));
  }
  const json& head = shards.front().doc;
  const uint64_t first = head["seed"].get<uint64_t>();
  const int total = head["games_total"].get<int>();
  std::map<uint64_t, std::string> seen;  // seed -> file
  std::vector<games::GameResult> games;
  std::vector<int> hist(kPressBins, 0);
  const bool vision = head.contains("press_histogram_20ms");
  for (const auto& s : shards) {
    for (const auto& g : s.doc["per_game"]) {
      auto r = readGame(s, g);
      if (!r) return reportError(r.error());
      if (r.value().seed < first || r.value().seed >= first + static_cast<uint64_t>(total))
        return reportError(core::makeError(core::ErrorCode::BadInput, s.path + ": seed " + std::to_string(r.value().seed) +
                                                                          " is outside the evaluation's seeds"));
      if (auto [it, fresh] = seen.emplace(r.value().seed, s.path); !fresh)
        return reportError(core::makeError(core::ErrorCode::BadInput, "seed " + std::to_string(r.value().seed) +
                                                                          " appears in " + it->second + " and " + s.path));
      games.push_back(std::move(r.value()));
    }
    if (vision) {
      if (!s.doc.contains("press_histogram_20ms"))
        return reportError(core::makeError(core::ErrorCode::BadInput, s.path + ": no press_histogram_20ms (the other shards have one)"));
      const json& h = s.doc["press_histogram_20ms"];
      for (size_t i = 0; i < hist.size(); ++i) hist[i] += h[i].get<int>();
    }
  }
  const int missing = total - static_cast<int>(games.size());
  if (missing > 0 && !allowPartial) {
    uint64_t firstMissing = first;
    while (seen.count(firstMissing)) ++firstMissing;
    return reportError(core::makeError(core::ErrorCode::BadInput,
                                       std::to_string(missing) + " of " + std::to_string(total) +
                                           " games missing (first: seed " + std::to_string(firstMissing) +
                                           "); pass every shard, or --allow-partial"));
  }
  auto summary = games::summarize(std::move(games));
  if (!summary) return reportError(summary.error());

  games::EvalOptions o;
  o.game = head["game"].get<std::string>();
  o.agent = head["agent"].get<std::string>();
  o.seed = first;
  o.games = total;
  o.capM = head["cap_m"].get<double>();
  std::cout << "eval-merge: " << shards.size() << " files, " << summary.value().perGame.size() << " of " << total
            << " games (game " << o.game << ", agent " << o.agent << ", seeds " << first << ".."
            << first + static_cast<uint64_t>(total) - 1 << ")\n";
  games::printSummary(std::cout, summary.value());
  if (!out.empty()) {
    std::string text = games::summaryJson(o, summary.value());
    if (vision)
      text = visionEvalJson(summary.value(), text, hist, head.value("backend", ""), head.value("frame_ms", ""));
    if (auto st = writeJsonFile(out, text); !st) return reportError(st.error());
  }
  return 0;
}

}  // namespace

void addEvalMergeCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("eval-merge", "Join the JSON results of sharded eval runs (--shard K/N) into one");
  auto paths = std::make_shared<std::vector<std::string>>();
  auto outPath = std::make_shared<std::string>();
  auto partial = std::make_shared<bool>(false);
  cmd->add_option("files", *paths, "eval JSON files (saccade eval --json), one per shard")->required();
  cmd->add_option("--json", *outPath, "write the merged JSON result to this file");
  cmd->add_flag("--allow-partial", *partial, "merge even when some seeds are missing (a sweep still running)");
  out.push_back({cmd, [paths, outPath, partial] { return runMerge(*paths, *outPath, *partial); }});
}

}  // namespace saccade::host
