// Implementation of the GPU CNN stage (CnnStage.h).
#include "vision/CnnStage.h"

#include <algorithm>
#include <cstring>

namespace saccade::vision {

using gpu::Buffer;
using gpu::MemoryKind;
using gpu::specUint;

namespace {
constexpr uint32_t kPatchLocal = 256;
constexpr uint32_t kClassifyLocal = 64;
constexpr uint32_t kWeightsUniform = 1u << 1;  // the dense kernels read the weights (binding 1) as a uniform buffer

core::Status alloc(const gpu::GpuContext& ctx, Buffer& b, VkDeviceSize bytes, MemoryKind kind,
                   VkBufferUsageFlags extraUsage = 0) {
  auto r = Buffer::create(ctx, bytes, kind, extraUsage);
  if (!r) return r.error();
  b = std::move(r.value());
  return {};
}
core::Status makeKernel(const gpu::GpuContext& ctx, gpu::Kernel& k, gpu::KernelDesc desc) {
  auto r = gpu::Kernel::create(ctx, desc);
  if (!r) return r.error();
  k = std::move(r.value());
  return {};
}
// Dense map geometry for a W x H image: the maps' extents SW x SH (patch positions), and the padded
// gray image G (cnn_pad.comp): rows of GP floats, GH rows (cnn_conv1 reads G rows y..y+K1 and
// columns x0..x0+11 for outputs y < SH-1, x0 < SW-1).
uint32_t denseW(uint32_t W) { return W + kCnnPatch - kCnnK1; }
uint32_t denseH(uint32_t H) { return H + kCnnPatch - kCnnK1; }
uint32_t denseStride(uint32_t W) { return (denseW(W) + 3u) & ~3u; }
uint32_t padStride(uint32_t W) { return denseStride(W) + 16u; }
uint32_t padRows(uint32_t H) { return denseH(H) + kCnnK1 - 1u; }
// The row stride of the pooled (Q) and conv2 (T) maps: each row split by column parity into halves
// of a multiple of 4 floats (cnn_conv1.comp, cnn_conv2.comp): a conv2 run reads 2 vec4s of one
// half per Q row and writes one vec4 of one half per T map.
uint32_t mapHalf(uint32_t W) { return ((denseW(W) + 1u) / 2u + 3u) & ~3u; }
uint32_t mapStride(uint32_t W) { return 2u * mapHalf(W); }
// Floats after the last map plane: cnn_conv2 reads up to 8 floats past a row's half for outputs
// beyond the valid width (not stored).
constexpr uint32_t kMapSlackFloats = 16;
// Dense blocks, the unit the host lists and one invocation computes: 4 x 4 positions of Q
// (cnn_conv1), 4 outputs of one column parity in one row of T (cnn_conv2: x = 2 (4 bx + i) + p; the
// T grid has two rows per map row, 2 y + p) and one vec4 x 4 rows of G (cnn_pad). A sample at
// centre (cx, cy) reads T only at cx's column parity in rows of cy's parity, so listing T that way
// computes each needed output about once instead of ~2.5x (8 x 4 blocks of both column parities,
// with the rows per parity).
constexpr uint32_t kQBlockW = 4, kTRun = 4, kBlockH = 4;
constexpr uint32_t kConvLocal = 32;  // invocations per cnn_conv1 / cnn_conv2 workgroup
constexpr uint32_t kConv2Entries = 4;  // listed entries per cnn_conv2 invocation (its E)
constexpr uint32_t kPadLocal = 64;   // cnn_pad.comp's local size
// A sample at clamped centre (cx, cy) reads conv2 outputs T in [c, c+19) and pooled maps Q in
// [c, c+25) per axis (see cnn_conv1.comp; ref/CnnRef.cpp); a Q block at (bx, by) reads G vec4
// columns bx .. bx+2 and rows 4 by .. 4 by + 8 (G blocks by .. by+2).
constexpr uint32_t kSpanT = 2 * (kCnnConv2 - 1) + 1, kSpanQ = kSpanT + 2 * (kCnnK2 - 1);
constexpr uint32_t kGReach = 2;
enum Level { kG = 0, kQ = 1, kT = 2, kLevels = 3 };

struct BlockGrid {
  uint32_t w[kLevels], h[kLevels];
  uint32_t size(int level) const { return w[level] * h[level]; }
  uint32_t base(int level) const { return level == 0 ? 0 : base(level - 1) + size(level - 1); }
};
BlockGrid blockGrid(uint32_t SW, uint32_t SH, uint32_t GP, uint32_t GH) {
  return {{GP / 4, (SW + kQBlockW - 1) / kQBlockW, ((SW + 1) / 2 + kTRun - 1) / kTRun},
          {(GH + kBlockH - 1) / kBlockH, (SH + kBlockH - 1) / kBlockH, 2 * SH}};
}

// Clears the marks of the blocks computed on this image before (`computed`; sized on first use)
// and, with `add`, records the rest as computed.
// Marks are 0 or 1, so 8 at a time as one word: m & ~c clears the computed ones (the compiler does
// not vectorize the byte loop: the two byte arrays may alias).
void dropComputed(std::vector<uint8_t>& marks, std::vector<uint8_t>& computed, bool add = true) {
  if (computed.size() != marks.size()) computed.assign(marks.size(), 0);
  uint8_t* m = marks.data();
  uint8_t* c = computed.data();
  const size_t n = marks.size();
  size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    uint64_t mw, cw;
    std::memcpy(&mw, m + i, 8);
    std::memcpy(&cw, c + i, 8);
    mw &= ~cw;
    std::memcpy(m + i, &mw, 8);
    if (add) {
      cw |= mw;
      std::memcpy(c + i, &cw, 8);
    }
  }
  for (; i < n; ++i) {
    m[i] &= static_cast<uint8_t>(!c[i]);
    if (add) c[i] |= m[i];
  }
}

// f(i) for every nonzero mark, in order; skips 8 zero marks at a time (the grids are mostly empty:
// ~110 k marks at 1024x256, a few thousand set in a frame's first pass, tens in its later ones).
template <class F>
void forEachMarked(const std::vector<uint8_t>& marks, F&& f) {
  const size_t n = marks.size();
  size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    uint64_t word;
    std::memcpy(&word, marks.data() + i, 8);
    if (word == 0) continue;
    for (size_t j = i; j < i + 8; ++j)
      if (marks[j]) f(j);
  }
  for (; i < n; ++i)
    if (marks[i]) f(i);
}

