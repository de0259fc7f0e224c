// `saccade cnn-bench [--weights F] [--samples N] [--reps R] [--backend vulkan|cpu|both]`: times the
// CNN stage on a synthetic frame: a random gray working image and N sample points drawn as the
// pipeline does (100 peaks x N/100 Gaussian samples, sigma 8 px). Prints the median of R runs.
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "core/Clock.h"
#include "core/Rng.h"
#include "gpu/ComputeBatch.h"
#include "host/Command.h"
#include "host/ParamOptions.h"
#include "vision/CnnParams.h"
#include "vision/CnnStage.h"
#include "vision/VisionParams.h"
#include "vision/ref/CnnRef.h"

namespace saccade::host {

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
}  // namespace

void addCnnBenchCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("cnn-bench", "Time the CNN stage (GPU kernels and the CPU classifier) on a synthetic frame");
  struct Opts {
    std::string weights, backend = "both";
    int samples = 5000, reps = 5;
    uint64_t seed = 1;
    ParamOptions params;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--weights", o->weights, "CNN weights file (default: random weights)");
  cmd->add_option("--samples", o->samples, "Sample points per frame (default 5000)")->check(CLI::Range(1, 65535));
  cmd->add_option("--reps", o->reps, "Repetitions; the median is reported (default 5)")->check(CLI::Range(1, 1000));
  cmd->add_option("--seed", o->seed, "Seed of the synthetic frame and samples");
  cmd->add_option("--backend", o->backend, "vulkan, cpu or both (default)")->check(CLI::IsMember({"vulkan", "cpu", "both"}));
  o->params.addTo(*cmd);
  out.push_back({cmd, [o]() -> int {
    core::ParamRegistry registry;
    if (auto st = vision::declareVisionParams(registry); !st) return reportError(st.error());
    if (auto st = o->params.apply(registry); !st) return reportError(st.error());
    const auto ev = vision::EarlyVisionSettings::from(registry);
    auto cs = vision::CnnSettings::from(registry);
    cs.maxSamples = std::max(cs.maxSamples, static_cast<uint32_t>(o->samples));
    core::Rng rng(o->seed);
    vision::CnnWeights weights;
    if (o->weights.empty()) {
      core::Rng init = rng.fork(1);
      weights = vision::CnnWeights::randomInit(init);
    } else {
      auto w = vision::loadCnnWeights(o->weights);
      if (!w) return reportError(w.error());
      weights = std::move(w.value());
    }
    const int W = ev.width, H = ev.height;
    cv::Mat gray(H, W, CV_32FC1);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) gray.at<float>(y, x) = static_cast<float>(rng.uniform());
    std::vector<vision::CnnSample> samples;
    const int perPeak = std::max(1, o->samples / 100);
    while (static_cast<int>(samples.size()) < o->samples) {
      const double px = rng.uniform(0, W), py = rng.uniform(0, H);
      for (int k = 0; k < perPeak && static_cast<int>(samples.size()) < o->samples; ++k) {
        const double x = std::clamp(rng.normal(px, 8.0), 0.0, W - 1.0), y = std::clamp(rng.normal(py, 8.0), 0.0, H - 1.0);
        samples.push_back({static_cast<uint32_t>(x), static_cast<uint32_t>(y)});
      }
    }
    std::printf("cnn-bench: %dx%d gray, %d samples, %d reps (median)\n", W, H, o->samples, o->reps);
    if (o->backend != "vulkan") {
      std::vector<double> ms, cpuMs;
      for (int r = 0; r < o->reps; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = core::processCpuMs();
        const auto res = vision::ref::classifyPoints(weights, gray, samples);
        cpuMs.push_back(core::processCpuMs() - c0);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        if (res.classes.size() != samples.size()) return 1;
      }
      std::printf("cpu classifyPoints: %.2f ms wall, %.2f ms process CPU time\n", median(ms), median(cpuMs));
    }
    if (o->backend != "cpu") {
      auto ctx = gpu::GpuContext::create(gpu::GpuOptions::fromEnvironment());
      if (!ctx) return reportError(ctx.error());
      auto stage = vision::CnnStage::create(*ctx.value(), weights, cs.maxSamples, static_cast<vision::CnnMode>(cs.mode), cs.workgroupSize);
      if (!stage) return reportError(stage.error());
      auto grayBuf = gpu::Buffer::create(*ctx.value(), static_cast<VkDeviceSize>(W) * static_cast<VkDeviceSize>(H) * 4,
                                         gpu::MemoryKind::Device);
      if (!grayBuf) return reportError(grayBuf.error());
      if (auto st = gpu::upload(*ctx.value(), *grayBuf,
                                std::span<const std::byte>(reinterpret_cast<const std::byte*>(gray.data), gray.total() * 4));
          !st)
        return reportError(st.error());
      auto batch = gpu::ComputeBatch::create(*ctx.value());
      if (!batch) return reportError(batch.error());
      batch->setKernelMarks(true);
      std::vector<double> gpuMs, wallMs, procMs;
      for (int r = 0; r < o->reps; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = core::processCpuMs();
        if (auto st = batch->begin(); !st) return reportError(st.error());
        if (auto st = stage->record(*batch, *grayBuf, W, H, samples); !st) return reportError(st.error());
        if (auto st = batch->submitAndWait(); !st) return reportError(st.error());
        wallMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        procMs.push_back(core::processCpuMs() - c0);
        gpuMs.push_back(batch->totalMs());
      }
      for (const auto& t : batch->kernelTimes()) std::printf("  %-14s %8.2f ms (last run)\n", t.name.c_str(), t.ms);
      // Agreement with the CPU classifier on this frame.
      const auto res = vision::ref::classifyPoints(weights, gray, samples);
      float maxErr = 0;
      for (size_t i = 0; i < res.scores.size(); ++i) maxErr = std::max(maxErr, std::abs(res.scores[i] - stage->scores()[i]));
      // Process CPU time counts lavapipe's worker threads: on a machine without a GPU it is the
      // steadier figure under load (GPU and wall times include waiting for the cores).
      std::printf("vulkan %s (%s, workgroup %u): GPU %.2f ms, submit-to-result %.2f ms, %.2f ms process CPU time, max |gpu - cpu| %.2g\n",
                  ctx.value()->info().name.c_str(), cs.mode ? "per_patch" : "dense", cs.workgroupSize, median(gpuMs), median(wallMs),
                  median(procMs), static_cast<double>(maxErr));
    }
    return 0;
  }});
}

}  // namespace saccade::host
