// Implementation of the AIM saliency GPU stage (Aim.h).
#include "vision/Aim.h"

#include <algorithm>

namespace saccade::vision {

using gpu::Buffer;
using gpu::MemoryKind;

namespace {
constexpr uint32_t kMaxFeaturesPerInvocation = 8;  // aim_project.comp's block of features
// aim_project_unrolled.comp: its uniform buffer (vec4[4096]), features per invocation and output
// rows per invocation, and the largest patch whose unrolled loops stay small enough to compile fast.
constexpr uint32_t kUnrolledBasisFloats = 16384;
constexpr uint32_t kUnrolledFeatures = 4, kUnrolledRows = 4, kUnrolledMaxPatch = 11;
// Planes rows are padded to a multiple of 4 floats (vec4 loads); the slack after the last plane
// covers the vec4s that out-of-range invocations of aim_project_unrolled read past the last row.
uint32_t pitchFor(int w) { return (static_cast<uint32_t>(w) + 3u) & ~3u; }
constexpr uint32_t kPlaneSlackFloats = 64;
// aim_histogram and aim_normalize read the min/max keys (bindings 1, 2) as uniform buffers, the
// per-feature ones as uvec4[16] (common/aim.glsl kAimMaxKeyVecs): room for kAimMaxFeatures keys.
constexpr uint32_t kKeysUniform = (1u << 1) | (1u << 2);
constexpr uint32_t kKeyBufferBytes = 16 * 16;
static_assert(kAimMaxFeatures * 4 <= static_cast<int>(kKeyBufferBytes), "common/aim.glsl kAimMaxKeyVecs must hold every feature's key");
}

core::Result<AimStage> AimStage::create(const gpu::GpuContext& ctx, const AimBasis& basis, int width, int height,
                                        const AimSettings& s) {
  SACCADE_TRY(basis.validate());
  // aim_project broadcasts the weights of 8 features from lanes 0..7 of each subgroup.
  if (ctx.info().subgroupSize != 0 && ctx.info().subgroupSize < kMaxFeaturesPerInvocation)
    return core::makeError(core::ErrorCode::NoDevice, "AIM: the device's subgroups have " +
                                                          std::to_string(ctx.info().subgroupSize) + " lanes, the projection needs 8");
  AimStage st;
  st.m_ctx = &ctx;
  st.m_geometry = aimGeometry(width, height, s.scale, basis.patch);
  st.m_features = basis.features;
  const AimGeometry& g = st.m_geometry;
  if (!g.ok())
    return core::makeError(core::ErrorCode::BadInput,
                           "AIM: the " + std::to_string(g.w) + "x" + std::to_string(g.h) + " AIM image (scale " +
                               std::to_string(s.scale) + ") is smaller than the " + std::to_string(g.p) + " px patch");
  const uint32_t K = static_cast<uint32_t>(basis.features), P = static_cast<uint32_t>(basis.patch);
  const uint32_t blocks = (K + kMaxFeaturesPerInvocation - 1) / kMaxFeaturesPerInvocation;
  const uint32_t KPAD = kMaxFeaturesPerInvocation * blocks;
  const uint32_t N = static_cast<uint32_t>(g.validCount());
  const uint32_t unrolledBlocks = (K + kUnrolledFeatures - 1) / kUnrolledFeatures;
  const uint32_t taps = static_cast<uint32_t>(basis.dims());
  st.m_unrolled = P <= kUnrolledMaxPatch && taps * kUnrolledFeatures * unrolledBlocks <= kUnrolledBasisFloats &&
                  ctx.info().limits.maxUniformBufferRange >= kUnrolledBasisFloats * 4;
  st.m_blocks = st.m_unrolled ? unrolledBlocks : blocks;
  st.m_histGroups = std::clamp<uint32_t>(gpu::groupsFor(N, 256 * 8), 1, 32);
  st.m_minmaxGroups = std::clamp<uint32_t>(gpu::groupsFor(N, 256 * 8), 1, 32);

  // input: binding 0 read as a texel buffer of this format (VK_FORMAT_UNDEFINED: a storage buffer).
  auto make = [&](gpu::Kernel& k, const char* name, uint32_t buffers, uint32_t pushBytes,
                  std::vector<gpu::SpecConstant> spec, uint32_t uniformMask = 0,
                  VkFormat input = VK_FORMAT_UNDEFINED) -> core::Status {
    gpu::KernelDesc desc{name, buffers, 0, pushBytes, std::move(spec), uniformMask};
    if (input != VK_FORMAT_UNDEFINED) desc.texels = {{0, input}};
    auto r = gpu::Kernel::create(ctx, desc);
    if (!r) return r.error();
    k = std::move(r.value());
    return {};
  };
  SACCADE_TRY(make(st.m_downscale, "aim_downscale", 2, 20, {}));
  if (st.m_unrolled)
    SACCADE_TRY(make(st.m_project, "aim_project_unrolled", 3, 20,
                     {gpu::specUint(0, K), gpu::specUint(1, P), gpu::specUint(2, kUnrolledFeatures),
                      gpu::specUint(3, kUnrolledRows)},
                     1u << 1, VK_FORMAT_R32G32B32A32_SFLOAT));
  else
    SACCADE_TRY(make(st.m_project, "aim_project", 3, 16,
                     {gpu::specUint(0, K), gpu::specUint(1, P), gpu::specUint(2, KPAD)}));
  constexpr VkFormat kFloats = VK_FORMAT_R32_SFLOAT;
  SACCADE_TRY(make(st.m_minmax, "aim_minmax", 3, 4, {}, 0, kFloats));
  SACCADE_TRY(make(st.m_histogram, "aim_histogram", 5, 12, {gpu::specUint(0, K), gpu::specUint(1, N % 4 == 0 ? 1u : 0u)},
                   kKeysUniform, kFloats));
  SACCADE_TRY(make(st.m_histSum, "aim_hist_sum", 3, 8, {}));
  {
    gpu::KernelDesc info{"aim_info", 3, 0, 4, {gpu::specUint(0, K)}, 0, {{0, VK_FORMAT_R32_UINT}, {1, VK_FORMAT_R32_SFLOAT}}};
    auto r = gpu::Kernel::create(ctx, info);
    if (!r) return r.error();
    st.m_info = std::move(r.value());
  }
  const uint32_t blurRow4 = g.vw % 4 == 0 ? 1u : 0u;  // aim_blur's 4-output path
  SACCADE_TRY(make(st.m_blurX, "aim_blur", 2, 16, {gpu::specUint(0, 1u), gpu::specUint(1, blurRow4)}, 0, kFloats));
  SACCADE_TRY(make(st.m_blurY, "aim_blur", 2, 16, {gpu::specUint(0, 0u), gpu::specUint(1, blurRow4)}, 0, kFloats));
  SACCADE_TRY(make(st.m_normalize, "aim_normalize", 4, 20, {}, kKeysUniform, kFloats));
  st.m_resampleRow4 = g.W % 4 == 0 && g.w <= g.W;  // aim_resample's 4-output path
  SACCADE_TRY(make(st.m_resample, "aim_resample", 2, 16, {gpu::specUint(0, st.m_resampleRow4 ? 1u : 0u)}, 0, kFloats));

  auto alloc = [&](Buffer& b, size_t bytes, VkBufferUsageFlags extraUsage = 0) -> core::Status {
    auto r = Buffer::create(ctx, std::max<size_t>(bytes, 4), MemoryKind::Device, extraUsage);
    if (!r) return r.error();
    b = std::move(r.value());
    return {};
  };
  const size_t dims = static_cast<size_t>(basis.dims());
  if (st.m_unrolled)
    SACCADE_TRY(alloc(st.m_basisT, kUnrolledBasisFloats * 4, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT));
  else
    SACCADE_TRY(alloc(st.m_basisT, dims * KPAD * 4));
  SACCADE_TRY(alloc(st.m_planes, (3u * pitchFor(g.w) * static_cast<size_t>(g.h) + kPlaneSlackFloats) * 4));
  SACCADE_TRY(alloc(st.m_featuresBuf, static_cast<size_t>(K) * N * 4));
  SACCADE_TRY(alloc(st.m_featMin, kKeyBufferBytes, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT));
  SACCADE_TRY(alloc(st.m_featMax, kKeyBufferBytes, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT));
  SACCADE_TRY(alloc(st.m_bins, static_cast<size_t>(K) * N * 4));
  SACCADE_TRY(alloc(st.m_partial, static_cast<size_t>(K) * st.m_histGroups * 256 * 4));
  SACCADE_TRY(alloc(st.m_hist, K * 256 * 4));
  SACCADE_TRY(alloc(st.m_table, K * 256 * 4));
  SACCADE_TRY(alloc(st.m_infoBuf, static_cast<size_t>(N) * 4));
  SACCADE_TRY(alloc(st.m_blurTmp, static_cast<size_t>(N) * 4));
  SACCADE_TRY(alloc(st.m_smoothed, static_cast<size_t>(N) * 4));
  SACCADE_TRY(alloc(st.m_infoMin, 4, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT));
  SACCADE_TRY(alloc(st.m_infoMax, 4, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT));
  SACCADE_TRY(alloc(st.m_map, static_cast<size_t>(g.w) * static_cast<size_t>(g.h) * 4));
  // Padded to whole vec4s: salient_max reads the map as vec4s.
  SACCADE_TRY(alloc(st.m_saliency, (static_cast<size_t>(g.W) * static_cast<size_t>(g.H) + 3) / 4 * 16));

  std::vector<float> basisT;
  if (st.m_unrolled) {
    basisT.assign(kUnrolledBasisFloats, 0.0f);
    for (size_t n = 0; n < K; ++n)
      for (size_t i = 0; i < dims; ++i)
        basisT[((n / kUnrolledFeatures) * dims + i) * kUnrolledFeatures + n % kUnrolledFeatures] =
            basis.rows[n * dims + i];
  } else {
    basisT.assign(dims * KPAD, 0.0f);
    for (size_t n = 0; n < K; ++n)
      for (size_t i = 0; i < dims; ++i) basisT[i * KPAD + n] = basis.rows[n * dims + i];
  }
  SACCADE_TRY(gpu::uploadSpan(ctx, st.m_basisT, std::span<const float>(basisT)));
  return st;
}

const gpu::Buffer* AimStage::quarterPlanes() const {
  const AimGeometry& g = m_geometry;
  return g.w * 4 == g.W && g.h * 4 == g.H ? &m_planes : nullptr;
}

uint32_t AimStage::planePitch() const { return pitchFor(m_geometry.w); }

core::Status AimStage::record(gpu::ComputeBatch& batch, const gpu::Buffer& fovea, const AimSettings& s,
                              bool planesWritten) {
  const AimGeometry& g = m_geometry;
  if (aimGeometry(g.W, g.H, s.scale, g.p).w != g.w || aimGeometry(g.W, g.H, s.scale, g.p).h != g.h)
    return core::makeError(core::ErrorCode::Runtime, "AIM: aim.scale changed; recreate the stage");
  if (fovea.size() < static_cast<VkDeviceSize>(g.W) * static_cast<VkDeviceSize>(g.H) * 16)
    return core::makeError(core::ErrorCode::Runtime, "AIM: the input buffer is smaller than W x H vec4");
  if (planesWritten && !quarterPlanes())
    return core::makeError(core::ErrorCode::Runtime, "AIM: planes written elsewhere need a W/4 x H/4 AIM image");
  const uint32_t W = static_cast<uint32_t>(g.W), H = static_cast<uint32_t>(g.H);
  const uint32_t w = static_cast<uint32_t>(g.w), h = static_cast<uint32_t>(g.h);
  const uint32_t vw = static_cast<uint32_t>(g.vw), vh = static_cast<uint32_t>(g.vh);
  const uint32_t K = static_cast<uint32_t>(m_features), N = vw * vh;

  batch.fill(m_featMin, 0xFFFFFFFFu);
  batch.fill(m_featMax, 0u);
  batch.fill(m_infoMin, 0xFFFFFFFFu);
  batch.fill(m_infoMax, 0u);
  const uint32_t pitch = pitchFor(g.w);
  struct { uint32_t W, H, w, h, pitch; } downPush{W, H, w, h, pitch};
  if (!planesWritten) {
    batch.dispatch(m_downscale, {fovea, m_planes}, downPush, gpu::groupsFor(w, 16), gpu::groupsFor(h, 16));
    batch.barrier();
  }
  if (m_unrolled) {
    for (uint32_t block = 0; block < m_blocks; ++block) {
      struct { uint32_t pitch, h, vw, vh, block; } projPush{pitch, h, vw, vh, block};
      batch.dispatch(m_project, {m_planes, m_basisT, m_featuresBuf}, projPush, gpu::groupsFor(vw, 8 * 4),
                     gpu::groupsFor(vh, 8 * kUnrolledRows));
    }
  } else {
    // aim_project reads rows of `w` floats: pass the pitch (reads stay below x + p - 1 < w).
    struct { uint32_t w, h, vw, vh; } projPush{pitch, h, vw, vh};
    batch.dispatch(m_project, {m_planes, m_basisT, m_featuresBuf}, projPush, gpu::groupsFor(vw, 8),
                   gpu::groupsFor(vh, 32), m_blocks);
  }
  batch.barrier();
  batch.mark("aim_project");

  batch.dispatch(m_minmax, {m_featuresBuf, m_featMin, m_featMax}, N, m_minmaxGroups, K);
  batch.barrier();
  struct { uint32_t count, G, global; } histPush{N, m_histGroups, s.scaling == AimScaling::Global ? 1u : 0u};
  batch.dispatch(m_histogram, {m_featuresBuf, m_featMin, m_featMax, m_bins, m_partial}, histPush, m_histGroups, K);
  batch.barrier();
  struct { uint32_t count, G; } sumPush{N, m_histGroups};
  batch.dispatch(m_histSum, {m_partial, m_hist, m_table}, sumPush, K);
  batch.barrier();
  batch.mark("aim_histogram");

  batch.dispatch(m_info, {m_bins, m_table, m_infoBuf}, N, gpu::groupsFor(N, 256));
  batch.barrier();
  batch.mark("aim_info");

  m_lastBlur = s.blur;
  const Buffer* smoothed = &m_infoBuf;
  if (s.blur) {
    const float sigma = s.blurSigmaPx * static_cast<float>(g.w) / static_cast<float>(g.W);
    struct { uint32_t vw, vh; int32_t radius; float sigma; } blurPush{vw, vh, aimBlurRadius(sigma), sigma};
    const uint32_t blurGroupsX = gpu::groupsFor(vw, vw % 4 == 0 ? 64 : 16);
    batch.dispatch(m_blurX, {m_infoBuf, m_blurTmp}, blurPush, blurGroupsX, gpu::groupsFor(vh, 16));
    batch.barrier();
    batch.dispatch(m_blurY, {m_blurTmp, m_smoothed}, blurPush, blurGroupsX, gpu::groupsFor(vh, 16));
    batch.barrier();
    smoothed = &m_smoothed;
  }
  batch.dispatch(m_minmax, {*smoothed, m_infoMin, m_infoMax}, N, m_minmaxGroups, 1);
  batch.barrier();
  struct { uint32_t w, h, vw, vh, border; } normPush{w, h, vw, vh, static_cast<uint32_t>(g.p / 2)};
  batch.dispatch(m_normalize, {*smoothed, m_infoMin, m_infoMax, m_map}, normPush, gpu::groupsFor(w, 16),
                 gpu::groupsFor(h, 16));
  batch.barrier();
  struct { uint32_t w, h, W, H; } resPush{w, h, W, H};
  batch.dispatch(m_resample, {m_map, m_saliency}, resPush, gpu::groupsFor(W, m_resampleRow4 ? 64 : 16),
                 gpu::groupsFor(H, 16));
  batch.barrier();
  batch.mark("aim_output");
  return {};
}

namespace {
template <class T>
core::Status readInto(const gpu::GpuContext& ctx, const Buffer& b, std::vector<T>& out, size_t count) {
  out.resize(count);
  return gpu::downloadSpan(ctx, b, std::span<T>(out));
}
size_t sz(int v) { return static_cast<size_t>(v); }
}  // namespace

core::Status AimStage::readSaliency(std::vector<float>& v) const {
  return readInto(*m_ctx, m_saliency, v, sz(m_geometry.W) * sz(m_geometry.H));
}
core::Status AimStage::readMap(std::vector<float>& v) const {
  return readInto(*m_ctx, m_map, v, sz(m_geometry.w) * sz(m_geometry.h));
}
core::Status AimStage::readPlanes(std::vector<float>& v) const {
  const size_t w = sz(m_geometry.w), rows = 3 * sz(m_geometry.h), pitch = pitchFor(m_geometry.w);
  std::vector<float> padded;
  SACCADE_TRY(readInto(*m_ctx, m_planes, padded, rows * pitch));
  v.resize(rows * w);
  for (size_t y = 0; y < rows; ++y) std::copy_n(padded.begin() + static_cast<std::ptrdiff_t>(y * pitch), w,
                                                v.begin() + static_cast<std::ptrdiff_t>(y * w));
  return {};
}
core::Status AimStage::readFeatures(std::vector<float>& v) const {
  return readInto(*m_ctx, m_featuresBuf, v, sz(m_features) * sz(m_geometry.validCount()));
}
core::Status AimStage::readHistograms(std::vector<uint32_t>& v) const {
  return readInto(*m_ctx, m_hist, v, sz(m_features) * 256);
}
core::Status AimStage::readInfo(std::vector<float>& v) const {
  return readInto(*m_ctx, m_infoBuf, v, sz(m_geometry.validCount()));
}
core::Status AimStage::readSmoothed(std::vector<float>& v) const {
  return readInto(*m_ctx, m_lastBlur ? m_smoothed : m_infoBuf, v, sz(m_geometry.validCount()));
}

}  // namespace saccade::vision
