// `saccade aim-bench [--basis FILE | --synthetic K,P] [--image PNG] [--scales 1,0.5,0.25]`: times
// the AIM stage on the Vulkan device (GPU timestamps) against the CPU reference (wall clock) at
// the working size (1024x256 by default) for each scale. A benchmark printout, not a test. Also
// prints the process CPU time per run (lavapipe's worker threads are threads of this process): on
// a shared, loaded machine that is the more honest cost of either backend.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>

#include "core/Clock.h"
#include "core/Rng.h"
#include "gpu/ComputeBatch.h"
#include "host/Command.h"
#include "host/ParamOptions.h"
#include "vision/Aim.h"
#include "vision/ImageFile.h"
#include "vision/VisionParams.h"
#include "vision/ref/AimRef.h"
#include "vision/ref/EarlyVisionRef.h"

namespace saccade::host {

namespace {

// Sky, roof blocks with windows and gaps, a few crates: a stand-in for a game frame (source px).
core::Frame benchFrame(int width, int height, uint64_t seed) {
  core::Frame f;
  f.width = width;
  f.height = height;
  f.rgba.assign(static_cast<size_t>(width) * static_cast<size_t>(height) * 4, 255);
  core::Rng rng(seed);
  auto put = [&](int x, int y, int v) {
    uint8_t* p = &f.rgba[(static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 4];
    p[0] = static_cast<uint8_t>(v);
    p[1] = static_cast<uint8_t>(v);
    p[2] = static_cast<uint8_t>(std::min(255, v + 12));
  };
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) put(x, y, 176);
  for (int x0 = 0; x0 < width;) {
    const int w = static_cast<int>(rng.uniformInt(width / 5, width / 2)), top = static_cast<int>(rng.uniformInt(height / 2, height * 3 / 4));
    for (int y = top; y < height; ++y)
      for (int x = x0; x < std::min(width, x0 + w); ++x)
        put(x, y, ((x / 24) % 2 == 0 && ((y - top) / 20) % 2 == 1) ? 120 : 80);
    const int cx = x0 + w / 2, s = height / 14;
    for (int y = std::max(0, top - s); y < top; ++y)
      for (int x = cx; x < std::min(width, cx + s); ++x) put(x, y, 60);
    x0 += w + static_cast<int>(rng.uniformInt(width / 20, width / 8));
  }
  return f;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
double minimum(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end()); }

}  // namespace

void addAimBenchCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("aim-bench", "Time the AIM stage: Vulkan device vs the CPU reference, per scale");
  struct Opts {
    std::string basis, image, synthetic;
    std::vector<float> scales{1.0f, 0.5f, 0.25f};
    int repeat = 5;
    ParamOptions params;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--basis", o->basis, "AIM basis file (default: the shipped assets/rooftop/aim_basis.bin)");
  cmd->add_option("--synthetic", o->synthetic, "Use a random basis of shape K,P instead (e.g. 25,21)");
  cmd->add_option("--image", o->image, "Input image (default: a generated rooftop-like frame)");
  cmd->add_option("--scales", o->scales, "aim.scale values to time")->delimiter(',');
  cmd->add_option("--repeat", o->repeat, "Timed runs per backend and scale (median reported)")->check(CLI::Range(1, 1000));
  o->params.addTo(*cmd);
  out.push_back({cmd, [o]() -> int {
    core::ParamRegistry registry;
    if (auto st = vision::declareVisionParams(registry); !st) return reportError(st.error());
    if (auto st = o->params.apply(registry); !st) return reportError(st.error());
    vision::AimBasis basis;
    if (!o->synthetic.empty()) {
      int K = 0, P = 0;
      char comma = 0;
      std::istringstream in(o->synthetic);
      if (!(in >> K >> comma >> P) || comma != ',')
        return reportError(core::makeError(core::ErrorCode::Usage, "--synthetic: expected K,P, got '" + o->synthetic + "'"));
      basis = vision::randomAimBasis(K, P, 1);
      if (auto st = basis.validate(); !st) return reportError(st.error());
    } else {
      auto b = vision::loadAimBasis(o->basis.empty() ? vision::defaultAimBasisPath() : o->basis);
      if (!b) return reportError(b.error());
      basis = std::move(b.value());
    }
    const int W = registry.integer32("vision.width"), H = registry.integer32("vision.height");
    core::Frame frame;
    if (!o->image.empty()) {
      auto f = vision::loadFrame(o->image);
      if (!f) return reportError(f.error());
      frame = std::move(f.value());
    } else {
      frame = benchFrame(960, 320, 7);
    }
    const cv::Mat working = vision::ref::resizeFrame(frame, W, H);

    auto ctx = gpu::GpuContext::create(gpu::GpuOptions::fromEnvironment());
    if (!ctx) return reportError(ctx.error());
    auto input = gpu::Buffer::create(*ctx.value(), working.total() * 16, gpu::MemoryKind::Device);
    if (!input) return reportError(input.error());
    if (auto st = gpu::uploadSpan(*ctx.value(), *input,
                                  std::span<const float>(reinterpret_cast<const float*>(working.data), working.total() * 4));
        !st)
      return reportError(st.error());
    auto batch = gpu::ComputeBatch::create(*ctx.value());
    if (!batch) return reportError(batch.error());
    std::printf("aim-bench: device %s, working %dx%d, basis K=%d p=%d, blur %s, scaling %s, median of %d runs\n",
                ctx.value()->info().name.c_str(), W, H, basis.features, basis.patch,
                registry.flag("aim.blur") ? "on" : "off", registry.choice("aim.scaling").c_str(), o->repeat);
    for (float scale : o->scales) {
      if (auto st = registry.setNumber("aim.scale", scale, "--scales"); !st) return reportError(st.error());
      const auto s = vision::AimSettings::from(registry);
      const auto g = vision::aimGeometry(W, H, s.scale, basis.patch);
      if (!g.ok()) {
        std::printf("scale %.3g: AIM image %dx%d is smaller than the patch; skipped\n", static_cast<double>(scale), g.w, g.h);
        continue;
      }
      auto stage = vision::AimStage::create(*ctx.value(), basis, W, H, s);
      if (!stage) return reportError(stage.error());
      std::vector<double> gpuMs, wallMs, cpuMs, gpuProcMs, cpuProcMs;
      std::vector<gpu::StageTime> steps;
      for (int i = 0; i <= o->repeat; ++i) {
        if (auto st = batch->begin(); !st) return reportError(st.error());
        if (auto st = stage->record(*batch, *input, s); !st) return reportError(st.error());
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = core::processCpuMs();
        if (auto st = batch->submitAndWait(); !st) return reportError(st.error());
        const double wall = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        if (i == 0) continue;  // warm-up
        gpuProcMs.push_back(core::processCpuMs() - c0);
        gpuMs.push_back(batch->totalMs());
        wallMs.push_back(wall);
        steps = batch->stageTimes();
      }
      vision::ref::AimRef ref(basis, W, H, s.scale);
      vision::ref::AimRefTimes last;
      for (int i = 0; i <= o->repeat; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = core::processCpuMs();
        last = ref.run(working, s).times;
        const double wall = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        if (i > 0) {
          cpuMs.push_back(wall);
          cpuProcMs.push_back(core::processCpuMs() - c0);
        }
      }
      std::printf("scale %.3g: AIM %dx%d, valid %dx%d\n", static_cast<double>(scale), g.w, g.h, g.vw, g.vh);
      std::printf("  vulkan %8.2f ms GPU (min %.2f, wall %.2f):", median(gpuMs), minimum(gpuMs), median(wallMs));
      for (const auto& t : steps) std::printf(" %s %.2f", t.name.c_str(), t.ms);
      std::printf("\n  cpu    %8.2f ms (min %.2f): downscale %.2f project %.2f histogram %.2f info %.2f blur %.2f output %.2f\n",
                  median(cpuMs), minimum(cpuMs), last.downscaleMs, last.projectMs, last.histogramMs, last.infoMs, last.blurMs, last.outputMs);
      std::printf("  process CPU time per run: vulkan %.2f ms, cpu %.2f ms\n", median(gpuProcMs), median(cpuProcMs));
      std::printf("  vulkan/cpu %.2fx (wall clock), %.2fx (CPU time)\n", median(gpuMs) / std::max(1e-9, median(cpuMs)),
                  median(gpuProcMs) / std::max(1e-9, median(cpuProcMs)));
      std::fflush(stdout);
    }
    return 0;
  }});
}

}  // namespace saccade::host
