// `saccade eval --game rooftop --agent random|oracle|rooftop|PATH.so ...`: headless evaluation over
// seeded games, one line per game and a summary (games/Evaluate.h). The baselines play from game
// state; any other agent is a plugin that plays from pixels through the vision pipeline under the
// headless timing model (HeadlessAgent.h).
#include <cstdio>
#include <iostream>
#include <mutex>

#include <nlohmann/json.hpp>

#include "Evaluate.h"
#include "core/Log.h"
#include "host/Command.h"
#include "host/EvalReport.h"
#include "host/HeadlessAgent.h"
#include "host/ParamOptions.h"
#include "vision/VisionParams.h"

namespace saccade::host {

namespace {

struct VisionEvalOptions {
  std::string backend = "cpu";
  std::string frameMs = "12";
  std::string aimBasis, cnnWeights, trace;
  std::string vision = "full";
  ParamOptions params;
};

struct Worker {
  core::ParamRegistry params;
  std::unique_ptr<HeadlessAgent> agent;
};

core::Status makeWorker(Worker& w, const games::EvalOptions& eo, const VisionEvalOptions& vo, int index,
                        const vision::PipelineModels& models) {
  SACCADE_TRY(vision::declareVisionParams(w.params));
  auto plugin = AgentPlugin::load(eo.agent, w.params, eo.seed);
  if (!plugin) return plugin.error();
  SACCADE_TRY(vo.params.apply(w.params));
  auto backend = vision::parseBackend(vo.backend);
  if (!backend) return backend.error();
  auto pipeline = vision::VisionPipeline::open(*backend, models, w.params, eo.seed * 7919u + static_cast<uint64_t>(index));
  if (!pipeline) return pipeline.error();
  HeadlessOptions ho;
  ho.capM = eo.capM;
  ho.tracePath = vo.trace;
  ho.runPipeline = vo.vision == "full";
  ho.frameMs = vo.frameMs == "measured" ? 0.0 : std::stod(vo.frameMs);
  w.agent = std::make_unique<HeadlessAgent>(std::move(pipeline.value()), std::move(plugin.value()), w.params, ho);
  return {};
}

}  // namespace

void addEvalCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("eval", "Play N seeded games headless and print distances and death causes");
  auto o = std::make_shared<games::EvalOptions>();
  auto v = std::make_shared<VisionEvalOptions>();
  games::addEvalOptions(*cmd, *o);
  cmd->get_option("--agent")->description("random | oracle (baselines) | rooftop | PATH.so (vision agent plugin)");
  cmd->add_option("--backend", v->backend, "Vision backend for a plugin agent: cpu (default) or vulkan")
      ->check(CLI::IsMember({"vulkan", "cpu"}));
  cmd->add_option("--frame-ms", v->frameMs, "Modelled processing time per agent frame in ms, or 'measured'")
      ->check([](const std::string& s) -> std::string {
        if (s == "measured") return "";
        try {
          size_t used = 0;
          const double ms = std::stod(s, &used);
          return used == s.size() && ms > 0 && ms < 1000 ? "" : "must be a number of ms in (0, 1000) or 'measured'";
        } catch (...) {
          return "must be a number of ms in (0, 1000) or 'measured'";
        }
      });
  cmd->add_option("--vision", v->vision,
                  "full (default): run the vision pipeline every agent frame; off: skip it (the agent gets the frame "
                  "and no lines/objects; same games for an agent deciding on pixels, e.g. rooftop's defaults; no perception figures)")
      ->check(CLI::IsMember({"full", "off"}));
  cmd->add_option("--aim-basis", v->aimBasis, "AIM basis file (default: the shipped rooftop basis)");
  cmd->add_option("--cnn-weights", v->cnnWeights, "CNN weights file (default: the shipped rooftop weights)");
  cmd->add_option("--trace", v->trace, "Append one JSON line per agent frame (truth vs perception) to FILE");
  v->params.addTo(*cmd);
  out.push_back({cmd, [o, v]() -> int {
    if (o->agent == "random" || o->agent == "oracle") return games::runEvalCli(*o, std::cout, std::cerr);
    if (o->games <= 0 || o->jobs <= 0 || !(o->capM > 0))
      return reportError(core::makeError(core::ErrorCode::Usage, "eval: --games, --jobs and --cap-m must be > 0"));
    auto models = vision::loadPipelineModels(v->aimBasis, v->cnnWeights);
    if (!models) return reportError(models.error());
    // One pipeline, plugin instance and registry per worker thread; built before any game runs so
    // that bad input is reported once, up front.
    if (o->shards > o->games)
      return reportError(core::makeError(core::ErrorCode::Usage, "eval: --shard: " + std::to_string(o->shards) +
                                                                     " shards for only " + std::to_string(o->games) + " games"));
    const int workers = std::min(o->jobs, games::shardSlice(o->games, o->shard, o->shards).count);
    std::vector<Worker> pool(static_cast<size_t>(workers));
    for (int i = 0; i < workers; ++i)
      if (auto st = makeWorker(pool[static_cast<size_t>(i)], *o, *v, i, models.value()); !st)
        return reportError(st.error());
    std::mutex pressMutex;
    std::vector<double> pressMs;
    int64_t agentFrames = 0, agentCpuNs = 0;
    auto play = [&](uint64_t seed, int worker) -> core::Result<games::GameResult> {
      Worker& w = pool[static_cast<size_t>(worker)];
      const size_t before = w.agent->pressMs().size();
      const int64_t frames0 = w.agent->agentFrames(), cpu0 = w.agent->agentCpuNs();
      auto r = w.agent->play(seed);
      std::lock_guard lock(pressMutex);
      agentFrames += w.agent->agentFrames() - frames0;
      agentCpuNs += w.agent->agentCpuNs() - cpu0;
      pressMs.insert(pressMs.end(), w.agent->pressMs().begin() + static_cast<std::ptrdiff_t>(before), w.agent->pressMs().end());
      return r;
    };
    auto agentCpuMs = [&] { return agentFrames > 0 ? static_cast<double>(agentCpuNs) * 1e-6 / static_cast<double>(agentFrames) : 0.0; };
    auto extend = [&](const games::EvalSummary& s, const std::string& json) {
      std::vector<int> hist(kPressBins, 0);
      for (double p : pressMs) hist[pressBin(p)]++;
      auto j = nlohmann::json::parse(visionEvalJson(s, json, hist, v->backend, v->frameMs));
      j["agent_cpu_ms_mean"] = agentCpuMs();  // this run's timing: eval-merge does not carry it
      return j.dump(2);
    };
    const int rc = games::runEvalCli(*o, std::cout, std::cerr, play, extend);
    if (rc == 0 && !pressMs.empty()) {
      double sum = 0;
      for (double p : pressMs) sum += p;
      std::cout << "presses " << pressMs.size() << "  mean " << sum / static_cast<double>(pressMs.size()) << " ms\n";
    }
    if (rc == 0) std::printf("agent CPU per frame (percept + tick) %.3f ms\n", agentCpuMs());
    return rc;
  }});
}

}  // namespace saccade::host
