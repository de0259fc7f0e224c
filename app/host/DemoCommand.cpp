// `saccade demo`: the main job until the debugger lands. Prints the Vulkan device, then runs the
// early-vision kernels (resize, foveation, Sobel edges) on a generated 960x320 rooftop-like frame
// for a gaze sweeping left to right, printing per-stage GPU times, edge counts and the largest
// difference from the CPU reference.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/Rng.h"
#include "gpu/ComputeBatch.h"
#include "host/Command.h"
#include "host/ParamOptions.h"
#include "vision/EarlyVision.h"
#include "vision/ImageFile.h"
#include "vision/ref/EarlyVisionRef.h"

namespace saccade::host {

namespace {

// A gray skyline: sky, two roof blocks with a gap, windows and a few crates (source px).
core::Frame syntheticFrame(uint64_t seed) {
  core::Frame f;
  f.width = 960;
  f.height = 320;
  f.rgba.resize(static_cast<size_t>(f.width) * static_cast<size_t>(f.height) * 4);
  core::Rng rng(seed);
  auto put = [&](int x, int y, uint8_t v) {
    const size_t i = (static_cast<size_t>(y) * static_cast<size_t>(f.width) + static_cast<size_t>(x)) * 4;
    f.rgba[i] = v;
    f.rgba[i + 1] = v;
    f.rgba[i + 2] = static_cast<uint8_t>(std::min(255, v + 12));
    f.rgba[i + 3] = 255;
  };
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) put(x, y, 176);
  const int roofs[2][3] = {{0, 420, 200}, {520, 960, 170}};  // x0, x1, top y
  for (const auto& r : roofs)
    for (int y = r[2]; y < f.height; ++y)
      for (int x = r[0]; x < r[1]; ++x) {
        const bool window = ((x / 24) % 2 == 0) && ((y - r[2]) / 20 % 2 == 1) && y > r[2] + 20;
        put(x, y, window ? 120 : 80);
      }
  for (int c = 0; c < 3; ++c) {
    const int cx = static_cast<int>(rng.uniformInt(560, 900)), size = 24;
    for (int y = 170 - size; y < 170; ++y)
      for (int x = cx; x < cx + size; ++x) put(x, y, 60);
  }
  return f;
}

float maxDiff(const std::vector<float>& gpu, const cv::Mat& ref) {
  const auto* r = reinterpret_cast<const float*>(ref.data);
  float m = 0;
  for (size_t i = 0; i < gpu.size(); ++i) m = std::max(m, std::abs(gpu[i] - r[i]));
  return m;
}

}  // namespace

void addDemoCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("demo", "Print the device and run the foveation and edge kernels on a generated frame");
  struct Opts { int steps = 5; std::string save; ParamOptions params; };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--steps", o->steps, "Gaze positions to sweep")->check(CLI::Range(1, 1000));
  cmd->add_option("--save", o->save, "Write the last foveated frame to this PNG");
  o->params.addTo(*cmd);
  out.push_back({cmd, [o]() -> int {
    core::ParamRegistry registry;
    if (auto st = vision::declareVisionParams(registry); !st) return reportError(st.error());
    if (auto st = o->params.apply(registry); !st) return reportError(st.error());
    auto ctx = gpu::GpuContext::create(gpu::GpuOptions::fromEnvironment());
    if (!ctx) return reportError(ctx.error());
    const auto& info = ctx.value()->info();
    std::printf("saccade demo on %s (%s, %s)\n", info.name.c_str(), info.type.c_str(), info.driver.c_str());
    const auto settings = vision::EarlyVisionSettings::from(registry);
    auto ev = vision::EarlyVision::create(*ctx.value(), settings);
    if (!ev) return reportError(ev.error());
    auto batch = gpu::ComputeBatch::create(*ctx.value());
    if (!batch) return reportError(batch.error());
    const core::Frame frame = syntheticFrame(1);
    std::printf("frame %dx%d -> working %dx%d, %d pyramid levels, fovea radius %.2f px\n", frame.width,
                frame.height, settings.width, settings.height, settings.levels, static_cast<double>(settings.radiusPx));
    std::vector<float> fovea;
    for (int i = 0; i < o->steps; ++i) {
      const float t = o->steps == 1 ? 0.5f : static_cast<float>(i) / static_cast<float>(o->steps - 1);
      const core::Point2f gaze{t * static_cast<float>(settings.width - 1), static_cast<float>(settings.height) * 0.6f};
      if (auto st = batch->begin(); !st) return reportError(st.error());
      if (auto st = ev->record(*batch, frame, gaze, settings); !st) return reportError(st.error());
      if (auto st = batch->submitAndWait(); !st) return reportError(st.error());
      if (auto st = ev->readFovea(fovea); !st) return reportError(st.error());
      const auto ref = vision::ref::runEarlyVision(frame, gaze, settings);
      std::printf("gaze %6.1f,%5.1f  edges %6u (cpu %6u)  fovea max |gpu-cpu| %.2e  gpu ms:", static_cast<double>(gaze.x),
                  static_cast<double>(gaze.y), ev->edgeCount(), ref.edges.count,
                  static_cast<double>(maxDiff(fovea, ref.fovea)));
      for (const auto& s : batch->stageTimes()) std::printf(" %s %.2f", s.name.c_str(), s.ms);
      std::printf("\n");
    }
    if (!o->save.empty()) {
      if (auto st = vision::saveFloatImage(o->save, fovea, settings.width, settings.height, 4); !st)
        return reportError(st.error());
      std::printf("wrote %s\n", o->save.c_str());
    }
    return 0;
  }});
}

}  // namespace saccade::host
