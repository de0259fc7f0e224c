// `saccade aim IN.png -o SALIENCY.png [--basis FILE] [--backend vulkan|cpu]`: the AIM saliency map
// of an image file. The image is resized to the working size (no foveation) and fed to the AIM
// stage; the output is the map resampled to the working size (gray PNG, 1 = most salient).
#include <cstdio>

#include "gpu/ComputeBatch.h"
#include "host/Command.h"
#include "host/ParamOptions.h"
#include "vision/Aim.h"
#include "vision/ImageFile.h"
#include "vision/VisionParams.h"
#include "vision/ref/AimRef.h"
#include "vision/ref/EarlyVisionRef.h"

namespace saccade::host {

void addAimCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("aim", "AIM saliency map of an image file");
  struct Opts {
    std::string input, output, basis, backend = "vulkan";
    ParamOptions params;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("input", o->input, "Input image (PNG, JPEG, PPM, ...)")->required();
  cmd->add_option("-o,--output", o->output, "Output saliency image (gray, working size)")->required();
  cmd->add_option("--basis", o->basis, "AIM basis file (default: the shipped assets/rooftop/aim_basis.bin)");
  cmd->add_option("--backend", o->backend, "vulkan (default) or cpu (OpenCV/Eigen reference)")
      ->check(CLI::IsMember({"vulkan", "cpu"}));
  o->params.addTo(*cmd);
  out.push_back({cmd, [o]() -> int {
    core::ParamRegistry registry;
    if (auto st = vision::declareVisionParams(registry); !st) return reportError(st.error());
    if (auto st = o->params.apply(registry); !st) return reportError(st.error());
    auto basis = vision::loadAimBasis(o->basis.empty() ? vision::defaultAimBasisPath() : o->basis);
    if (!basis) return reportError(basis.error());
    auto frame = vision::loadFrame(o->input);
    if (!frame) return reportError(frame.error());
    const int W = registry.integer32("vision.width"), H = registry.integer32("vision.height");
    const auto s = vision::AimSettings::from(registry);
    const cv::Mat working = vision::ref::resizeFrame(frame.value(), W, H);
    std::vector<float> saliency;
    double ms = 0;
    if (o->backend == "cpu") {
      if (!vision::aimGeometry(W, H, s.scale, basis->patch).ok())
        return reportError(core::makeError(core::ErrorCode::BadInput, "AIM: the AIM image is smaller than the patch"));
      vision::ref::AimRef ref(basis.value(), W, H, s.scale);
      const auto& r = ref.run(working, s);
      saliency.assign(r.working.begin<float>(), r.working.end<float>());
      ms = r.times.totalMs();
    } else {
      auto ctx = gpu::GpuContext::create(gpu::GpuOptions::fromEnvironment());
      if (!ctx) return reportError(ctx.error());
      auto input = gpu::Buffer::create(*ctx.value(), working.total() * 16, gpu::MemoryKind::Device);
      if (!input) return reportError(input.error());
      if (auto st = gpu::uploadSpan(*ctx.value(), *input,
                                    std::span<const float>(reinterpret_cast<const float*>(working.data), working.total() * 4));
          !st)
        return reportError(st.error());
      auto stage = vision::AimStage::create(*ctx.value(), basis.value(), W, H, s);
      if (!stage) return reportError(stage.error());
      auto batch = gpu::ComputeBatch::create(*ctx.value());
      if (!batch) return reportError(batch.error());
      if (auto st = batch->begin(); !st) return reportError(st.error());
      if (auto st = stage->record(*batch, *input, s); !st) return reportError(st.error());
      if (auto st = batch->submitAndWait(); !st) return reportError(st.error());
      if (auto st = stage->readSaliency(saliency); !st) return reportError(st.error());
      ms = batch->totalMs();
    }
    if (auto st = vision::saveFloatImage(o->output, saliency, W, H, 1); !st) return reportError(st.error());
    std::printf("wrote %s (%dx%d, AIM K=%d p=%d at scale %.3g, %s %.2f ms)\n", o->output.c_str(), W, H, basis->features,
                basis->patch, static_cast<double>(s.scale), o->backend.c_str(), ms);
    return 0;
  }});
}

}  // namespace saccade::host
