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

// How the stage computes the network (cnn.mode):
// - Dense: the padded gray image (cnn_pad), then conv1 + pool1 (stride 1, one kernel: cnn_conv1)
//   and conv2 (dilated 2: cnn_conv2) once over it, only on the 4x4 (Q) and 8x4 (T; per row
//   parity) blocks some sample's patch reads (block lists built on the host from the samples; every block when the
//   samples come in a caller's buffer), then pool2 + FC per sample (cnn_classify). At most ~0.13 G MAC at 1024x256;
//   the fast path on lavapipe.
// - PerPatch: cut each patch (cnn_patches), then the whole network per patch, one workgroup each
//   with weights in shared memory (cnn_forward). 117 k MAC per sample; better for small N.
enum class CnnMode : uint32_t { Dense = 0, PerPatch = 1 };
// Whether a record() classifies on the image of the stage's previous record() (Dense mode: the
// conv maps its blocks computed are still valid, so only the blocks they lack are computed).
enum class CnnImage { New, Same };

class CnnStage {
 public:
  // `maxSamples` sizes the sample and score buffers (thesis: 100 peaks x 50 = 5000).
  // `workgroupSize` is cnn_forward's local size (cnn.workgroup_size; PerPatch only).
  static core::Result<CnnStage> create(const gpu::GpuContext& ctx, const CnnWeights& weights,
                                       uint32_t maxSamples, CnnMode mode = CnnMode::Dense,
                                       uint32_t workgroupSize = 64);
  // Replaces the weights (between frames; uploads immediately). Their map counts must be the
  // stage's (the kernels are specialized for them at create()).
  core::Status setWeights(const CnnWeights& weights);

  // Copies `samples` (working px) into the stage's Host sample buffer and records patch extraction
  // and the forward pass reading `gray` (float W*H). Marks "cnn". Call before the batch is submitted
  // and after the previous batch using this stage completed (the sample buffer is reused). Dense
  // mode sizes its maps at the first record(); a later different W x H is an error. With
  // CnnImage::Same, `gray` must hold the image of the previous record() (a second pass over a
  // frame: the pipeline's crate recheck and localize grid); its computed map blocks are kept.
  core::Status record(gpu::ComputeBatch& batch, const gpu::Buffer& gray, int width, int height,
                      std::span<const CnnSample> samples, CnnImage image = CnnImage::New);
  // Same, reading `count` samples from a caller's buffer of uvec2 (e.g. written by a GPU sampler).
  core::Status record(gpu::ComputeBatch& batch, const gpu::Buffer& gray, int width, int height,
                      const gpu::Buffer& samples, uint32_t count);

  // Valid after the batch has been submitted and waited for (mapped Host memory, no copy).
  std::span<const float> scores() const;      // count()*4: runner, non-lethal, lethal, other
  std::span<const uint32_t> classes() const;  // count(): argmax of the scores (CnnClass)
  uint32_t count() const { return m_count; }
  // Debug tap: the 900 patch pixels of each of `samples` (at most maxSamples()) cut from `gray`
  // (width x height) as cnn_patches cuts them, in a submission of its own, whichever pass ran last
  // (the pipeline shows its first pass's samples). Overwrites the samples buffer.
  core::Status readPatches(const gpu::Buffer& gray, int width, int height, std::span<const CnnSample> samples,
                           std::vector<float>& patches);
  CnnMode mode() const { return m_mode; }

  const gpu::Buffer& samplesBuffer() const { return m_samples; }  // Host, uvec2[maxSamples]
  const gpu::Buffer& patchesBuffer() const { return m_patches; }  // Device, float[maxSamples*900] (PerPatch)
  const gpu::Buffer& scoresBuffer() const { return m_scores; }    // Host, float[maxSamples*4]
  const gpu::Buffer& classesBuffer() const { return m_classes; }  // Host, uint[maxSamples]
  uint32_t maxSamples() const { return m_maxSamples; }

 private:
  // hostSamples: the same samples on the host (block lists), or null (every block).
  core::Status recordImpl(gpu::ComputeBatch& batch, const gpu::Buffer& gray, int width, int height,
                          const gpu::Buffer& samples, uint32_t count, const CnnSample* hostSamples, CnnImage image);

  const gpu::GpuContext* m_ctx = nullptr;
  uint32_t m_maxSamples = 0;
  uint32_t m_count = 0;
  CnnMode m_mode = CnnMode::Dense;
  CnnLayout m_layout;  // map counts the kernels are specialized for
  gpu::Kernel m_patchKernel, m_forwardKernel, m_padKernel, m_conv1Kernel, m_conv2Kernel, m_classifyKernel;
  uint32_t m_denseW = 0, m_denseH = 0;  // image size the dense maps are allocated for
  gpu::Buffer m_g, m_q, m_t;  // Device: padded gray, dense pooled-conv1 and conv2 maps (Dense)
  gpu::Buffer m_blocks;       // Host: the G, Q and T block lists back to back, x | y << 16 (Dense)
  std::vector<uint8_t> m_blockMarks[3];  // the G, Q and T block marks the lists are built from
  std::vector<uint8_t> m_computed[3];    // the blocks computed on the current image
  gpu::Buffer m_samples;  // Host: uvec2 per sample
  gpu::Buffer m_patches;  // Device: 900 floats per sample (PerPatch, or on readPatches)
  gpu::Buffer m_weights;  // Device: the flat parameters (858 floats for the thesis net), vec4-padded
  gpu::Buffer m_scores;   // Host: 4 floats per sample
  gpu::Buffer m_classes;  // Host: uint per sample
};

}  // namespace saccade::vision
