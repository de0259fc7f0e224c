// ScreenDetector and GameStats implementation.
#include "sdk/ScreenDetector.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace saccade::agent::sdk {

const char* toString(ScreenState s) {
  switch (s) {
    case ScreenState::Playing: return "playing";
    case ScreenState::GameOver: return "game-over";
    case ScreenState::Paused: return "paused";
  }
  return "?";
}

ScreenCounts countScreen(const uint8_t* rgba, int width, int height, const ScreenDetectorParams& p) {
  ScreenCounts c;
  if (!rgba || width <= 0 || height <= 0) return c;
  const int step = std::max(1, p.step);
  const int br = static_cast<int>((p.bandRgb >> 16) & 0xffu), bg = static_cast<int>((p.bandRgb >> 8) & 0xffu),
            bb = static_cast<int>(p.bandRgb & 0xffu);
  for (int y = 0; y < height; y += step) {
    const uint8_t* row = rgba + static_cast<size_t>(y) * static_cast<size_t>(width) * 4u;
    for (int x = 0; x < width; x += step) {
      const uint8_t* px = row + static_cast<size_t>(x) * 4u;
      const int r = px[0], g = px[1], b = px[2];
      const int lo = std::min(r, std::min(g, b));
      ++c.area;
      if (lo >= p.whiteLevel) ++c.white;
      if (lo >= p.paleLevel) ++c.pale;
      if (std::abs(r - br) <= p.bandTolerance && std::abs(g - bg) <= p.bandTolerance &&
          std::abs(b - bb) <= p.bandTolerance)
        ++c.band;
    }
  }
  return c;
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

void GameStatsTracker::clear() {
  m_current = GameStats{};
  m_finished.clear();
  m_started = false;
}

}  // namespace saccade::agent::sdk
