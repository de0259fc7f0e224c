// `saccade bench --game rooftop --frames N --backend vulkan|cpu [--json FILE]`: the whole vision
// pipeline over N reference-game frames; median and p90 ms per stage (GPU timestamps and host wall
// time) and in total, the device, the process CPU time per frame and the speed target; `--kernels`
// adds the GPU time of every kernel (a timestamp after each dispatch). A benchmark command, never a
// test.
#include <algorithm>
#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>

#include "core/Clock.h"
#include "host/Command.h"
#include "host/ParamOptions.h"
#include "rooftop/RooftopBaselines.h"
#include "rooftop/RooftopGame.h"
#include "vision/VisionParams.h"
#include "vision/VisionPipeline.h"

namespace saccade::host {

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

// Frames of a played game (the random baseline keeps it varied): every `stride`-th tick.
std::vector<core::Frame> gameFrames(int count, uint64_t seed) {
  std::vector<core::Frame> frames;
  games::rooftop::RooftopGame game;
  game.reset(seed);
  games::rooftop::RandomPolicy policy;
  policy.reset(seed);
  for (int64_t tick = 0; static_cast<int>(frames.size()) < count; ++tick) {
    game.step(policy.act(game.world()));
    if (game.isOver()) {
      game.reset(++seed);
      policy.reset(seed);
    }
    if (tick % 5 != 0) continue;
    core::Frame f;
    f.width = games::kFrameWidth;
    f.height = games::kFrameHeight;
    f.rgba.resize(games::kFrameBytes);
    game.render(f.rgba);
    f.index = tick;
    frames.push_back(std::move(f));
  }
  return frames;
}

}  // namespace

void addBenchCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("bench", "Time the vision pipeline per stage over reference-game frames");
  struct Opts {
    std::string game = "rooftop", backend = "vulkan", json, aimBasis, cnnWeights;
    int frames = 200;
    uint64_t seed = 1;
    bool syntheticModels = false, kernels = false;
    ParamOptions params;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--game", o->game, "Reference game (rooftop)")->check(CLI::IsMember({"rooftop"}));
  cmd->add_option("--frames", o->frames, "Frames to process")->check(CLI::Range(1, 1000000));
  cmd->add_option("--backend", o->backend, "vulkan or cpu")->check(CLI::IsMember({"vulkan", "cpu"}));
  cmd->add_option("--seed", o->seed, "Game and sampling seed");
  cmd->add_option("--aim-basis", o->aimBasis, "AIM basis file (default: the shipped rooftop basis)");
  cmd->add_option("--cnn-weights", o->cnnWeights, "CNN weights file (default: the shipped rooftop weights)");
  cmd->add_flag("--synthetic-models", o->syntheticModels,
                "Random models of the default shapes instead of the shipped files (timing only)");
  cmd->add_flag("--kernels", o->kernels,
                "Also time every dispatch (vulkan): GPU median and p90 per kernel over the frame");
  cmd->add_option("--json", o->json, "Write the results as JSON to FILE");
  o->params.addTo(*cmd);
  out.push_back({cmd, [o]() -> int {
    core::ParamRegistry params;
    if (auto st = vision::declareVisionParams(params); !st) return reportError(st.error());
    if (auto st = o->params.apply(params); !st) return reportError(st.error());
    auto backend = vision::parseBackend(o->backend);
    if (!backend) return reportError(backend.error());
    vision::PipelineModels models;
    if (o->syntheticModels) {
      core::Rng rng(o->seed);
      models = {vision::randomAimBasis(25, 21, o->seed), vision::CnnWeights::randomInit(rng)};
    } else {
      auto m = vision::loadPipelineModels(o->aimBasis, o->cnnWeights);
      if (!m) return reportError(m.error());
      models = std::move(m.value());
    }
    auto pipeline = vision::VisionPipeline::open(*backend, std::move(models), params, o->seed);
    if (!pipeline) return reportError(pipeline.error());
    pipeline.value()->setKernelTiming(o->kernels);
    const auto frames = gameFrames(o->frames, o->seed);
    std::map<std::string, std::vector<double>> gpuMs, wallMs, kernelMs;
    std::vector<std::string> order, kernelOrder;
    std::vector<double> totalGpu, totalWall, totalCpu;
    // One warm-up frame (pipeline caches, first-touch allocations) is not counted.
    if (auto w = pipeline.value()->run(frames[0], {200, 150}, params); !w) return reportError(w.error());
    size_t samples = 0, salient = 0;
    for (const auto& f : frames) {
      const int64_t cpu0 = core::processCpuNs();
      auto bb = pipeline.value()->run(f, {200, 150}, params);
      if (!bb) return reportError(bb.error());
      totalCpu.push_back(static_cast<double>(core::processCpuNs() - cpu0) * 1e-6);
      samples += bb->samples.size();
      salient += bb->salient.size();
      for (const auto& s : bb->stages) {
        if (!gpuMs.count(s.name)) order.push_back(s.name);
        gpuMs[s.name].push_back(s.gpuMs);
        wallMs[s.name].push_back(s.wallMs);
      }
      for (const auto& k : bb->kernels) {
        if (!kernelMs.count(k.name)) kernelOrder.push_back(k.name);
        kernelMs[k.name].push_back(k.gpuMs);
      }
      totalGpu.push_back(bb->totalGpuMs);
      totalWall.push_back(bb->totalWallMs);
    }
    const std::string device = pipeline.value()->deviceName();
    std::printf("bench: %s backend on %s, %d frames of %s (%s models)\n", o->backend.c_str(), device.c_str(),
                o->frames, o->game.c_str(), o->syntheticModels ? "synthetic" : "shipped");
    std::printf("%-16s %12s %12s %12s %12s\n", "stage", "gpu median", "gpu p90", "wall median", "wall p90");
    nlohmann::json stages = nlohmann::json::object(), stagesWall = nlohmann::json::object();
    for (const auto& name : order) {
      const double gm = percentile(gpuMs[name], 0.5), wm = percentile(wallMs[name], 0.5);
      std::printf("%-16s %9.3f ms %9.3f ms %9.3f ms %9.3f ms\n", name.c_str(), gm, percentile(gpuMs[name], 0.9), wm,
                  percentile(wallMs[name], 0.9));
      stages[name] = *backend == vision::Backend::Vulkan ? gm : wm;
      stagesWall[name] = wm;
    }
    nlohmann::json kernels = nlohmann::json::object();
    if (!kernelOrder.empty()) {
      std::printf("%-22s %12s %12s %8s  (GPU time per frame; a frame without the kernel counts 0)\n", "kernel",
                  "gpu median", "gpu p90", "frames");
      for (const auto& name : kernelOrder) {
        auto v = kernelMs[name];
        const size_t ran = v.size();
        v.resize(frames.size(), 0.0);
        const double km = percentile(v, 0.5);
        std::printf("%-22s %9.3f ms %9.3f ms %8zu\n", name.c_str(), km, percentile(v, 0.9), ran);
        kernels[name] = km;
      }
    }
    const double tw = percentile(totalWall, 0.5);
    const double tc = percentile(totalCpu, 0.5);
    std::printf("%-16s %9.3f ms %9.3f ms %9.3f ms %9.3f ms  (%.1f frames/s wall)\n", "total", percentile(totalGpu, 0.5),
                percentile(totalGpu, 0.9), tw, percentile(totalWall, 0.9), tw > 0 ? 1000.0 / tw : 0.0);
    std::printf("process CPU time %.3f ms/frame median (all threads, lavapipe's workers included); "
                "%.1f salient points, %.0f samples per frame\n",
                tc, static_cast<double>(salient) / static_cast<double>(frames.size()),
                static_cast<double>(samples) / static_cast<double>(frames.size()));
    const double fps = tw > 0 ? 1000.0 / tw : 0.0;
    if (*backend == vision::Backend::Cpu)
      std::printf("target: cpu backend >= 100 frames/s (wall) with the eval preset: %.1f frames/s, %s\n", fps,
                  fps >= 100.0 ? "met" : "NOT met");
    else
      std::printf("target: vulkan on lavapipe within 2x of the cpu backend: compare total and CPU time with "
                  "`bench --backend cpu` on the same machine\n");
    if (!o->json.empty()) {
      nlohmann::json j{{"device", device},
                       {"backend", o->backend},
                       {"frames", o->frames},
                       {"models", o->syntheticModels ? "synthetic" : "shipped"},
                       {"total_ms_median", tw},
                       {"total_gpu_ms_median", percentile(totalGpu, 0.5)},
                       {"total_ms_p90", percentile(totalWall, 0.9)},
                       {"total_cpu_ms_median", tc},
                       {"frames_per_s", fps},
                       {"stages", stages},
                       {"stages_wall", stagesWall}};
      if (!kernels.empty()) j["kernels"] = kernels;
      if (auto st = writeJsonFile(o->json, j.dump(2)); !st) return reportError(st.error());
    }
    return 0;
  }});
}

}  // namespace saccade::host
