// Implementation of the Hough CPU reference (HoughRef.h).
#include "vision/ref/HoughRef.h"

#include <cmath>

namespace saccade::vision::ref {

HoughRef houghLines(std::span<const uint32_t> mask, int W, int H, const HoughSettings& s) {
  const HoughGeometry g = HoughGeometry::make(W, H, s);
  HoughRef r;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (mask[static_cast<size_t>(y) * static_cast<size_t>(W) + static_cast<size_t>(x)] &&
          r.points.size() < static_cast<size_t>(s.maxPoints))
        r.points.push_back(static_cast<uint32_t>(x) | (static_cast<uint32_t>(y) << 16));
  const size_t nRho = static_cast<size_t>(g.nRho);
  r.accumulator.assign(static_cast<size_t>(g.nAngles) * nRho, 0);
  for (uint32_t p : r.points) {
    const float x = static_cast<float>(p & 0xffffu), y = static_cast<float>(p >> 16);
    for (size_t a = 0; a < static_cast<size_t>(g.nAngles); ++a) {
      const float rho = x * g.cosSin[2 * a] + y * g.cosSin[2 * a + 1];  // no FMA: matches `precise`
      const int bin = static_cast<int>(std::floor(rho + 0.5f)) + g.rhoOffset;
      if (bin >= 0 && bin < g.nRho) ++r.accumulator[a * nRho + static_cast<size_t>(bin)];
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
