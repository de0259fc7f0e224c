// Synthetic frames shared by the test suites (include as "TestFrames.h").
#pragma once

#include <cstdint>

#include "core/Frame.h"
#include "core/Rng.h"

namespace saccade::test {

// Every byte (alpha too) uniform in 0..255 from the seed.
inline core::Frame randomFrame(int w, int h, uint64_t seed) {
  core::Frame f;
  f.width = w;
  f.height = h;
  f.rgba.resize(static_cast<size_t>(w) * static_cast<size_t>(h) * 4);
  core::Rng rng(seed);
  for (auto& b : f.rgba) b = static_cast<uint8_t>(rng.uniformInt(0, 255));
  return f;
}

inline core::Frame solidFrame(int w, int h, uint8_t r, uint8_t g, uint8_t b) {
  core::Frame f;
  f.width = w;
  f.height = h;
  for (int i = 0; i < w * h; ++i) f.rgba.insert(f.rgba.end(), {r, g, b, 255});
  return f;
}

}  // namespace saccade::test
