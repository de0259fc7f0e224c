// ScreenDetector and GameStats implementation.
#include "sdk/ScreenDetector.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "sdk/Matcher4.h"

namespace saccade::agent::sdk {

const char* toString(ScreenState s) {
  switch (s) {
    case ScreenState::Playing: return "playing";
    case ScreenState::GameOver: return "game-over";
    case ScreenState::Paused: return "paused";
  }
  return "?";
}

namespace {

#if defined(__SSE2__)
// countScreen over one row, 4 pixels per SSE2 vector: the same three tests as the scalar loop, as
// saturated byte arithmetic over R, G, B (alpha always passes): min(R,G,B) >= level is "level - p
// saturates to 0 on every byte"; |channel - band| <= tolerance is the range test of Matcher4.
// Levels and tolerance must be in [0, 255]. Counts are added to `c`.
void countRowSse2(const uint8_t* row, int width, int whiteLevel, int paleLevel, uint32_t bandRgb, int tolerance,
                  ScreenCounts& c) {
  auto level = [](int l) { return _mm_set1_epi32(l | l << 8 | l << 16); };  // R, G, B bytes; alpha 0
  const __m128i white = level(whiteLevel), pale = level(paleLevel), zero = _mm_setzero_si128();
  const uint32_t bandColour[1] = {bandRgb};
  const Matcher4 band(ColourSet{std::span<const uint32_t>(bandColour, 1), tolerance});
  __m128i nWhite = zero, nPale = zero, nBand = zero;
  int x = 0;
  for (; x + 4 <= width; x += 4) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + static_cast<size_t>(x) * 4u));
    nWhite = _mm_sub_epi32(nWhite, _mm_cmpeq_epi32(_mm_subs_epu8(white, v), zero));  // a true lane is -1
    nPale = _mm_sub_epi32(nPale, _mm_cmpeq_epi32(_mm_subs_epu8(pale, v), zero));
    nBand = _mm_sub_epi32(nBand, band.lanes(v));
  }
  alignas(16) uint32_t lanes[3][4];
  _mm_store_si128(reinterpret_cast<__m128i*>(lanes[0]), nWhite);
  _mm_store_si128(reinterpret_cast<__m128i*>(lanes[1]), nPale);
  _mm_store_si128(reinterpret_cast<__m128i*>(lanes[2]), nBand);
  for (int i = 0; i < 4; ++i) {
    c.white += lanes[0][i];
    c.pale += lanes[1][i];
    c.band += lanes[2][i];
  }
  c.area += static_cast<uint64_t>(x);
  const int br = static_cast<int>((bandRgb >> 16) & 0xffu), bg = static_cast<int>((bandRgb >> 8) & 0xffu),
            bb = static_cast<int>(bandRgb & 0xffu);
  for (; x < width; ++x) {
    const uint8_t* px = row + static_cast<size_t>(x) * 4u;
    const int r = px[0], g = px[1], b = px[2];
    const int lo = std::min(r, std::min(g, b));
    ++c.area;
    if (lo >= whiteLevel) ++c.white;
    if (lo >= paleLevel) ++c.pale;
    if (std::abs(r - br) <= tolerance && std::abs(g - bg) <= tolerance && std::abs(b - bb) <= tolerance) ++c.band;
  }
}
#endif

}  // namespace

namespace {

// One row's counts into c: SSE2 where the levels and tolerance are bytes, else per pixel.
void countRow(const uint8_t* row, int width, const ScreenDetectorParams& p, ScreenCounts& c) {
#if defined(__SSE2__)
  auto inByte = [](int v) { return v >= 0 && v <= 255; };
  if (inByte(p.whiteLevel) && inByte(p.paleLevel) && inByte(p.bandTolerance)) {
    countRowSse2(row, width, p.whiteLevel, p.paleLevel, p.bandRgb, p.bandTolerance, c);
    return;
  }
#endif
  const int br = static_cast<int>((p.bandRgb >> 16) & 0xffu), bg = static_cast<int>((p.bandRgb >> 8) & 0xffu),
            bb = static_cast<int>(p.bandRgb & 0xffu);
  for (int x = 0; x < width; ++x) {
    const uint8_t* px = row + static_cast<size_t>(x) * 4u;
    const int r = px[0], g = px[1], b = px[2];
    const int lo = std::min(r, std::min(g, b));
    ++c.area;
    if (lo >= p.whiteLevel) ++c.white;
    if (lo >= p.paleLevel) ++c.pale;
    if (std::abs(r - br) <= p.bandTolerance && std::abs(g - bg) <= p.bandTolerance && std::abs(b - bb) <= p.bandTolerance)
      ++c.band;
  }
}

const uint8_t* rowOf(const uint8_t* rgba, int width, int y) { return rgba + static_cast<size_t>(y) * static_cast<size_t>(width) * 4u; }

}  // namespace

