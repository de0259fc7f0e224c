// CnnStage: the recognition stage on the GPU (thesis 3.3.4). Cuts a 30x30 gray patch around each
// sample point from the gray working image (EarlyVision::grayBuffer()) and runs the thesis CNN on
// every patch: N x 4 sigmoid scores plus the argmax class per sample, in Host buffers. Records into
// the caller's ComputeBatch after early vision. CPU reference: ref/CnnRef.h. Owned by one thread.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/Result.h"
#include "gpu/Buffer.h"
#include "gpu/ComputeBatch.h"
#include "gpu/Context.h"
#include "gpu/Kernel.h"
#include "vision/CnnWeights.h"

namespace saccade::vision {

class CnnStage {
 public:
  // `maxSamples` sizes the sample, patch and score buffers (thesis: 100 peaks x 50 = 5000).
  // `workgroupSize` is cnn_forward's local size (cnn.workgroup_size).
  static core::Result<CnnStage> create(const gpu::GpuContext& ctx, const CnnWeights& weights,
                                       uint32_t maxSamples, uint32_t workgroupSize = 64);
  // Replaces the weights (between frames; uploads immediately).
  core::Status setWeights(const CnnWeights& weights);

  // Copies `samples` (working px) into the stage's Host sample buffer and records patch extraction
  // and the forward pass reading `gray` (float W*H). Marks "cnn". Call before the batch is submitted.
  core::Status record(gpu::ComputeBatch& batch, const gpu::Buffer& gray, int width, int height,
                      std::span<const CnnSample> samples);
  // Same, reading `count` samples from a caller's buffer of uvec2 (e.g. written by a GPU sampler).
  core::Status record(gpu::ComputeBatch& batch, const gpu::Buffer& gray, int width, int height,
                      const gpu::Buffer& samples, uint32_t count);

  // Valid after the batch has been submitted and waited for (mapped Host memory, no copy).
  std::span<const float> scores() const;      // count()*4: runner, non-lethal, lethal, other
  std::span<const uint32_t> classes() const;  // count(): argmax of the scores (CnnClass)
  uint32_t count() const { return m_count; }
  core::Status readPatches(std::vector<float>& patches) const;  // debug tap: count()*900

  const gpu::Buffer& samplesBuffer() const { return m_samples; }  // Host, uvec2[maxSamples]
  const gpu::Buffer& patchesBuffer() const { return m_patches; }  // Device, float[maxSamples*900]
  const gpu::Buffer& scoresBuffer() const { return m_scores; }    // Host, float[maxSamples*4]
  const gpu::Buffer& classesBuffer() const { return m_classes; }  // Host, uint[maxSamples]
  uint32_t maxSamples() const { return m_maxSamples; }

 private:
  const gpu::GpuContext* m_ctx = nullptr;
  uint32_t m_maxSamples = 0;
  uint32_t m_count = 0;
  gpu::Kernel m_patchKernel, m_forwardKernel;
  gpu::Buffer m_samples;  // Host: uvec2 per sample
  gpu::Buffer m_patches;  // Device: 900 floats per sample
  gpu::Buffer m_weights;  // Device: 858 floats
  gpu::Buffer m_scores;   // Host: 4 floats per sample
  gpu::Buffer m_classes;  // Host: uint per sample
};

}  // namespace saccade::vision
