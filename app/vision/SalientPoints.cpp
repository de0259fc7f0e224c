// Implementation of salient-point selection and sampling (SalientPoints.h).
#include "vision/SalientPoints.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <emmintrin.h>

namespace saccade::vision {

core::Status declareSalientParams(core::ParamRegistry& r) {
  SACCADE_TRY(r.declareFloat("salient.fraction", 0.5, 0.0, 1.0, "", "Local maxima need saliency of at least this fraction of the maximum."));
  SACCADE_TRY(r.declareInt("salient.inhibit_px", 20, 1, 256, "px", "Side of the square inhibited around each accepted salient point."));
  SACCADE_TRY(r.declareInt("salient.max_points", 100, 1, 100, "", "Most salient points per frame."));
  SACCADE_TRY(r.declareInt("salient.samples_per_point", 50, 1, 50, "", "CNN sample points drawn around each salient point."));
  SACCADE_TRY(r.declareFloat("salient.sample_sigma_px", 6.0, 0.5, 64.0, "px", "Standard deviation of the sample points around a salient point."));
  SACCADE_TRY(r.declareFloat("salient.roof_step_px", 10.0, 0.0, 256.0, "px", "Roof samples: one CNN sample every this many px along each horizontal Hough segment, roof_dy_px above it, where crates stand (0 = none)."));
  SACCADE_TRY(r.declareFloat("salient.roof_extend_px", 96.0, 0.0, 1024.0, "px", "The roof samples continue this far past both ends of each horizontal Hough segment, on its line (working px; 0 = the segment only): a building top goes on where the segment walk stopped, often at the crate standing on it (app/vision/CNN.md)."));
  SACCADE_TRY(r.declareFloat("salient.roof_bottom_px", 4.0, 0.0, 1024.0, "px", "The roof samples also run along the whole width as if a building top lay this many working px above the image's bottom edge (0 = not): a crate standing on a roof at the bottom rows, whose edge gives no Hough segment, gets samples too (app/vision/CNN.md)."));
  SACCADE_TRY(r.declareFloat("salient.roof_dy_px", 12.0, 0.0, 128.0, "px", "How far above a horizontal Hough segment the roof samples lie, working px (the rooftop crates are 16-29 px tall)."));
  return {};
}

SalientSettings SalientSettings::from(const core::ParamRegistry& r) {
  SalientSettings s;
  s.fraction = r.real("salient.fraction");
  s.inhibitPx = r.integer32("salient.inhibit_px");
  s.maxPoints = r.integer32("salient.max_points");
  s.samplesPerPoint = r.integer32("salient.samples_per_point");
  s.sampleSigmaPx = r.real("salient.sample_sigma_px");
  s.roofStepPx = r.real("salient.roof_step_px");
  s.roofDyPx = r.real("salient.roof_dy_px");
  s.roofExtendPx = r.real("salient.roof_extend_px");
  s.roofBottomPx = r.real("salient.roof_bottom_px");
  return s;
}

std::vector<core::SalientPoint> selectSalientPoints(std::vector<SalientCandidate> c, float maxValue,
                                                    const SalientSettings& s) {
  std::sort(c.begin(), c.end(), [](const SalientCandidate& a, const SalientCandidate& b) {
    if (a.value != b.value) return a.value > b.value;
    if (a.y != b.y) return a.y < b.y;
    return a.x < b.x;
  });
  std::vector<core::SalientPoint> out;
  const int half = s.inhibitPx / 2;
  for (const auto& k : c) {
    if (static_cast<int>(out.size()) >= s.maxPoints) break;
    const bool inhibited = std::any_of(out.begin(), out.end(), [&](const core::SalientPoint& p) {
      return std::abs(static_cast<int>(k.x) - static_cast<int>(p.x)) < half &&
             std::abs(static_cast<int>(k.y) - static_cast<int>(p.y)) < half;
    });
    if (!inhibited)
      out.push_back({static_cast<float>(k.x), static_cast<float>(k.y), maxValue > 0 ? k.value / maxValue : 0.0f});
  }
  return out;
}

std::vector<core::SamplePoint> drawSamples(const std::vector<core::SalientPoint>& points, int W, int H,
                                           const SalientSettings& s, core::Rng& rng) {
  std::vector<core::SamplePoint> out;
  out.reserve(points.size() * static_cast<size_t>(s.samplesPerPoint));
  for (const auto& p : points)
    for (int i = 0; i < s.samplesPerPoint; ++i) {
      const double x = rng.normal(p.x, s.sampleSigmaPx), y = rng.normal(p.y, s.sampleSigmaPx);
      core::SamplePoint sp;
      sp.x = std::clamp(std::round(static_cast<float>(x)), 0.0f, static_cast<float>(W - 1));
      sp.y = std::clamp(std::round(static_cast<float>(y)), 0.0f, static_cast<float>(H - 1));
      out.push_back(sp);
    }
  return out;
}

std::vector<core::SamplePoint> roofSamples(const std::vector<core::LineSegment>& segments, int W, int H, const SalientSettings& s) {
  std::vector<core::SamplePoint> out;
  if (s.roofStepPx <= 0) return out;
  std::vector<core::LineSegment> bottom;
  if (s.roofBottomPx > 0) {  // a roof along the bottom rows: across the whole width, not extended
    core::LineSegment l;
    l.x0 = s.roofExtendPx, l.x1 = static_cast<float>(W - 1) - s.roofExtendPx;
    l.y0 = l.y1 = static_cast<float>(H) - s.roofBottomPx;
    bottom.push_back(l);
  }
  for (const std::vector<core::LineSegment>* list : {&segments, static_cast<const std::vector<core::LineSegment>*>(&bottom)})
  for (const auto& l : *list) {
    if (!l.horizontal) continue;
    for (float x = l.x0 - s.roofExtendPx; x <= l.x1 + s.roofExtendPx; x += s.roofStepPx) {
      if (x < 0 || x > static_cast<float>(W - 1)) continue;
      const float t = l.x1 > l.x0 ? (x - l.x0) / (l.x1 - l.x0) : 0.0f;
      const float y = std::round(l.y0 + t * (l.y1 - l.y0) - s.roofDyPx);
      if (y < 0 || y > static_cast<float>(H - 1)) continue;
      core::SamplePoint p;
      p.x = std::clamp(std::round(x), 0.0f, static_cast<float>(W - 1));
      p.y = y;
      out.push_back(p);
    }
  }
  return out;
}

std::vector<SalientCandidate> ref::salientCandidatesRef(std::span<const float> sal, int W, int H, float fraction,
                                                   float& maxValue) {
  // Max and the threshold test 4 pixels at a time; the 8-neighbour test only where a pixel passes.
  const size_t n = static_cast<size_t>(W) * static_cast<size_t>(H);
  __m128 m4 = _mm_setzero_ps();
  size_t i4 = 0;
  for (; i4 + 4 <= n; i4 += 4) m4 = _mm_max_ps(m4, _mm_loadu_ps(sal.data() + i4));
  alignas(16) float mv[4];
  _mm_store_ps(mv, m4);
  maxValue = std::max({0.0f, mv[0], mv[1], mv[2], mv[3]});
  for (; i4 < n; ++i4) maxValue = std::max(maxValue, sal[i4]);
  const float threshold = fraction * maxValue;
  const __m128 thr4 = _mm_set1_ps(threshold), zero = _mm_setzero_ps();
  std::vector<SalientCandidate> out;
  // A peak is not below any neighbour and above the neighbours before it in row-major order.
  auto peakAt = [&](int x, int y) {
    const size_t i = static_cast<size_t>(y) * static_cast<size_t>(W) + static_cast<size_t>(x);
    const float v = sal[i];
    if (v <= 0.0f || v < threshold) return false;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= W || ny >= H) continue;
        const size_t j = static_cast<size_t>(ny) * static_cast<size_t>(W) + static_cast<size_t>(nx);
        if (sal[j] > v || (sal[j] == v && j < i)) return false;
      }
    return true;
  };
  auto scalarAt = [&](int x, int y) {
    if (peakAt(x, y)) out.push_back({static_cast<uint32_t>(x), static_cast<uint32_t>(y), sal[static_cast<size_t>(y) * static_cast<size_t>(W) + static_cast<size_t>(x)]});
  };
  for (int y = 0; y < H; ++y) {
    if (y == 0 || y == H - 1 || W < 6) {
      for (int x = 0; x < W; ++x) scalarAt(x, y);
      continue;
    }
    // Interior pixels 4 at a time: the threshold test, then the same neighbour rule on 4 lanes
    // (earlier neighbours: !(n >= v); later ones: !(n > v)), in x order.
    const float* a = sal.data() + static_cast<size_t>(y - 1) * static_cast<size_t>(W);
    const float* b = a + W;
    const float* c = b + W;
    scalarAt(0, y);
    int x = 1;
    for (; x + 4 <= W - 1; x += 4) {
      const __m128 v = _mm_loadu_ps(b + x);
      if (_mm_movemask_ps(_mm_and_ps(_mm_cmpgt_ps(v, zero), _mm_cmpge_ps(v, thr4))) == 0) continue;
      __m128 lose = _mm_or_ps(_mm_or_ps(_mm_cmpge_ps(_mm_loadu_ps(a + x - 1), v), _mm_cmpge_ps(_mm_loadu_ps(a + x), v)),
                              _mm_or_ps(_mm_cmpge_ps(_mm_loadu_ps(a + x + 1), v), _mm_cmpge_ps(_mm_loadu_ps(b + x - 1), v)));
      lose = _mm_or_ps(lose, _mm_or_ps(_mm_or_ps(_mm_cmpgt_ps(_mm_loadu_ps(b + x + 1), v), _mm_cmpgt_ps(_mm_loadu_ps(c + x - 1), v)),
                                       _mm_or_ps(_mm_cmpgt_ps(_mm_loadu_ps(c + x), v), _mm_cmpgt_ps(_mm_loadu_ps(c + x + 1), v))));
      const __m128 keep = _mm_andnot_ps(lose, _mm_and_ps(_mm_cmpgt_ps(v, zero), _mm_cmpge_ps(v, thr4)));
      for (int bits = _mm_movemask_ps(keep); bits; bits &= bits - 1) {
        const int k = __builtin_ctz(static_cast<unsigned>(bits));
        out.push_back({static_cast<uint32_t>(x + k), static_cast<uint32_t>(y), b[x + k]});
      }
    }
    for (; x < W; ++x) scalarAt(x, y);
  }
  return out;
}