// The Q blocks T run `bx` of T grid row `row` (2 y + p) reads, all 4 outputs: columns 8 bx + p +
// 2 (r + v) and rows y + 2 u (r, u, v < 4); f(first, last Q column block, Q row block) per row.
template <class F>
void runFootprint(const BlockGrid& grid, uint32_t row, uint32_t bx, F&& f) {
  constexpr uint32_t kReach = 2 * (kTRun - 1) + 2 * (kCnnK2 - 1);
  const uint32_t y = row / 2, x0 = 2 * kTRun * bx + row % 2;
  const uint32_t qx0 = std::min(x0 / kQBlockW, grid.w[kQ] - 1), qx1 = std::min((x0 + kReach) / kQBlockW, grid.w[kQ] - 1);
  const uint32_t qy1 = std::min((y + 2 * (kCnnK2 - 1)) / kBlockH, grid.h[kQ] - 1);
  for (uint32_t qy = std::min(y / kBlockH, grid.h[kQ] - 1); qy <= qy1; ++qy) f(qx0, qx1, qy);
}

// The G, Q and T block lists (x | y << 16, row-major) written at their grid bases into `out`;
// counts[kLevels]. Without samples (null) every block is listed. `computed` (per level; emptied
// for a new image) drops the blocks computed on this image before and takes the listed ones; a T
// run counts as computed only when the Q blocks of all its 4 outputs are (the samples' Q spans
// cover only the outputs they read), so a later pass recomputes a run it needs more of.
void buildBlockLists(const CnnSample* samples, uint32_t n, uint32_t W, uint32_t H, const BlockGrid& grid,
                     std::vector<uint8_t> marks[kLevels], std::vector<uint8_t> computed[kLevels], uint32_t* out,
                     uint32_t counts[kLevels]) {
  for (int level = 0; level < kLevels; ++level) marks[level].assign(grid.size(level), static_cast<uint8_t>(samples ? 0 : 1));
  if (samples) {
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t cx = std::min(samples[i].x, W - 1), cy = std::min(samples[i].y, H - 1);
      const uint32_t qx1 = std::min((cx + kSpanQ - 1) / kQBlockW, grid.w[kQ] - 1);
      const uint32_t qy1 = std::min((cy + kSpanQ - 1) / kBlockH, grid.h[kQ] - 1);
      for (uint32_t y = cy / kBlockH; y <= qy1; ++y)
        std::fill_n(marks[kQ].begin() + y * grid.w[kQ] + cx / kQBlockW, qx1 - cx / kQBlockW + 1, uint8_t{1});
      // T: rows cy + 2 a and columns cx + 2 b (a, b < kCnnConv2), the runs of cx's parity holding them.
      const uint32_t tx0 = (cx / 2) / kTRun, tx1 = std::min((cx / 2 + kCnnConv2 - 1) / kTRun, grid.w[kT] - 1);
      for (uint32_t a = 0; a < kCnnConv2; ++a) {
        const uint32_t row = std::min(cy + 2 * a, grid.h[kT] / 2 - 1) * 2 + cx % 2;
        std::fill_n(marks[kT].begin() + row * grid.w[kT] + tx0, tx1 - tx0 + 1, uint8_t{1});
      }
    }
  }
  dropComputed(marks[kQ], computed[kQ]);
  dropComputed(marks[kT], computed[kT], false);
  forEachMarked(marks[kT], [&](size_t i) {  // the listed runs whose whole footprint is computed
    const uint32_t row = static_cast<uint32_t>(i / grid.w[kT]), bx = static_cast<uint32_t>(i % grid.w[kT]);
    bool whole = true;
    runFootprint(grid, row, bx, [&](uint32_t qx0, uint32_t qx1, uint32_t qy) {
      for (uint32_t qx = qx0; qx <= qx1; ++qx) whole = whole && computed[kQ][qy * grid.w[kQ] + qx];
    });
    computed[kT][i] = whole;
  });
  forEachMarked(marks[kQ], [&](size_t i) {  // G: what the marked Q blocks read
    const uint32_t y = static_cast<uint32_t>(i / grid.w[kQ]), x = static_cast<uint32_t>(i % grid.w[kQ]);
    for (uint32_t gy = y; gy <= std::min(y + kGReach, grid.h[kG] - 1); ++gy)
      std::fill_n(marks[kG].begin() + gy * grid.w[kG] + x, std::min(kGReach + 1, grid.w[kG] - x), uint8_t{1});
  });
  dropComputed(marks[kG], computed[kG]);
  for (int level = 0; level < kLevels; ++level) {  // row-major: x | y << 16
    uint32_t* dst = out + grid.base(level);
    uint32_t count = 0;
    const uint32_t w = grid.w[level];
    forEachMarked(marks[level], [&](size_t i) {
      dst[count++] = static_cast<uint32_t>(i % w) | (static_cast<uint32_t>(i / w) << 16);
    });
    counts[level] = count;
  }
}
}  // namespace

