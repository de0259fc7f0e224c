// Implementation of the GPU CNN stage (CnnStage.h).
#include "vision/CnnStage.h"

#include <cstring>

namespace saccade::vision {

using gpu::Buffer;
using gpu::MemoryKind;

namespace {
constexpr uint32_t kPatchLocal = 256;
}

core::Result<CnnStage> CnnStage::create(const gpu::GpuContext& ctx, const CnnWeights& weights,
                                        uint32_t maxSamples, uint32_t workgroupSize) {
  if (maxSamples == 0 || maxSamples > 65535)
    return core::makeError(core::ErrorCode::BadInput, "cnn: max samples must be 1..65535");
  if (workgroupSize == 0 || workgroupSize > 256)
    return core::makeError(core::ErrorCode::BadInput, "cnn: workgroup size must be 1..256");
  CnnStage st;
  st.m_ctx = &ctx;
  st.m_maxSamples = maxSamples;
  {
    auto k = gpu::Kernel::create(ctx, {"cnn_patches", 3, 0, 12,
                                       {gpu::specUint(0, kPatchLocal), gpu::specUint(1, kCnnPatch)}});
    if (!k) return k.error();
    st.m_patchKernel = std::move(k.value());
  }
  {
    auto k = gpu::Kernel::create(
        ctx, {"cnn_forward", 4, 0, 4,
              {gpu::specUint(0, workgroupSize), gpu::specUint(1, kCnnPatch), gpu::specUint(2, kCnnMaps1),
               gpu::specUint(3, kCnnK1), gpu::specUint(4, kCnnMaps2), gpu::specUint(5, kCnnK2),
               gpu::specUint(6, kCnnClasses)}});
    if (!k) return k.error();
    st.m_forwardKernel = std::move(k.value());
  }
  auto alloc = [&](Buffer& b, VkDeviceSize bytes, MemoryKind kind) -> core::Status {
    auto r = Buffer::create(ctx, bytes, kind);
    if (!r) return r.error();
    b = std::move(r.value());
    return {};
  };
  const VkDeviceSize n = maxSamples;
  SACCADE_TRY(alloc(st.m_samples, n * sizeof(CnnSample), MemoryKind::Host));
  SACCADE_TRY(alloc(st.m_patches, n * kCnnPatchPixels * 4, MemoryKind::Device));
  SACCADE_TRY(alloc(st.m_weights, CnnLayout::kCount * 4, MemoryKind::Device));
  SACCADE_TRY(alloc(st.m_scores, n * kCnnClasses * 4, MemoryKind::Host));
  SACCADE_TRY(alloc(st.m_classes, n * 4, MemoryKind::Host));
  SACCADE_TRY(st.setWeights(weights));
  return st;
}

core::Status CnnStage::setWeights(const CnnWeights& w) {
  if (w.params.size() != static_cast<size_t>(CnnLayout::kCount))
    return core::makeError(core::ErrorCode::BadInput, "cnn: weights have the wrong parameter count");
  return gpu::uploadSpan(*m_ctx, m_weights, std::span<const float>(w.params));
}

core::Status CnnStage::record(gpu::ComputeBatch& batch, const Buffer& gray, int width, int height,
                              std::span<const CnnSample> samples) {
  if (samples.size() > m_maxSamples)
    return core::makeError(core::ErrorCode::BadInput, "cnn: " + std::to_string(samples.size()) +
                                                          " samples exceed the maximum of " +
                                                          std::to_string(m_maxSamples));
  if (!samples.empty()) std::memcpy(m_samples.mapped(), samples.data(), samples.size_bytes());
  return record(batch, gray, width, height, m_samples, static_cast<uint32_t>(samples.size()));
}

core::Status CnnStage::record(gpu::ComputeBatch& batch, const Buffer& gray, int width, int height,
                              const Buffer& samples, uint32_t count) {
  if (width < 1 || height < 1 || gray.size() < static_cast<VkDeviceSize>(width) * static_cast<VkDeviceSize>(height) * 4)
    return core::makeError(core::ErrorCode::BadInput, "cnn: gray buffer smaller than the image size");
  if (count > m_maxSamples || samples.size() < static_cast<VkDeviceSize>(count) * sizeof(CnnSample))
    return core::makeError(core::ErrorCode::BadInput, "cnn: too many samples for the stage or the sample buffer");
  m_count = count;
  if (count == 0) {
    batch.mark("cnn");
    return {};
  }
  struct { uint32_t W, H, N; } patchPush{static_cast<uint32_t>(width), static_cast<uint32_t>(height), count};
  batch.dispatch(m_patchKernel, {gray, samples, m_patches}, patchPush,
                 gpu::groupsFor(count * static_cast<uint32_t>(kCnnPatchPixels), kPatchLocal));
  batch.barrier();
  batch.dispatch(m_forwardKernel, {m_patches, m_weights, m_scores, m_classes}, count, count);
  batch.barrier();
  batch.mark("cnn");
  return {};
}

std::span<const float> CnnStage::scores() const {
  return {static_cast<const float*>(m_scores.mapped()), static_cast<size_t>(m_count) * kCnnClasses};
}

std::span<const uint32_t> CnnStage::classes() const {
  return {static_cast<const uint32_t*>(m_classes.mapped()), m_count};
}

core::Status CnnStage::readPatches(std::vector<float>& patches) const {
  patches.resize(static_cast<size_t>(m_count) * kCnnPatchPixels);
  if (m_count == 0) return {};
  return gpu::downloadSpan(*m_ctx, m_patches, std::span<float>(patches));
}

}  // namespace saccade::vision
