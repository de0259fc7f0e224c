// CharacterPrime implementation (CharacterPrime.h): one sampled pass over the window, then the
// cluster around the leftmost column of matches (SSE2 at the default step 2).
#include "sdk/CharacterPrime.h"

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "sdk/Matcher4.h"
#include "sdk/Prefetch.h"

namespace saccade::agent::sdk {

std::optional<PrimedBlob> primeCharacter(const uint8_t* rgba, int width, int height, PrimeRegion region,
                                         const PrimeParams& params, int maxGapPx) {
  if (!rgba || width <= 0 || height <= 0) return std::nullopt;
  const int x0 = std::clamp(region.x0, 0, width), x1 = std::clamp(region.x1, x0, width);
  const int y0 = std::clamp(region.y0, 0, height), y1 = std::clamp(region.y1, y0, height);
  const int step = std::max(1, params.step);
  const int r = static_cast<int>((params.rgb >> 16) & 0xff), g = static_cast<int>((params.rgb >> 8) & 0xff),
            b = static_cast<int>(params.rgb & 0xff);
  // Matches per sampled column (count, sum of y, min y, max y).
  struct Col { int n = 0; long sumY = 0; int minY = 0, maxY = 0; };
  std::vector<Col> cols(static_cast<size_t>((x1 - x0 + step - 1) / step));
  auto add = [&](int i, int y) {
    Col& c = cols[static_cast<size_t>(i)];
    if (c.n == 0) c.minY = c.maxY = y;
    ++c.n;
    c.sumY += y;
    c.minY = std::min(c.minY, y);
    c.maxY = std::max(c.maxY, y);
  };
#if defined(__SSE2__)
  // step 2 (the default): 8 pixels per iteration, the even ones are the sampled columns i..i+3, tested
  // by the SDK's vector colour rule (the same |channel - colour| <= tolerance); matches are rare.
  const uint32_t colour[1] = {params.rgb};
  const Matcher4 m4(ColourSet{std::span<const uint32_t>(colour, 1), params.tolerance});
  const bool simd = step == 2 && m4.ok();
#endif
  constexpr int kAhead = 4;  // sampled rows prefetched ahead (the frame is cold in the live loop)
  const size_t span = static_cast<size_t>(x1 - x0) * 4;
  for (int y = y0; y < std::min(y1, y0 + kAhead * step); y += step) prefetchSpan(rgba + (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x0)) * 4, span);
  for (int y = y0; y < y1; y += step) {
    const uint8_t* row = rgba + static_cast<size_t>(y) * static_cast<size_t>(width) * 4;
    if (y + kAhead * step < y1) prefetchSpan(row + (static_cast<size_t>(kAhead * step) * static_cast<size_t>(width) + static_cast<size_t>(x0)) * 4, span);
    int x = x0, i = 0;
#if defined(__SSE2__)
    if (simd)
      for (; x + 6 < x1 && x + 8 <= width; x += 8, i += 4) {  // reads pixels x..x+7, samples x..x+6
        const uint8_t* p = row + static_cast<size_t>(x) * 4;
        const int m = (m4.mask(p) & 5) | (m4.mask(p + 16) & 5) << 4;  // bits 0, 2, 4, 6: columns i..i+3
        if (m)
          for (int k = 0; k < 4; ++k)
            if (m & (1 << (2 * k))) add(i + k, y);
      }
#endif
    for (; x < x1; x += step, ++i) {
      const uint8_t* p = row + static_cast<size_t>(x) * 4;
      if (std::abs(p[0] - r) > params.tolerance || std::abs(p[1] - g) > params.tolerance || std::abs(p[2] - b) > params.tolerance)
        continue;
      add(i, y);
    }
  }
  // The cluster: from the first column with matches, columns until a gap wider than maxGapPx.
  PrimedBlob blob;
  double sumX = 0, sumY = 0;
  int lastX = -1;
  for (size_t i = 0; i < cols.size(); ++i) {
    const Col& c = cols[i];
    if (c.n == 0) continue;
    const int x = x0 + static_cast<int>(i) * step;
    if (lastX >= 0 && x - lastX > maxGapPx) break;
    if (blob.pixels == 0) { blob.x0 = x; blob.y0 = c.minY; blob.y1 = c.maxY; }
    blob.x1 = x;
    blob.y0 = std::min(blob.y0, c.minY);
    blob.y1 = std::max(blob.y1, c.maxY);
    blob.pixels += c.n;
    sumX += static_cast<double>(x) * c.n;
    sumY += static_cast<double>(c.sumY);
    lastX = x;
  }
  if (blob.pixels < params.minPixels) return std::nullopt;
  blob.cx = static_cast<float>(sumX / blob.pixels);
  blob.cy = static_cast<float>(sumY / blob.pixels);
  return blob;
}

}  // namespace saccade::agent::sdk
