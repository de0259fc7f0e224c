// PerceptBuilder.h: Blackboard + frame -> saccade_percept.
#include "host/PerceptBuilder.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace saccade::host {

uint32_t countWhitePixels(const core::Frame& f) {
  uint32_t n = 0;
  const uint8_t* p = f.rgba.data();
  const size_t px = f.rgba.size() / 4;
  size_t i = 0;
#if defined(__SSE2__)
  // 4 pixels per vector: R, G, B >= 250 is "250 - channel saturates to 0" on each of the three
  // bytes (alpha: 0 - alpha, always 0). Headless hosts count here (the live capture counts in its
  // conversion pass and passes the count in).
  const __m128i level = _mm_set1_epi32(0x00fafafa), zero = _mm_setzero_si128();
  __m128i count = zero;
  for (; i + 4 <= px; i += 4, p += 16) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
    count = _mm_sub_epi32(count, _mm_cmpeq_epi32(_mm_subs_epu8(level, v), zero));  // a true lane is -1
  }
  alignas(16) uint32_t lanes[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(lanes), count);
  n = lanes[0] + lanes[1] + lanes[2] + lanes[3];
#endif
  for (; i < px; ++i, p += 4) n += (p[0] >= 250) & (p[1] >= 250) & (p[2] >= 250);
  return n;
}

const saccade_percept& PerceptBuilder::build(const core::Blackboard& bb, const core::Frame& frame, int64_t nowNs,
                                             int32_t keysHeld, int64_t whitePixels) {
  m_lines.clear();
  for (const auto& l : bb.lines)
    m_lines.push_back({l.x0, l.y0, l.x1, l.y1, l.horizontal ? 1 : 0, l.lengthPx, l.gapPx, l.votes});
  m_objects.clear();
  for (const auto& o : bb.objects) m_objects.push_back({static_cast<int32_t>(o.cls), o.x, o.y, o.support, o.clusterSize});
  m_percept = saccade_percept{};
  m_percept.struct_size = sizeof(saccade_percept);
  m_percept.frame_index = bb.frameIndex;
  m_percept.t_capture_ns = bb.tCaptureNs;
  m_percept.t_now_ns = nowNs;
  m_percept.work_width = bb.workWidth;
  m_percept.work_height = bb.workHeight;
  m_percept.gaze_x = bb.gaze.x;
  m_percept.gaze_y = bb.gaze.y;
  m_percept.lines = m_lines.data();
  m_percept.line_count = m_lines.size();
  m_percept.objects = m_objects.data();
  m_percept.object_count = m_objects.size();
  m_percept.edge_count = bb.edgeCount;
  m_percept.white_pixels = whitePixels >= 0 ? static_cast<uint32_t>(whitePixels) : countWhitePixels(frame);
  m_percept.frame_width = frame.width;
  m_percept.frame_height = frame.height;
  m_percept.frame_rgba = frame.rgba.data();
  m_percept.keys_held = keysHeld;
  return m_percept;
}

}  // namespace saccade::host
