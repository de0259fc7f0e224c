// Matcher4: ColourSet::matches for 4 consecutive RGBA8 pixels at once with SSE2 (internal to the
// SDK's pixel scans: ScanLine, ScrollShift, CharacterPrime, ScreenDetector).
#pragma once

#include <cstddef>
#include <cstdint>

#include "sdk/ScanLine.h"

#if defined(__SSE2__)
#include <emmintrin.h>

namespace saccade::agent::sdk {

// ColourSet::matches for 4 consecutive pixels at once, the same rule: |channel - colour| <=
// tolerance on R, G and B. Each colour is kept as its range per byte, lo = max(0, c - tolerance) and
// width = min(255, c + tolerance) - lo (alpha: lo 0, width 255, always inside), and a pixel byte p is
// inside when (p - lo) mod 256 <= width: no wrap can pass, since lo + width <= 255. Three operations
// per colour on 4 pixels (the |difference| form took six). Usable (ok()) for a tolerance in
// [0, 255] and up to kMax colours; the scans fall back to the scalar test otherwise.
class Matcher4 {
 public:
  Matcher4() = default;  // not ok(): matches nothing
  explicit Matcher4(const ColourSet& c) {
    m_ok = c.tolerance >= 0 && c.tolerance <= 255 && c.rgb.size() <= kMax;
    if (!m_ok) return;
    for (uint32_t rgb : c.rgb) {
      uint32_t lo = 0, width = 0xff000000u;  // the pixel's bytes in memory order: R, G, B, A
      for (int ch = 0; ch < 3; ++ch) {
        const int v = static_cast<int>((rgb >> (16 - 8 * ch)) & 0xffu);
        const int l = v - c.tolerance < 0 ? 0 : v - c.tolerance, h = v + c.tolerance > 255 ? 255 : v + c.tolerance;
        lo |= static_cast<uint32_t>(l) << (8 * ch);
        width |= static_cast<uint32_t>(h - l) << (8 * ch);
      }
      m_lo[m_n] = _mm_set1_epi32(static_cast<int>(lo));
      m_width[m_n++] = _mm_set1_epi32(static_cast<int>(width));
    }
  }
  bool ok() const { return m_ok; }
  // Per pixel lane: all ones where the pixel matches, zero elsewhere.
  __m128i lanes(__m128i v) const {
    const __m128i zero = _mm_setzero_si128();
    __m128i any = zero;
    for (size_t k = 0; k < m_n; ++k)
      any = _mm_or_si128(any, _mm_cmpeq_epi32(_mm_subs_epu8(_mm_sub_epi8(v, m_lo[k]), m_width[k]), zero));
    return any;
  }
  __m128i lanes(const uint8_t* px) const { return lanes(_mm_loadu_si128(reinterpret_cast<const __m128i*>(px))); }
  // Bit i: pixel i matches.
  int mask(__m128i v) const { return _mm_movemask_ps(_mm_castsi128_ps(lanes(v))); }
  int mask(const uint8_t* px) const { return mask(_mm_loadu_si128(reinterpret_cast<const __m128i*>(px))); }
  // Bit i: pixel i of the 16 in v[0..3] (loaded once for several matchers) matches; one movemask
  // test for the common case of no match.
  int mask16(const __m128i* v) const {
    const __m128i a = lanes(v[0]), b = lanes(v[1]), c = lanes(v[2]), d = lanes(v[3]);
    if (_mm_movemask_epi8(_mm_or_si128(_mm_or_si128(a, b), _mm_or_si128(c, d))) == 0) return 0;
    auto bits = [](__m128i x) { return _mm_movemask_ps(_mm_castsi128_ps(x)); };
    return bits(a) | bits(b) << 4 | bits(c) << 8 | bits(d) << 12;
  }

 private:
  static constexpr size_t kMax = 8;
  __m128i m_lo[kMax];
  __m128i m_width[kMax];
  size_t m_n = 0;
  bool m_ok = false;
};

}  // namespace saccade::agent::sdk

#endif