ScreenCounts countScreen(const uint8_t* rgba, int width, int height, const ScreenDetectorParams& p) {
  ScreenCounts c;
  if (!rgba || width <= 0 || height <= 0) return c;
  const int step = std::max(1, p.step);
  for (int y = 0; y < height; y += step) countRow(rowOf(rgba, width, y), width, p, c);
  return c;
}

ScreenState detectScreen(const uint8_t* rgba, int width, int height, const ScreenDetectorParams& p, int64_t frameWhite) {
  const int step = std::max(1, p.step);
  const int rows = height > 0 ? (height + step - 1) / step : 0;
  const uint64_t area = static_cast<uint64_t>(std::max(0, width)) * static_cast<uint64_t>(rows);
  auto fraction = [&](uint64_t n) { return static_cast<double>(n) / static_cast<double>(area); };
  // Game over needs the sampled white fraction at the threshold; the sampled rows' white pixels at a
  // level >= 250 are among the frame's white pixels at 250, so a frame count below the threshold
  // (every playing frame: the HUD's digits) rules it out without reading a pixel.
  const bool overImpossible = frameWhite >= 0 && p.whiteLevel >= kPerceptWhiteLevel &&
                              fraction(static_cast<uint64_t>(frameWhite)) < p.gameOverWhiteFraction;
  if (!rgba || area == 0 || !overImpossible) return classifyScreen(countScreen(rgba, width, height, p), p);
  // Playing or paused: paused needs nearly every sampled pixel pale. The same rows counted from the
  // bottom (the buildings, never pale) until the pale fraction cannot reach the threshold any more.
  ScreenCounts c;
  for (int i = rows - 1; i >= 0; --i) {
    countRow(rowOf(rgba, width, i * step), width, p, c);
    if (fraction(c.pale + (area - c.area)) < p.pausePaleFraction) return ScreenState::Playing;
  }
  return ScreenState::Paused;  // every sampled row counted, and pale enough after each
}

ScreenCounts countPercept(const saccade_percept& percept, const ScreenDetectorParams& p) {
  if (percept.frame_rgba && percept.frame_width > 0 && percept.frame_height > 0)
    return countScreen(percept.frame_rgba, percept.frame_width, percept.frame_height, p);
  ScreenCounts c;
  c.colour = false;
  if (percept.frame_width > 0 && percept.frame_height > 0)
    c.area = static_cast<uint64_t>(percept.frame_width) * static_cast<uint64_t>(percept.frame_height);
  c.white = percept.white_pixels;
  return c;
}

ScreenState classifyScreen(const ScreenCounts& c, const ScreenDetectorParams& p) {
  if (c.area == 0) return ScreenState::Playing;
  if (c.whiteFraction() >= p.gameOverWhiteFraction && (!c.colour || c.bandFraction() >= p.gameOverBandFraction))
    return ScreenState::GameOver;
  if (c.colour && c.paleFraction() >= p.pausePaleFraction) return ScreenState::Paused;
  return ScreenState::Playing;
}

double GameStats::meanPressS() const {
  if (pressS.empty()) return 0;
  double s = 0;
  for (double x : pressS) s += x;
  return s / static_cast<double>(pressS.size());
}

std::string GameStats::summary() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "game %d: %lld frames, %.1f s, %d jumps, mean press %.3f s", index,
                static_cast<long long>(frames), durationS(), jumps, meanPressS());
  return buf;
}

bool GameStatsTracker::onFrame(int64_t tNs, ScreenState state) {
  if (state == ScreenState::GameOver) {
    if (!m_started) return false;  // still on the game-over screen, or no game seen yet
    m_current.endNs = tNs;
    m_current.finished = true;
    m_finished.push_back(m_current);
    m_started = false;  // the first playing frame after the restart opens a new record
    return true;
  }
  if (!m_started) {
    m_current = GameStats{};
    m_current.index = static_cast<int>(m_finished.size());
    m_current.startNs = tNs;
    m_started = true;
  }
  m_current.endNs = tNs;
  if (state == ScreenState::Paused) ++m_current.pausedFrames;
  else ++m_current.frames;
  return false;
}

void GameStatsTracker::onJump(double pressS) {
  ++m_current.jumps;
  m_current.pressS.push_back(pressS);
}

void GameStatsTracker::closeGame() {
  if (!m_started) return;
  m_finished.push_back(m_current);
  m_started = false;
}

void GameStatsTracker::clear() {
  m_current = GameStats{};
  m_finished.clear();
  m_started = false;
}

}  // namespace saccade::agent::sdk
