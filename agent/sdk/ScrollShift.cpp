// ScrollShift implementation: column profiles of |horizontal gradient| and an exhaustive 1-D search
// of the displacement with the least mean absolute difference (ScrollShift.h).
#include "sdk/ScrollShift.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sdk/Matcher4.h"
#include "sdk/Prefetch.h"

namespace saccade::agent::sdk {

std::optional<ScrollShiftResult> ScrollShift::update(const uint8_t* rgba, int width, int height, int rowTop, int rowBottom,
                                                     std::span<const std::pair<int, int>> spans,
                                                     const ColourSet* occluders) {
  const int step = std::max(1, m_params.step);
  rowTop = std::clamp(rowTop, 0, height);
  rowBottom = std::clamp(rowBottom, rowTop, height);
  const int cols = (width - step) / step;
  if (!rgba || cols < 4 || rowBottom - rowTop < step) {
    reset();
    return std::nullopt;
  }
  m_cur.assign(static_cast<size_t>(cols), 0.0f);
  m_curValid.assign(static_cast<size_t>(cols), spans.empty() ? 1 : 0);
  for (const auto& [x0, x1] : spans)
    for (int i = std::max(0, x0 / step); i < cols && i * step + step < x1; ++i) m_curValid[static_cast<size_t>(i)] = 1;
  // Integer sums per column (exact: at most 765 per row), in simple loops the compiler vectorises;
  // the same profile as summing in float, which is exact below 2^24.
  m_luma.resize(static_cast<size_t>(cols) + 1);
  m_sum.assign(static_cast<size_t>(cols), 0);
  int32_t* luma = m_luma.data();
  int32_t* colSum = m_sum.data();
  uint8_t* valid = m_curValid.data();
#if defined(__SSE2__)
  const Matcher4 occ4(occluders ? *occluders : ColourSet{});
  const bool simd = step == 2 && (!occluders || occ4.ok());
#endif
  int rows = 0;
  constexpr int kAhead = 2;  // sampled rows prefetched ahead (the frame is cold in the live loop)
  const size_t rowBytes = static_cast<size_t>(width) * 4;
  for (int y = rowTop; y < std::min(rowBottom, rowTop + kAhead * step); y += step) prefetchSpan(rgba + static_cast<size_t>(y) * rowBytes, rowBytes);
  for (int y = rowTop; y < rowBottom; y += step, ++rows) {
    const uint8_t* row = rgba + static_cast<size_t>(y) * static_cast<size_t>(width) * 4;
    if (y + kAhead * step < rowBottom) prefetchSpan(row + static_cast<size_t>(kAhead * step) * rowBytes, rowBytes);
    int i = 0;
#if defined(__SSE2__)
    // step 2 (the default): 8 pixels per iteration, the even ones are the sampled columns i..i+3
    // (the last pixel read, 2i + 7, is inside the row since 2 * cols <= width - 2).
    if (simd) {
      // The even pixels' R, G, B bytes: a sum of absolute differences against zero adds each one's
      // three bytes into its 64-bit half.
      const __m128i evenRgb = _mm_set_epi32(0, 0x00ffffff, 0, 0x00ffffff), zero = _mm_setzero_si128();
      for (; i + 4 <= cols; i += 4) {
        const uint8_t* p = row + static_cast<size_t>(i) * 8u;
        const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
        const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16));
        const __m128i sa = _mm_sad_epu8(_mm_and_si128(a, evenRgb), zero), sb = _mm_sad_epu8(_mm_and_si128(b, evenRgb), zero);
        const __m128 even = _mm_shuffle_ps(_mm_castsi128_ps(sa), _mm_castsi128_ps(sb), _MM_SHUFFLE(2, 0, 2, 0));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(luma + i), _mm_castps_si128(even));
        if (occluders) {  // the even pixels themselves, packed: bit k is column i + k
          const __m128 px = _mm_shuffle_ps(_mm_castsi128_ps(a), _mm_castsi128_ps(b), _MM_SHUFFLE(2, 0, 2, 0));
          if (const int m = occ4.mask(_mm_castps_si128(px)))
            for (int k = 0; k < 4; ++k)
              if (m & (1 << k)) valid[i + k] = 0;
        }
      }
    }
#endif
    const int tail = i;
    for (; i <= cols; ++i) {
      const uint8_t* p = row + static_cast<size_t>(i) * static_cast<size_t>(step) * 4;
      luma[i] = p[0] + p[1] + p[2];
    }
    for (int k = 0; k < cols; ++k) colSum[k] += std::abs(luma[k + 1] - luma[k]);
    if (occluders)
      for (int k = tail; k < cols; ++k)
        if (occluders->matches(row + static_cast<size_t>(k) * static_cast<size_t>(step) * 4)) valid[k] = 0;
  }
  for (int i = 0; i < cols; ++i) m_cur[static_cast<size_t>(i)] = static_cast<float>(colSum[i]) / static_cast<float>(rows);

  std::optional<ScrollShiftResult> out;
  // The same picture again: identical profiles with texture (a blank band is identical while moving).
  double total = 0;
  for (float v : m_cur) total += v;
  m_repeat = !m_prev.empty() && m_prev == m_cur && m_prevValid == m_curValid &&
             total >= m_params.minContrast * static_cast<double>(m_cur.size());
  if (m_prev.size() == m_cur.size()) {
    const int maxLeft = static_cast<int>(std::floor(m_params.maxShiftPx / step));
    const int maxRight = m_params.minShiftPx > 0 ? -static_cast<int>(std::ceil(m_params.minShiftPx / step))
                                                 : static_cast<int>(std::floor(m_params.rightwardPx / step));
    const int minCols = std::max(4, m_params.minOverlapPx / step);
    double best = std::numeric_limits<double>::max(), bestLevel = 0;
    int bestK = 0;
    std::vector<double> costs;
    // Content at prev[i] appears at cur[i + k]; k < 0 when the world moved left.
    for (int k = -maxLeft; k <= maxRight; ++k) {
      const int i0 = std::max(0, -k), i1 = std::min(cols, cols - k);
      double sum = 0, level = 0;
      int n = 0;
      for (int i = i0; i < i1; ++i) {
        const auto j = static_cast<size_t>(i + k), pi = static_cast<size_t>(i);
        if (!m_prevValid[pi] || !m_curValid[j]) continue;
        sum += std::abs(m_cur[j] - m_prev[pi]);
        level += m_prev[pi];
        ++n;
      }
      if (n < minCols) continue;
      const double cost = sum / n;
      costs.push_back(cost);
      if (cost < best - 1e-9 || (std::abs(cost - best) <= 1e-9 && std::abs(k) < std::abs(bestK))) {
        best = cost;
        bestK = k;
        bestLevel = level / n;
      }
    }
    double median = 0;
    if (!costs.empty()) {
      std::nth_element(costs.begin(), costs.begin() + static_cast<std::ptrdiff_t>(costs.size() / 2), costs.end());
      median = costs[costs.size() / 2];
    }
    if (best < std::numeric_limits<double>::max() && bestLevel >= m_params.minContrast && best / bestLevel <= m_params.maxResidual &&
        best <= m_params.maxCostRatio * median)
      out = ScrollShiftResult{static_cast<double>(bestK * step), best / bestLevel};
  }
  m_prev.swap(m_cur);
  m_prevValid.swap(m_curValid);
  return out;
}

}  // namespace saccade::agent::sdk