core::Result<SalientPeaks> SalientPeaks::create(const gpu::GpuContext& ctx, int width, int height,
                                                const SalientSettings& s) {
  SalientPeaks p;
  p.m_width = width;
  p.m_height = height;
  p.m_capacity = s.maxCandidates;
  auto mk = gpu::Kernel::create(ctx, {"salient_max", 2, 0, 4, {}, 0, {{0, VK_FORMAT_R32G32B32A32_SFLOAT}}});
  if (!mk) return mk.error();
  p.m_maxKernel = std::move(mk.value());
  // The saliency as a texel buffer (binding 0 as floats, binding 4 as vec4s), the max as a uniform
  // buffer; ROW4 (4 pixels per invocation) when rows are a multiple of 4 pixels.
  auto pk = gpu::Kernel::create(ctx, {"salient_peaks", 5, 0, 16, {gpu::specUint(0, width % 4 == 0 ? 1u : 0u)}, 1u << 1,
                                      {{0, VK_FORMAT_R32_SFLOAT}, {4, VK_FORMAT_R32G32B32A32_SFLOAT}}});
  if (!pk) return pk.error();
  p.m_peaksKernel = std::move(pk.value());
  for (auto [buf, bytes] : {std::pair{&p.m_max, VkDeviceSize{4}},
                            std::pair{&p.m_candidates, static_cast<VkDeviceSize>(s.maxCandidates) * 8},
                            std::pair{&p.m_count, VkDeviceSize{4}}}) {
    auto b = gpu::Buffer::create(ctx, bytes, gpu::MemoryKind::Host, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    if (!b) return b.error();
    *buf = std::move(b.value());
  }
  return p;
}

void SalientPeaks::record(gpu::ComputeBatch& batch, const gpu::Buffer& saliency, const SalientSettings& s) {
  *static_cast<uint32_t*>(m_max.mapped()) = 0;
  *static_cast<uint32_t*>(m_count.mapped()) = 0;
  const uint32_t W = static_cast<uint32_t>(m_width), H = static_cast<uint32_t>(m_height), n = W * H;
  batch.dispatch(m_maxKernel, {saliency, m_max}, n, gpu::groupsFor(n, 4096));
  batch.barrier();
  struct { uint32_t W, H; float fraction; uint32_t maxCandidates; } push{W, H, s.fraction, static_cast<uint32_t>(m_capacity)};
  batch.dispatch(m_peaksKernel, {saliency, m_max, m_candidates, m_count, saliency}, push, gpu::groupsFor(W, W % 4 == 0 ? 64 : 16),
                 gpu::groupsFor(H, 16));
  batch.barrier();
  batch.mark("salient");
}

std::vector<SalientCandidate> SalientPeaks::candidates() const {
  const uint32_t n = std::min(*static_cast<const uint32_t*>(m_count.mapped()), static_cast<uint32_t>(m_capacity));
  const auto words = m_candidates.as<const uint32_t>();
  std::vector<SalientCandidate> out(n);
  for (uint32_t i = 0; i < n; ++i) {
    out[i].x = words[2 * i] & 0xffffu;
    out[i].y = words[2 * i] >> 16;
    std::memcpy(&out[i].value, &words[2 * i + 1], 4);
  }
  return out;
}

float SalientPeaks::maxValue() const {
  float v;
  std::memcpy(&v, m_max.mapped(), 4);
  return v;
}

}  // namespace saccade::vision