core::Result<CnnStage> CnnStage::create(const gpu::GpuContext& ctx, const CnnWeights& weights,
                                        uint32_t maxSamples, CnnMode mode, uint32_t workgroupSize) {
  if (maxSamples == 0 || maxSamples > 65535)
    return core::makeError(core::ErrorCode::BadInput, "cnn: max samples must be 1..65535");
  if (workgroupSize == 0 || workgroupSize > 256)
    return core::makeError(core::ErrorCode::BadInput, "cnn: workgroup size must be 1..256");
  CnnStage st;
  st.m_ctx = &ctx;
  st.m_maxSamples = maxSamples;
  st.m_mode = mode;
  const CnnLayout& L = weights.layout;
  if (!L.valid()) return core::makeError(core::ErrorCode::BadInput, "cnn: unsupported map counts");
  st.m_layout = L;
  const uint32_t M1 = static_cast<uint32_t>(L.maps1), M2 = static_cast<uint32_t>(L.maps2);
  // The weights as a uniform buffer of vec4s (common/cnn.glsl: its length is specialization 7).
  const uint32_t weightVec4s = (static_cast<uint32_t>(L.count()) + 3u) / 4u;
  const auto& limits = ctx.info().limits;
  if (weightVec4s * 16u > limits.maxUniformBufferRange)
    return core::makeError(core::ErrorCode::BadInput, "cnn: " + std::to_string(L.count()) +
                                                          " weights exceed the device's uniform buffer range");
  SACCADE_TRY(makeKernel(ctx, st.m_patchKernel, {"cnn_patches", 3, 0, 12, {specUint(0, kPatchLocal), specUint(1, kCnnPatch)}}));
  if (mode == CnnMode::PerPatch) {
    // cnn_forward's shared memory: the patch, the weights, the pooled conv1 maps, features, outputs.
    const uint32_t sharedBytes = 4u * (kCnnPatchPixels + static_cast<uint32_t>(L.count()) + M1 * kCnnPool1 * kCnnPool1 +
                                       static_cast<uint32_t>(L.features()) + kCnnClasses);
    if (sharedBytes > limits.maxComputeSharedMemorySize)
      return core::makeError(core::ErrorCode::BadInput, "cnn: per_patch mode needs " + std::to_string(sharedBytes) +
                                                            " bytes of shared memory for this net; use cnn.mode = dense");
    SACCADE_TRY(makeKernel(ctx, st.m_forwardKernel,
                           {"cnn_forward", 4, 0, 4,
                            {specUint(0, workgroupSize), specUint(1, kCnnPatch), specUint(2, M1), specUint(3, kCnnK1),
                             specUint(4, M2), specUint(5, kCnnK2), specUint(6, kCnnClasses)}}));
  } else {
    SACCADE_TRY(makeKernel(ctx, st.m_padKernel, {"cnn_pad", 3, 0, 24, {specUint(0, kCnnPatch)}, 0, {{0, VK_FORMAT_R32_SFLOAT}}}));
    SACCADE_TRY(makeKernel(ctx, st.m_conv1Kernel,
                           {"cnn_conv1", 4, 0, 24,
                            {specUint(0, kConvLocal), specUint(2, M1), specUint(3, kCnnK1), specUint(7, weightVec4s)},
                            kWeightsUniform,
                            {{0, VK_FORMAT_R32G32B32A32_SFLOAT}}}));
    SACCADE_TRY(makeKernel(ctx, st.m_conv2Kernel,
                           {"cnn_conv2", 4, 0, 24,
                            {specUint(0, kConvLocal), specUint(2, M1), specUint(3, kCnnK1), specUint(4, M2),
                             specUint(5, kCnnK2), specUint(7, weightVec4s)},
                            kWeightsUniform,
                            {{0, VK_FORMAT_R32G32B32A32_SFLOAT}}}));
    SACCADE_TRY(makeKernel(ctx, st.m_classifyKernel,
                           {"cnn_classify", 5, 0, 20,
                            {specUint(0, kClassifyLocal), specUint(1, M1), specUint(2, kCnnK1), specUint(3, M2),
                             specUint(4, kCnnK2), specUint(5, kCnnClasses), specUint(6, kCnnPool2), specUint(7, weightVec4s)},
                            1u << 2,  // weights at binding 2: a uniform buffer
                            {{0, VK_FORMAT_R32_SFLOAT}}}));
  }
  const VkDeviceSize n = maxSamples;
  SACCADE_TRY(alloc(ctx, st.m_samples, n * sizeof(CnnSample), MemoryKind::Host));
  if (mode == CnnMode::PerPatch) SACCADE_TRY(alloc(ctx, st.m_patches, n * kCnnPatchPixels * 4, MemoryKind::Device));
  // Bound as a storage buffer (cnn_forward) and as a uniform buffer of vec4s (the dense kernels).
  SACCADE_TRY(alloc(ctx, st.m_weights, VkDeviceSize{weightVec4s} * 16, MemoryKind::Device, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT));
  SACCADE_TRY(alloc(ctx, st.m_scores, n * kCnnClasses * 4, MemoryKind::Host));
  SACCADE_TRY(alloc(ctx, st.m_classes, n * 4, MemoryKind::Host));
  SACCADE_TRY(st.setWeights(weights));
  return st;
}

