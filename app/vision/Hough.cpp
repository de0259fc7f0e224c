// Implementation of the GPU Hough stage (Hough.h).
#include "vision/Hough.h"

#include <cassert>
#include <cstring>
#include <string>

namespace saccade::vision {

using gpu::Buffer;
using gpu::MemoryKind;

namespace {
constexpr uint32_t kVoteLocal = 256;  // hough_vote.comp's local size
constexpr uint32_t kVotePoints = 4;  // and its points per invocation (PPI)
}  // namespace

core::Result<Hough> Hough::create(const gpu::GpuContext& ctx, int width, int height, const HoughSettings& s) {
  Hough h;
  h.m_ctx = &ctx;
  h.m_width = width;
  h.m_height = height;
  h.m_shape = s;
  h.m_geometry = HoughGeometry::make(width, height, s);
  // input: binding 0 read as a texel buffer of this format.
  auto make = [&](gpu::Kernel& k, const char* name, uint32_t buffers, uint32_t pushBytes, uint32_t uniformMask,
                  VkFormat input, std::vector<gpu::SpecConstant> spec = {}) -> core::Status {
    std::vector<gpu::KernelDesc::TexelBinding> texels;
    if (input != VK_FORMAT_UNDEFINED) texels.push_back({0, input});
    auto r = gpu::Kernel::create(ctx, {name, buffers, 0, pushBytes, std::move(spec), uniformMask, std::move(texels)});
    if (!r) return r.error();
    k = std::move(r.value());
    return {};
  };
  SACCADE_TRY(make(h.m_compactKernel, "hough_compact", 3, 12, 0, VK_FORMAT_R32G32B32A32_UINT));
  if (h.m_geometry.nAngles < 1 || h.m_geometry.nAngles > 254)
    return core::makeError(core::ErrorCode::BadInput, "hough: the angle windows give " + std::to_string(h.m_geometry.nAngles) +
                                                          " angles (1..254)");
  SACCADE_TRY(make(h.m_argsKernel, "dispatch_args", 2, 8, 1u << 0, VK_FORMAT_UNDEFINED));  // the count: a uniform buffer
  SACCADE_TRY(make(h.m_voteKernel, "hough_vote", 4, 12, (1u << 1) | (1u << 2),  // count and angles: uniform buffers
                   VK_FORMAT_R32_UINT, {gpu::specUint(0, static_cast<uint32_t>(h.m_geometry.nAngles))}));
  SACCADE_TRY(make(h.m_peaksKernel, "hough_peaks", 3, 20, 0, VK_FORMAT_R32_UINT));
  auto alloc = [&](Buffer& b, VkDeviceSize bytes, MemoryKind kind, VkBufferUsageFlags extraUsage = 0) -> core::Status {
    auto r = Buffer::create(ctx, bytes, kind, extraUsage);
    if (!r) return r.error();
    b = std::move(r.value());
    return {};
  };
  const auto& g = h.m_geometry;
  SACCADE_TRY(alloc(h.m_points, static_cast<VkDeviceSize>(s.maxPoints) * 4, MemoryKind::Device));
  SACCADE_TRY(alloc(h.m_pointCount, 4, MemoryKind::Host, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT));
  SACCADE_TRY(alloc(h.m_voteArgs, 12, MemoryKind::Device, VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT));
  // hough_vote's uniform block: vec4[127], two (cos, sin) pairs each (nAngles <= 254, checked above).
  SACCADE_TRY(alloc(h.m_angles, 127 * 16, MemoryKind::Host, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT));
  SACCADE_TRY(alloc(h.m_accumulator, static_cast<VkDeviceSize>(g.nAngles) * static_cast<VkDeviceSize>(g.nRho) * 4, MemoryKind::Device));
  SACCADE_TRY(alloc(h.m_candidates, static_cast<VkDeviceSize>(s.maxCandidates) * 8, MemoryKind::Host));
  SACCADE_TRY(alloc(h.m_candidateCount, 4, MemoryKind::Host));
  std::memcpy(h.m_angles.mapped(), g.cosSin.data(), g.cosSin.size() * sizeof(float));
  return h;
}

void Hough::record(gpu::ComputeBatch& batch, const gpu::Buffer& mask) {
  assert(mask.size() >= (static_cast<VkDeviceSize>(m_width) * static_cast<VkDeviceSize>(m_height) + 3) / 4 * 16 &&
         "Hough::record: the mask buffer must hold ceil(W*H/4)*4 uints");
  const auto& g = m_geometry;
  const uint32_t W = static_cast<uint32_t>(m_width), H = static_cast<uint32_t>(m_height);
  const uint32_t maxPoints = static_cast<uint32_t>(m_shape.maxPoints);
  *static_cast<uint32_t*>(m_pointCount.mapped()) = 0;
  *static_cast<uint32_t*>(m_candidateCount.mapped()) = 0;
  batch.fill(m_accumulator, 0);
  struct { uint32_t W, H, maxPoints; } compactPush{W, H, maxPoints};
  batch.dispatch(m_compactKernel, {mask, m_points, m_pointCount}, compactPush, gpu::groupsFor(W * H, 4 * 256));
  batch.barrier();
  // kVotePoints points per invocation: the count is only known on the GPU, so a kernel writes the groups.
  struct { uint32_t perGroup, maxCount; } argsPush{kVoteLocal * kVotePoints, maxPoints};
  batch.dispatch(m_argsKernel, {m_pointCount, m_voteArgs}, argsPush, 1);
  batch.barrier();
  struct { uint32_t maxPoints, nRho; int32_t rhoOffset; } votePush{maxPoints, static_cast<uint32_t>(g.nRho), g.rhoOffset};
  batch.dispatchIndirect(m_voteKernel, {m_points, m_pointCount, m_angles, m_accumulator}, votePush, m_voteArgs);
  batch.barrier();
  const uint32_t cells = static_cast<uint32_t>(g.nAngles * g.nRho);
  struct { uint32_t nAngles, nRho, anglesPerWindow, minVotes, maxCandidates; } peaksPush{
      static_cast<uint32_t>(g.nAngles), static_cast<uint32_t>(g.nRho), static_cast<uint32_t>(g.anglesPerWindow),
      g.minVotes, static_cast<uint32_t>(m_shape.maxCandidates)};
  batch.dispatch(m_peaksKernel, {m_accumulator, m_candidates, m_candidateCount}, peaksPush, gpu::groupsFor(cells, 256));
  batch.barrier();
  batch.mark("hough");
}

std::vector<HoughPeak> Hough::peaks() const {
  const uint32_t found = std::min(*static_cast<const uint32_t*>(m_candidateCount.mapped()),
                                  static_cast<uint32_t>(m_shape.maxCandidates));
  return orderPeaks(m_candidates.as<const uint32_t>(), found);
}

std::vector<core::LineSegment> Hough::segments(std::span<const uint32_t> mask, const HoughSettings& settings) const {
  return extractSegments(peaks(), m_geometry, mask, m_width, m_height, settings);
}

core::Status Hough::readAccumulator(std::vector<uint32_t>& acc) const {
  acc.resize(static_cast<size_t>(m_geometry.nAngles) * static_cast<size_t>(m_geometry.nRho));
  return gpu::downloadSpan(*m_ctx, m_accumulator, std::span<uint32_t>(acc));
}

}  // namespace saccade::vision
