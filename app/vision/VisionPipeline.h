// VisionPipeline: one frame in, one Blackboard out (thesis 3.3.3). Sequences every stage —
// resize, foveation, Sobel edges, Hough lines, AIM saliency, salient points and samples, CNN,
// mean-shift, the runner track — on the Vulkan device (`vulkan`) or through the CPU references
// (`cpu`, for machines without a GPU and fast headless evaluation). Both give the same Blackboard
// within tolerance. Per-stage GPU timestamps and wall times; named debug taps for the UI. Owned by
// one thread.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/Blackboard.h"
#include "core/Frame.h"
#include "core/Params.h"
#include "core/Result.h"
#include "gpu/Context.h"
#include "vision/AimBasis.h"
#include "vision/CnnWeights.h"

namespace saccade::vision {

enum class Backend { Vulkan, Cpu };
core::Result<Backend> parseBackend(const std::string& name);
const char* backendName(Backend b);

// The learned models the pipeline needs, loaded once by the host.
struct PipelineModels {
  AimBasis aim;
  CnnWeights cnn;
};
// Loads both; errors name the file (exit 2). Empty paths mean the shipped rooftop assets.
core::Result<PipelineModels> loadPipelineModels(const std::string& aimPath = "", const std::string& cnnPath = "");
std::string defaultCnnWeightsPath();

// Images the UI can show. Filled only when a DebugTaps is passed to run().
struct DebugTaps {
  int width = 0, height = 0;           // working image
  std::vector<float> fovea;            // RGBA W*H*4, [0,1]
  std::vector<uint8_t> edges;          // W*H, 0/1
  std::vector<float> saliency;         // W*H, [0,1]
  std::vector<uint32_t> hough;         // houghAngles x houghRho votes
  int houghAngles = 0, houghRho = 0;
  std::vector<float> patches;          // samples x 900 gray CNN inputs (at most kMaxTapPatches)
  static constexpr size_t kMaxTapPatches = 400;
};

class VisionPipeline {
 public:
  virtual ~VisionPipeline() = default;
  // ctx must outlive the pipeline (null for the cpu backend). `seed` seeds the per-frame sampling
  // streams: frame i draws its CNN sample points from Rng(seed).fork(i).
  static core::Result<std::unique_ptr<VisionPipeline>> create(Backend backend, const gpu::GpuContext* ctx,
                                                               PipelineModels models,
                                                               const core::ParamRegistry& params, uint64_t seed);
  // Same, with a GPU context of its own for the vulkan backend (device from SACCADE_DEVICE,
  // validation from SACCADE_VALIDATION), owned by the pipeline: what the commands use.
  static core::Result<std::unique_ptr<VisionPipeline>> open(Backend backend, PipelineModels models,
                                                             const core::ParamRegistry& params, uint64_t seed);

  // Runs every stage on `frame` foveated at `gaze` (working px) with the current parameters.
  // Shape parameters (ParamApply::Rebuild) changed since the last call rebuild the stages first.
  virtual core::Result<core::Blackboard> run(const core::Frame& frame, core::Point2f gaze,
                                             const core::ParamRegistry& params, DebugTaps* taps = nullptr) = 0;
  // Restarts the sampling streams from `seed` (a headless game seeds them with its own seed, so its
  // result does not depend on which worker or shard plays it) and drops the runner track (a new game).
  virtual void reseed(uint64_t seed) = 0;
  // Profiling: the vulkan backend times every dispatch and fills Blackboard::kernels (each kernel's
  // GPU time summed over the frame's dispatches of it). A timestamp per dispatch; off by default.
  virtual void setKernelTiming(bool on) { (void)on; }
  virtual Backend backend() const = 0;
  virtual std::string deviceName() const = 0;
  // The working-image size the current parameters give.
  static void workingSize(const core::ParamRegistry& params, int& width, int& height);
};

}  // namespace saccade::vision