core::Status CnnStage::setWeights(const CnnWeights& w) {
  if (!(w.layout == m_layout) || w.params.size() != static_cast<size_t>(m_layout.count()))
    return core::makeError(core::ErrorCode::BadInput, "cnn: the weights' map counts differ from the stage's; recreate the stage");
  return gpu::uploadSpan(*m_ctx, m_weights, std::span<const float>(w.params));
}

core::Status CnnStage::record(gpu::ComputeBatch& batch, const Buffer& gray, int width, int height,
                              std::span<const CnnSample> samples, CnnImage image) {
  if (samples.size() > m_maxSamples)
    return core::makeError(core::ErrorCode::BadInput, "cnn: " + std::to_string(samples.size()) +
                                                          " samples exceed the maximum of " +
                                                          std::to_string(m_maxSamples));
  if (!samples.empty()) std::memcpy(m_samples.mapped(), samples.data(), samples.size_bytes());
  return recordImpl(batch, gray, width, height, m_samples, static_cast<uint32_t>(samples.size()), samples.data(), image);
}

core::Status CnnStage::record(gpu::ComputeBatch& batch, const Buffer& gray, int width, int height,
                              const Buffer& samples, uint32_t count) {
  return recordImpl(batch, gray, width, height, samples, count, nullptr, CnnImage::New);
}

