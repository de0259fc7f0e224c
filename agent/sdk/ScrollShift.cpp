// ScrollShift implementation: column profiles of |horizontal gradient| and an exhaustive 1-D search
// of the displacement with the least mean absolute difference (ScrollShift.h).
#include "sdk/ScrollShift.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
  int rows = 0;
  for (int y = rowTop; y < rowBottom; y += step, ++rows) {
    const uint8_t* row = rgba + static_cast<size_t>(y) * static_cast<size_t>(width) * 4;
    for (int i = 0; i <= cols; ++i) {
      const uint8_t* p = row + static_cast<size_t>(i) * static_cast<size_t>(step) * 4;
      luma[i] = p[0] + p[1] + p[2];
    }
    for (int i = 0; i < cols; ++i) colSum[i] += std::abs(luma[i + 1] - luma[i]);
    if (occluders)
      for (int i = 0; i < cols; ++i)
        if (occluders->matches(row + static_cast<size_t>(i) * static_cast<size_t>(step) * 4)) m_curValid[static_cast<size_t>(i)] = 0;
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
