// `saccade foveate IN.png --gaze X,Y -o OUT.png`: runs the foveation kernels on an image file.
// The gaze is in input-image pixels; the output is the foveated working image (vision.width x
// vision.height, 1024x256 by default). --backend cpu runs the OpenCV reference instead.
#include <cstdio>
#include <sstream>

#include "core/Log.h"
#include "gpu/ComputeBatch.h"
#include "host/Command.h"
#include "host/ParamOptions.h"
#include "vision/EarlyVision.h"
#include "vision/ImageFile.h"
#include "vision/ref/EarlyVisionRef.h"

namespace saccade::host {

namespace {

core::Result<core::Point2f> parseGaze(const std::string& text) {
  core::Point2f p;
  char comma = 0, extra = 0;
  std::istringstream in(text);
  if (!(in >> p.x >> comma >> p.y) || comma != ',' || (in >> extra))
    return core::makeError(core::ErrorCode::Usage, "--gaze: expected X,Y in input pixels, got '" + text + "'");
  return p;
}

}  // namespace

void addFoveateCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("foveate", "Foveate an image file around a gaze point (GPU kernels)");
  struct Opts {
    std::string input, output, gaze, backend = "vulkan";
    ParamOptions params;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("input", o->input, "Input image (PNG, JPEG, ...)")->required();
  cmd->add_option("--gaze", o->gaze, "Gaze point X,Y in input-image pixels (default: the centre)");
  cmd->add_option("-o,--output", o->output, "Output image (the foveated working image)")->required();
  cmd->add_option("--backend", o->backend, "vulkan (default) or cpu (OpenCV reference)")
      ->check(CLI::IsMember({"vulkan", "cpu"}));
  o->params.addTo(*cmd);
  out.push_back({cmd, [o]() -> int {
    core::ParamRegistry registry;
    if (auto st = vision::declareVisionParams(registry); !st) return reportError(st.error());
    if (auto st = o->params.apply(registry); !st) return reportError(st.error());
    auto frame = vision::loadFrame(o->input);
    if (!frame) return reportError(frame.error());
    core::Point2f gazeSrc{static_cast<float>(frame->width) * 0.5f, static_cast<float>(frame->height) * 0.5f};
    if (!o->gaze.empty()) {
      auto g = parseGaze(o->gaze);
      if (!g) return reportError(g.error());
      gazeSrc = g.value();
    }
    const auto settings = vision::EarlyVisionSettings::from(registry);
    const core::Point2f gaze = vision::toWorking(gazeSrc, frame->width, frame->height, settings.width, settings.height);

    std::vector<float> fovea;
    if (o->backend == "cpu") {
      const auto r = vision::ref::runEarlyVision(frame.value(), gaze, settings);
      fovea.assign(reinterpret_cast<const float*>(r.fovea.data),
                   reinterpret_cast<const float*>(r.fovea.data) + r.fovea.total() * 4);
    } else {
      auto ctx = gpu::GpuContext::create(gpu::GpuOptions::fromEnvironment());
      if (!ctx) return reportError(ctx.error());
      auto ev = vision::EarlyVision::create(*ctx.value(), settings);
      if (!ev) return reportError(ev.error());
      auto batch = gpu::ComputeBatch::create(*ctx.value());
      if (!batch) return reportError(batch.error());
      if (auto st = batch->begin(); !st) return reportError(st.error());
      if (auto st = ev->record(*batch, frame.value(), gaze, settings); !st) return reportError(st.error());
      if (auto st = batch->submitAndWait(); !st) return reportError(st.error());
      if (auto st = ev->readFovea(fovea); !st) return reportError(st.error());
      std::printf("device %s: resize+foveate %.3f ms GPU\n", ctx.value()->info().name.c_str(),
                  batch->stageTimes().size() >= 2 ? batch->stageTimes()[0].ms + batch->stageTimes()[1].ms : 0.0);
    }
    if (auto st = vision::saveFloatImage(o->output, fovea, settings.width, settings.height, 4); !st)
      return reportError(st.error());
    std::printf("wrote %s (%dx%d, gaze %.1f,%.1f working px, fovea radius %.2f px)\n", o->output.c_str(),
                settings.width, settings.height, static_cast<double>(gaze.x), static_cast<double>(gaze.y),
                static_cast<double>(settings.radiusPx));
    return 0;
  }});
}

}  // namespace saccade::host
