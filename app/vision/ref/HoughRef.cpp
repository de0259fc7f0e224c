// Implementation of the Hough CPU reference (HoughRef.h).
#include "vision/ref/HoughRef.h"

#include <algorithm>
#include <cmath>

#include <emmintrin.h>

namespace saccade::vision::ref {

HoughRef houghLines(std::span<const uint32_t> mask, int W, int H, const HoughSettings& s) {
  const HoughGeometry g = HoughGeometry::make(W, H, s);
  HoughRef r;
  const size_t n = static_cast<size_t>(W) * static_cast<size_t>(H);
  const size_t cap = static_cast<size_t>(s.maxPoints);
  r.points.reserve(std::min<size_t>(n, 1 << 16));
  // Point list in row-major order; 4 mask words at a time skip the empty stretches.
  for (size_t i = 0; i < n && r.points.size() < cap;) {
    if (i + 4 <= n) {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(mask.data() + i));
      if (_mm_movemask_epi8(_mm_cmpeq_epi32(v, _mm_setzero_si128())) == 0xffff) {
        i += 4;
        continue;
      }
    }
    const size_t end = std::min(n, i + 4);
    for (; i < end && r.points.size() < cap; ++i)
      if (mask[i]) {
        const size_t y = i / static_cast<size_t>(W), x = i - y * static_cast<size_t>(W);
        r.points.push_back(static_cast<uint32_t>(x) | (static_cast<uint32_t>(y) << 16));
      }
  }
  const size_t nRho = static_cast<size_t>(g.nRho);
  r.accumulator.assign(static_cast<size_t>(g.nAngles) * nRho, 0);
  // Votes angle by angle (one accumulator row stays in cache), 4 points per SSE step: rho = x cos
  // + y sin as separate multiply and add (matches `precise`), bin = floor(rho + 0.5) + offset.
  const size_t np = r.points.size();
  std::vector<float> xs(np + 4, 0.0f), ys(np + 4, 0.0f);
  for (size_t i = 0; i < np; ++i) {
    xs[i] = static_cast<float>(r.points[i] & 0xffffu);
    ys[i] = static_cast<float>(r.points[i] >> 16);
  }
  alignas(16) int32_t bins[4];
  for (size_t a = 0; a < static_cast<size_t>(g.nAngles); ++a) {
    uint32_t* row = r.accumulator.data() + a * nRho;
    const __m128 c = _mm_set1_ps(g.cosSin[2 * a]), sn = _mm_set1_ps(g.cosSin[2 * a + 1]), half = _mm_set1_ps(0.5f);
    const __m128i off = _mm_set1_epi32(g.rhoOffset);
    for (size_t i = 0; i < np; i += 4) {
      const __m128 t = _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_loadu_ps(xs.data() + i), c), _mm_mul_ps(_mm_loadu_ps(ys.data() + i), sn)), half);
      __m128i f = _mm_cvttps_epi32(t);
      f = _mm_add_epi32(f, _mm_castps_si128(_mm_cmpgt_ps(_mm_cvtepi32_ps(f), t)));  // floor
      _mm_store_si128(reinterpret_cast<__m128i*>(bins), _mm_add_epi32(f, off));
      for (size_t k = 0; k < 4 && i + k < np; ++k)
        if (bins[k] >= 0 && bins[k] < g.nRho) ++row[static_cast<size_t>(bins[k])];
    }
  }
  std::vector<uint32_t> words;
  uint32_t found = 0;
  for (int a = 0; a < g.nAngles; ++a)
    for (int rb = 0; rb < g.nRho; ++rb) {
      const size_t i = static_cast<size_t>(a) * nRho + static_cast<size_t>(rb);
      const uint32_t v = r.accumulator[i];
      if (v < g.minVotes) continue;
      bool peak = true;
      for (int da = -1; da <= 1 && peak; ++da) {
        const int na = a + da;
        if (na < 0 || na >= g.nAngles || na / g.anglesPerWindow != a / g.anglesPerWindow) continue;
        for (int dr = -1; dr <= 1; ++dr) {
          const int nr = rb + dr;
          if (nr < 0 || nr >= g.nRho || (da == 0 && dr == 0)) continue;
          const size_t j = static_cast<size_t>(na) * nRho + static_cast<size_t>(nr);
          const uint32_t u = r.accumulator[j];
          if (u > v || (u == v && j < i)) { peak = false; break; }
        }
      }
      if (!peak || found >= static_cast<uint32_t>(s.maxCandidates)) continue;
      words.push_back(static_cast<uint32_t>(a) | (static_cast<uint32_t>(rb) << 8));
      words.push_back(v);
      ++found;
    }
  r.peaks = orderPeaks(words, found);
  r.segments = extractSegments(r.peaks, g, mask, W, H, s);
  return r;
}

}  // namespace saccade::vision::ref
