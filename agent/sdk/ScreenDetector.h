// ScreenDetector (thesis 3.4.4): is this source frame PLAYING, GAME OVER or PAUSED, from pixel
// counts over the frame (every step-th row; or only the white count the host already computed;
// detectScreen: only the rows the state needs).
// Thresholds are fractions of the frame area, so they hold for any capture size (the thesis used
// absolute counts, 30K / 12K white pixels, for its frame). Also GameStats: one record per game.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "saccade/agent.h"

namespace saccade::agent::sdk {

enum class ScreenState { Playing, GameOver, Paused };
const char* toString(ScreenState s);

struct ScreenCounts {
  uint64_t area = 0;    // pixels counted
  uint64_t white = 0;   // all of R, G, B >= whiteLevel (the text of GAME OVER, HUD digits)
  uint64_t band = 0;    // within bandTolerance of bandRgb on every channel (the game-over band)
  uint64_t pale = 0;    // all of R, G, B >= paleLevel (a white translucent overlay lifts every pixel)
  bool colour = true;   // band and pale were counted (false: only the host's white count was known)
  double whiteFraction() const { return area ? static_cast<double>(white) / static_cast<double>(area) : 0; }
  double bandFraction() const { return area ? static_cast<double>(band) / static_cast<double>(area) : 0; }
  double paleFraction() const { return area ? static_cast<double>(pale) / static_cast<double>(area) : 0; }
};

struct ScreenDetectorParams {
  int whiteLevel = 250;                 // same rule as saccade_percept::white_pixels
  uint32_t bandRgb = 0x35353d;          // rooftop's game-over band colour (spec)
  int bandTolerance = 6;
  int paleLevel = 130;                  // rooftop's pause overlay (white at 55%) lifts black to 140
  double gameOverWhiteFraction = 0.008; // GAME OVER text: ~2% of the frame; playing frames < 0.3%
  double gameOverBandFraction = 0.25;   // the band covers 40% of the frame
  double pausePaleFraction = 0.97;      // nearly every pixel pale under the overlay
  // Count every step-th row, all pixels of it (1: the whole frame). Skipping rows is what saves
  // memory traffic (skipping columns reads the same cache lines); the fractions above hold for any
  // step. 4 reads a quarter of the frame: 0.08 instead of 0.3 ms per 960x320 frame here, which is
  // in the capture-to-key latency of every live frame.
  int step = 4;
};

// Counts over an RGBA8 row-major frame (stride = width*4).
ScreenCounts countScreen(const uint8_t* rgba, int width, int height, const ScreenDetectorParams& params);
// classifyScreen(countScreen(...)) for the source frame of a percept, given its white_pixels (all
// of R, G, B >= kPerceptWhiteLevel over the whole frame; -1: unknown): the same state, but a frame
// whose white count rules out game over is only counted until a pause is ruled out too, from the
// bottom rows up (a playing frame: a few rows instead of every step-th row of the frame).
inline constexpr int kPerceptWhiteLevel = 250;  // saccade_percept::white_pixels's rule
ScreenState detectScreen(const uint8_t* rgba, int width, int height, const ScreenDetectorParams& params,
                         int64_t frameWhite = -1);
// From a percept: counts its frame_rgba when attached, else only its white_pixels (colour = false:
// game over is then decided on the white fraction alone and a pause cannot be seen).
ScreenCounts countPercept(const saccade_percept& percept, const ScreenDetectorParams& params);
// Game over wins over pause (a game-over frame cannot be paused).
ScreenState classifyScreen(const ScreenCounts& counts, const ScreenDetectorParams& params);

// Statistics of one game, filled by the agent frame by frame; finished on the first GAME OVER frame.
struct GameStats {
  int index = 0;                  // 0, 1, ... games played by this agent instance
  int64_t startNs = 0, endNs = 0; // first processed frame, first game-over frame
  int64_t frames = 0;             // processed frames while playing
  int64_t pausedFrames = 0;
  int jumps = 0;
  std::vector<double> pressS;     // every press duration, s
  bool finished = false;          // closed by a game-over screen (false: closed by closeGame())
  double durationS() const { return static_cast<double>(endNs - startNs) * 1e-9; }
  double meanPressS() const;
  std::string summary() const;    // one line: "game 3: 1234 frames, 20.5 s, 14 jumps, mean press 0.18 s"
};

// Tracks GameStats across frames and games: call onFrame() every tick with the screen state.
class GameStatsTracker {
 public:
  // Returns true on the first GAME OVER frame of a game (the agent then requests a restart).
  bool onFrame(int64_t tNs, ScreenState state);
  void onJump(double pressS);
  // The host started a new game without a game-over screen (a capped evaluation, a restart key):
  // the open record closes unfinished, so the next game's figures start from zero.
  void closeGame();
  const GameStats& current() const { return m_current; }
  const std::vector<GameStats>& finished() const { return m_finished; }
  void clear();

 private:
  GameStats m_current;
  std::vector<GameStats> m_finished;
  bool m_started = false;
};

}  // namespace saccade::agent::sdk
