// Implementation of the early-vision GPU stages (EarlyVision.h).
#include "vision/EarlyVision.h"

#include <cstring>

namespace saccade::vision {

using gpu::Buffer;
using gpu::MemoryKind;

core::Point2f toWorking(core::Point2f s, int sourceW, int sourceH, int workW, int workH) {
  const float sx = static_cast<float>(workW) / static_cast<float>(sourceW);
  const float sy = static_cast<float>(workH) / static_cast<float>(sourceH);
  return {(s.x + 0.5f) * sx - 0.5f, (s.y + 0.5f) * sy - 0.5f};
}

size_t EarlyVision::pyramidPixels(int width, int height, int levels) {
  size_t n = 0;
  for (int l = 0; l < levels; ++l)
    n += static_cast<size_t>(std::max(1, width >> l)) * static_cast<size_t>(std::max(1, height >> l));
  return n;
}

core::Result<EarlyVision> EarlyVision::create(const gpu::GpuContext& ctx, const EarlyVisionSettings& s) {
  if (s.width < 2 || s.height < 2 || s.levels < 1)
    return core::makeError(core::ErrorCode::BadInput, "early vision: bad working size or level count");
  EarlyVision ev;
  ev.m_ctx = &ctx;
  ev.m_width = s.width;
  ev.m_height = s.height;
  ev.m_levels = s.levels;
  // Binding 0 of every early-vision kernel is read as a texel buffer (the downsample's is the pyramid
  // it writes through binding 1).
  // `input4`: a binding that reads binding 0's buffer again as RGBA32F (edges_sobel's binding 4).
  auto make = [&](gpu::Kernel& k, const char* name, uint32_t buffers, uint32_t pushBytes,
                  std::vector<gpu::SpecConstant> spec = {}, VkFormat input = VK_FORMAT_UNDEFINED,
                  uint32_t input4 = 0) -> core::Status {
    gpu::KernelDesc desc{name, buffers, 0, pushBytes, std::move(spec)};
    if (input != VK_FORMAT_UNDEFINED) desc.texels = {{0, input}};
    if (input4) desc.texels.push_back({input4, VK_FORMAT_R32G32B32A32_SFLOAT});
    auto r = gpu::Kernel::create(ctx, desc);
    if (!r) return r.error();
    k = std::move(r.value());
    return {};
  };
  constexpr VkFormat kRgba8 = VK_FORMAT_R32_UINT, kRgba = VK_FORMAT_R32G32B32A32_SFLOAT, kGray = VK_FORMAT_R32_SFLOAT;
  SACCADE_TRY(make(ev.m_resizeKernel, "frame_resize", 3, 16, {}, kRgba8));
  if (ev.row4()) SACCADE_TRY(make(ev.m_resizeRow4Kernel, "frame_resize", 3, 16, {gpu::specUint(0, 1u)}, kRgba8));
  SACCADE_TRY(make(ev.m_downsampleKernel, "foveate_downsample", 2, 24, {}, kRgba));
  SACCADE_TRY(make(ev.m_blendKernel, "foveate_blend", 4, 28, {}, kRgba));
  if (ev.row4()) {
    SACCADE_TRY(make(ev.m_blendBlock4Kernel, "foveate_blend", 4, 28, {gpu::specUint(0, 1u)}, kRgba));
    if (s.height % 4 == 0) {
      SACCADE_TRY(make(ev.m_blendPlanesKernel, "foveate_blend", 4, 28, {gpu::specUint(0, 1u), gpu::specUint(1, 1u)}, kRgba));
      SACCADE_TRY(make(ev.m_blendPlanesOnlyKernel, "foveate_blend", 4, 28,
                       {gpu::specUint(0, 1u), gpu::specUint(1, 1u), gpu::specUint(2, 0u)}, kRgba));
    }
  }
  SACCADE_TRY(make(ev.m_sobelKernel, "edges_sobel", 5, 12, {gpu::specUint(0, ev.row4() ? 1u : 0u)}, kGray, 4));
  SACCADE_TRY(make(ev.m_sobelMaskKernel, "edges_sobel", 5, 12, {gpu::specUint(0, ev.row4() ? 1u : 0u), gpu::specUint(1, 0u)},
                   kGray, 4));

  const VkDeviceSize px = static_cast<VkDeviceSize>(s.width) * static_cast<VkDeviceSize>(s.height);
  auto alloc = [&](Buffer& b, VkDeviceSize bytes, MemoryKind kind) -> core::Status {
    auto r = Buffer::create(ctx, bytes, kind);
    if (!r) return r.error();
    b = std::move(r.value());
    return {};
  };
  SACCADE_TRY(alloc(ev.m_input, 960 * 320 * 4, MemoryKind::Host));
  SACCADE_TRY(alloc(ev.m_pyramid, pyramidPixels(s.width, s.height, s.levels) * 16, MemoryKind::Device));
  SACCADE_TRY(alloc(ev.m_fovea, px * 16, MemoryKind::Device));
  const VkDeviceSize px4 = (px + 3) / 4 * 4;  // read as vec4s by edges_sobel and the dense CNN
  SACCADE_TRY(alloc(ev.m_gray, px4 * 4, MemoryKind::Device));
  SACCADE_TRY(alloc(ev.m_sharpGray, px4 * 4, MemoryKind::Device));
  SACCADE_TRY(alloc(ev.m_magnitude, px * 4, MemoryKind::Device));
  SACCADE_TRY(alloc(ev.m_mask, px4 * 4, MemoryKind::Host));  // read on the host by the Hough segment walk;
                                                              // hough_compact reads it as uvec4s
  SACCADE_TRY(alloc(ev.m_counter, 4, MemoryKind::Host));
  SACCADE_TRY(alloc(ev.m_noPlanes, 16, MemoryKind::Device));
  return ev;
}

core::Status EarlyVision::record(gpu::ComputeBatch& batch, const core::Frame& frame, core::Point2f gaze,
                                 const EarlyVisionSettings& s, const gpu::Buffer* aimPlanes, uint32_t planePitch,
                                 bool debugOutputs) {
  if (!frame.valid()) return core::makeError(core::ErrorCode::BadInput, "early vision: invalid frame");
  if (aimPlanes && (!blockBlend(s) || !m_blendPlanesKernel.valid() ||
                    aimPlanes->size() < VkDeviceSize{3} * planePitch * static_cast<VkDeviceSize>(m_height / 4) * 4 ||
                    planePitch < static_cast<uint32_t>(m_width / 4)))
    return core::makeError(core::ErrorCode::Runtime, "early vision: AIM planes need the 4x4 blend and a W/4 x H/4 planes buffer");
  if (s.width != m_width || s.height != m_height || s.levels != m_levels)
    return core::makeError(core::ErrorCode::Runtime, "early vision: shape changed; recreate the stage");
  const VkDeviceSize bytes = frame.rgba.size();
  if (bytes > m_input.size()) {
    auto r = Buffer::create(*m_ctx, bytes, MemoryKind::Host);
    if (!r) return r.error();
    m_input = std::move(r.value());
  }
  std::memcpy(m_input.mapped(), frame.rgba.data(), bytes);
  *static_cast<uint32_t*>(m_counter.mapped()) = 0;

  const uint32_t W = static_cast<uint32_t>(m_width), H = static_cast<uint32_t>(m_height);
  struct { uint32_t srcW, srcH, dstW, dstH; } resizePush{static_cast<uint32_t>(frame.width),
                                                          static_cast<uint32_t>(frame.height), W, H};
  // The resized frame is written straight into pyramid level 0, its gray into the sharp gray.
  // frame_resize's ROW4 pipeline when the frame is not wider than the working image (its 4 pixels'
  // taps then lie in 5 source columns).
  const bool resizeRow4 = row4() && static_cast<uint32_t>(frame.width) <= W;
  batch.dispatch(resizeRow4 ? m_resizeRow4Kernel : m_resizeKernel, {m_input, m_pyramid, m_sharpGray}, resizePush,
                 gpu::groupsFor(W, resizeRow4 ? 64 : 16), gpu::groupsFor(H, 16));
  batch.barrier();
  batch.mark("resize");

  uint32_t offset = 0;
  for (int l = 0; l + 1 < m_levels; ++l) {
    const uint32_t sw = std::max(1u, W >> l), sh = std::max(1u, H >> l);
    const uint32_t dw = std::max(1u, W >> (l + 1)), dh = std::max(1u, H >> (l + 1));
    struct { uint32_t srcOffset, srcW, srcH, dstOffset, dstW, dstH; } push{offset, sw, sh, offset + sw * sh, dw, dh};
    batch.dispatch(m_downsampleKernel, {m_pyramid, m_pyramid}, push, gpu::groupsFor(dw, 16), gpu::groupsFor(dh, 16));
    batch.barrier();
    offset += sw * sh;
  }
  struct { uint32_t W, H, levels; float gazeX, gazeY, invRadius; uint32_t planePitch; } blendPush{
      W, H, static_cast<uint32_t>(m_levels), gaze.x, gaze.y, 1.0f / std::max(s.radiusPx, 1e-3f), planePitch};
  // foveate_blend's BLOCK4 pipeline when rows are whole vec4s and the fovea is wide enough that a 4x4
  // block's pixels span less than one level (r > 4.25 px; 6 leaves a margin for log2's rounding);
  // its PLANES variants when it also writes AIM's planes (with or without the fovea).
  const bool block4 = blockBlend(s);
  const uint32_t blendLocal = block4 ? 64 : 16;
  const gpu::Kernel& blend = aimPlanes ? (debugOutputs ? m_blendPlanesKernel : m_blendPlanesOnlyKernel)
                             : block4  ? m_blendBlock4Kernel
                                       : m_blendKernel;
  batch.dispatch(blend, {m_pyramid, m_fovea, m_gray, aimPlanes ? *aimPlanes : m_noPlanes}, blendPush,
                 gpu::groupsFor(W, blendLocal), gpu::groupsFor(H, blendLocal));
  batch.barrier();
  batch.mark("foveate");

  struct { uint32_t W, H; float threshold; } sobelPush{W, H, s.sobelThreshold};
  batch.dispatch(debugOutputs ? m_sobelKernel : m_sobelMaskKernel, {m_gray, m_magnitude, m_mask, m_counter, m_gray}, sobelPush,
                 gpu::groupsFor(W, row4() ? 64 : 16), gpu::groupsFor(H, 16));
  batch.barrier();
  batch.mark("edges");
  return {};
}

core::Status EarlyVision::recordSharpGrayReadback(gpu::ComputeBatch& batch) {
  const VkDeviceSize bytes = static_cast<VkDeviceSize>(m_width) * static_cast<VkDeviceSize>(m_height) * 4;
  if (!m_sharpGrayHost.valid()) {
    auto r = Buffer::create(*m_ctx, bytes, MemoryKind::Host);
    if (!r) return r.error();
    m_sharpGrayHost = std::move(r.value());
  }
  batch.copy(m_sharpGray, m_sharpGrayHost, bytes);
  batch.barrier();
  return {};
}

uint32_t EarlyVision::edgeCount() const { return *static_cast<const uint32_t*>(m_counter.mapped()); }

namespace {
template <class T>
core::Status readInto(const gpu::GpuContext& ctx, const Buffer& b, std::vector<T>& out, size_t count) {
  out.resize(count);
  return gpu::downloadSpan(ctx, b, std::span<T>(out));
}
}  // namespace

core::Status EarlyVision::readWorking(std::vector<float>& v) const {
  return readInto(*m_ctx, m_pyramid, v, static_cast<size_t>(m_width) * static_cast<size_t>(m_height) * 4);
}
core::Status EarlyVision::readPyramid(std::vector<float>& v) const {
  return readInto(*m_ctx, m_pyramid, v, pyramidPixels(m_width, m_height, m_levels) * 4);
}
core::Status EarlyVision::readFovea(std::vector<float>& v) const {
  return readInto(*m_ctx, m_fovea, v, static_cast<size_t>(m_width) * static_cast<size_t>(m_height) * 4);
}
core::Status EarlyVision::readGray(std::vector<float>& v) const {
  return readInto(*m_ctx, m_gray, v, static_cast<size_t>(m_width) * static_cast<size_t>(m_height));
}

core::Status EarlyVision::readSharpGray(std::vector<float>& v) const {
  return readInto(*m_ctx, m_sharpGray, v, static_cast<size_t>(m_width) * static_cast<size_t>(m_height));
}
core::Status EarlyVision::readMagnitude(std::vector<float>& v) const {
  return readInto(*m_ctx, m_magnitude, v, static_cast<size_t>(m_width) * static_cast<size_t>(m_height));
}
core::Status EarlyVision::readMask(std::vector<uint32_t>& v) const {
  return readInto(*m_ctx, m_mask, v, static_cast<size_t>(m_width) * static_cast<size_t>(m_height));
}

}  // namespace saccade::vision