core::Status CnnStage::recordImpl(gpu::ComputeBatch& batch, const Buffer& gray, int width, int height,
                                  const Buffer& samples, uint32_t count, const CnnSample* hostSamples,
                                  CnnImage image) {
  if (width < 1 || height < 1 || gray.size() < static_cast<VkDeviceSize>(width) * static_cast<VkDeviceSize>(height) * 4)
    return core::makeError(core::ErrorCode::BadInput, "cnn: gray buffer smaller than the image size");
  if (count > m_maxSamples || samples.size() < static_cast<VkDeviceSize>(count) * sizeof(CnnSample))
    return core::makeError(core::ErrorCode::BadInput, "cnn: too many samples for the stage or the sample buffer");
  m_count = count;
  if (image == CnnImage::New)
    for (auto& c : m_computed) c.clear();
  if (count == 0) {
    batch.mark("cnn");
    return {};
  }
  const uint32_t W = static_cast<uint32_t>(width), H = static_cast<uint32_t>(height);
  if (m_mode == CnnMode::PerPatch) {
    struct { uint32_t W, H, N; } patchPush{W, H, count};
    batch.dispatch(m_patchKernel, {gray, samples, m_patches}, patchPush,
                   gpu::groupsFor(count * static_cast<uint32_t>(kCnnPatchPixels), kPatchLocal));
    batch.barrier();
    batch.dispatch(m_forwardKernel, {m_patches, m_weights, m_scores, m_classes}, count, count);
    batch.barrier();
    batch.mark("cnn");
    return {};
  }
  const uint32_t SW = denseW(W), SH = denseH(H), QP = mapStride(W), GP = padStride(W), GH = padRows(H);
  const BlockGrid grid = blockGrid(SW, SH, GP, GH);
  if (m_denseW != 0 && (W != m_denseW || H != m_denseH))
    return core::makeError(core::ErrorCode::Runtime, "cnn: image size changed; recreate the stage");
  if (m_denseW == 0) {  // first record: the dense maps are sized for this image (fixed from now on)
    const VkDeviceSize plane = static_cast<VkDeviceSize>(QP) * SH;
    SACCADE_TRY(alloc(*m_ctx, m_g, static_cast<VkDeviceSize>(GP) * GH * 4, MemoryKind::Device));
    SACCADE_TRY(alloc(*m_ctx, m_q, (plane * static_cast<VkDeviceSize>(m_layout.maps1) + kMapSlackFloats) * 4, MemoryKind::Device));
    const VkDeviceSize tPlane = static_cast<VkDeviceSize>(mapStride(W)) * SH;
    SACCADE_TRY(alloc(*m_ctx, m_t, tPlane * static_cast<VkDeviceSize>(m_layout.maps2) * 4, MemoryKind::Device));
    SACCADE_TRY(alloc(*m_ctx, m_blocks, static_cast<VkDeviceSize>(grid.base(kLevels)) * 4, MemoryKind::Host));
    m_denseW = W;
    m_denseH = H;
  }
  // Block lists from the host's copy of the samples (every block without one).
  uint32_t counts[kLevels];
  buildBlockLists(hostSamples, count, W, H, grid, m_blockMarks, m_computed, static_cast<uint32_t*>(m_blocks.mapped()),
                  counts);
  struct { uint32_t W, H, GP4, GH, blockBase, count; } padPush{W, H, GP / 4, GH, grid.base(kG), counts[kG]};
  if (counts[kG] > 0) batch.dispatch(m_padKernel, {gray, m_g, m_blocks}, padPush, gpu::groupsFor(counts[kG] * kBlockH, kPadLocal));
  batch.barrier();
  struct { uint32_t SW, SH, GP4, QP2, blockBase, count; } conv1Push{SW, SH, GP / 4, QP / 2, grid.base(kQ), counts[kQ]};
  if (counts[kQ] > 0)
    batch.dispatch(m_conv1Kernel, {m_g, m_weights, m_q, m_blocks}, conv1Push, gpu::groupsFor(counts[kQ], kConvLocal));
  batch.barrier();
  const uint32_t TP = mapStride(W);
  struct { uint32_t SW, SH, QP4, TP4, blockBase, count; } conv2Push{SW, SH, QP / 4, TP / 4, grid.base(kT), counts[kT]};
  if (counts[kT] > 0)
    batch.dispatch(m_conv2Kernel, {m_q, m_weights, m_t, m_blocks}, conv2Push,
                   gpu::groupsFor(counts[kT], kConvLocal * kConv2Entries));
  batch.barrier();
  struct { uint32_t W, H, TP, SH, N; } classifyPush{W, H, TP, SH, count};
  batch.dispatch(m_classifyKernel, {m_t, samples, m_weights, m_scores, m_classes}, classifyPush,
                 gpu::groupsFor(count, kClassifyLocal));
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

core::Status CnnStage::readPatches(const Buffer& gray, int width, int height, std::span<const CnnSample> samples,
                                   std::vector<float>& patches) {
  if (width < 1 || height < 1 || gray.size() < static_cast<VkDeviceSize>(width) * static_cast<VkDeviceSize>(height) * 4)
    return core::makeError(core::ErrorCode::BadInput, "cnn: gray buffer smaller than the image size");
  const uint32_t n = static_cast<uint32_t>(std::min<size_t>(samples.size(), m_maxSamples));
  patches.resize(static_cast<size_t>(n) * kCnnPatchPixels);
  if (n == 0) return {};
  std::memcpy(m_samples.mapped(), samples.data(), n * sizeof(CnnSample));
  if (!m_patches.valid())
    SACCADE_TRY(alloc(*m_ctx, m_patches, static_cast<VkDeviceSize>(m_maxSamples) * kCnnPatchPixels * 4, MemoryKind::Device));
  struct { uint32_t W, H, N; } push{static_cast<uint32_t>(width), static_cast<uint32_t>(height), n};
  SACCADE_TRY(gpu::submitOnce(*m_ctx, [&](gpu::ComputeBatch& b) {
    b.dispatch(m_patchKernel, {gray, m_samples, m_patches}, push, gpu::groupsFor(n * static_cast<uint32_t>(kCnnPatchPixels), kPatchLocal));
    b.barrier();
  }));
  return gpu::downloadSpan(*m_ctx, m_patches, std::span<float>(patches));
}

}  // namespace saccade::vision
