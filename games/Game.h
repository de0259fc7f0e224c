// The tiny per-game interface shared by the reference games (ALE-style): reset from a seed, step one
// fixed 1/60 s tick with the keys held during it, render into a caller-owned RGBA8 buffer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace saccade::games {

// Named actions of a one-button runner; the game maps them to its keys (X/C jump, P pause).
struct GameKeys {
  bool jump = false;   // held this tick
  bool pause = false;  // held this tick (toggles on press)
};

inline constexpr int kFrameWidth = 960;   // output px (2x the 480x160 logical screen)
inline constexpr int kFrameHeight = 320;  // output px
inline constexpr std::size_t kFrameBytes = std::size_t{kFrameWidth} * kFrameHeight * 4;  // RGBA8
inline constexpr double kStepSeconds = 1.0 / 60.0;  // every game steps at exactly 60 Hz

class Game {
 public:
  virtual ~Game() = default;
  virtual void reset(uint64_t seed) = 0;
  virtual void step(const GameKeys& keys) = 0;
  // Draws the current state: rgba.size() must be kFrameBytes (row-major, R,G,B,A per pixel).
  virtual void render(std::span<uint8_t> rgba) = 0;
  virtual bool isOver() const = 0;          // the run has ended (death)
  virtual double distanceM() const = 0;     // score shown to the player, metres
};

// FNV-1a 64 over a frame: the determinism tests compare these.
inline uint64_t frameHash(std::span<const uint8_t> rgba) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (uint8_t b : rgba) { h ^= b; h *= 0x100000001b3ull; }
  return h;
}

}  // namespace saccade::games
