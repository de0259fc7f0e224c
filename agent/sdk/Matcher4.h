// Matcher4: ColourSet::matches for 4 consecutive RGBA8 pixels at once with SSE2 (internal to the
// SDK's pixel scans: ScanLine, ScrollShift).
#pragma once

#include <cstddef>
#include <cstdint>

#include "sdk/ScanLine.h"

#if defined(__SSE2__)
#include <emmintrin.h>

namespace saccade::agent::sdk {

// ColourSet::matches for 4 consecutive pixels at once (bit i: pixel i matches), the same rule:
// |channel - colour| <= tolerance on R, G and B as saturated byte differences. Usable (ok()) for a
// tolerance in [0, 255] and up to kMax colours; the scans fall back to the scalar test otherwise.
class Matcher4 {
 public:
  explicit Matcher4(const ColourSet& c) {
    m_ok = c.tolerance >= 0 && c.tolerance <= 255 && c.rgb.size() <= kMax;
    if (!m_ok) return;
    m_tol = _mm_set1_epi8(static_cast<char>(c.tolerance));
    for (uint32_t rgb : c.rgb) {  // 0xRRGGBB -> the pixel's bytes R, G, B in memory order
      const uint32_t px = ((rgb >> 16) & 0xffu) | (rgb & 0xff00u) | ((rgb & 0xffu) << 16);
      m_col[m_n++] = _mm_set1_epi32(static_cast<int>(px));
    }
  }
  bool ok() const { return m_ok; }
  int mask(const uint8_t* px) const {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(px));
    const __m128i rgbMask = _mm_set1_epi32(0x00ffffff), zero = _mm_setzero_si128();
    __m128i any = zero;
    for (size_t k = 0; k < m_n; ++k) {
      const __m128i diff = _mm_or_si128(_mm_subs_epu8(v, m_col[k]), _mm_subs_epu8(m_col[k], v));
      any = _mm_or_si128(any, _mm_cmpeq_epi32(_mm_and_si128(_mm_subs_epu8(diff, m_tol), rgbMask), zero));
    }
    return _mm_movemask_ps(_mm_castsi128_ps(any));
  }

 private:
  static constexpr size_t kMax = 8;
  __m128i m_col[kMax];
  __m128i m_tol;
  size_t m_n = 0;
  bool m_ok = false;
};

}  // namespace saccade::agent::sdk

#endif
