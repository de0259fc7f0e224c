// CharacterPrime (thesis 3.3.3 "prime for the character in a region"; ST primes both locations and
// features, thesis 3.2): finds the character as the pixels of its primed colour inside a spatial
// window of the source frame. The agent's rules choose the window (where the character must be:
// rooftop keeps the runner at speed/15 from the left) and the colour (a parameter). Units: source
// frame px (screen px) in and out. Pure function of the frame: deterministic.
#pragma once

#include <cstdint>
#include <optional>

namespace saccade::agent::sdk {

struct PrimeRegion {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // half-open [x0, x1) x [y0, y1), screen px
};

struct PrimeParams {
  uint32_t rgb = 0x24242c;  // the primed colour, 0xRRGGBB
  int tolerance = 3;        // per channel
  int step = 2;             // sample every step-th pixel in x and y
  int minPixels = 12;       // fewer sampled matches: not found
};

struct PrimedBlob {
  float cx = 0, cy = 0;          // centroid, screen px
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // bounding box of the matches, screen px (inclusive)
  int pixels = 0;                // sampled matches
};

// The cluster of matches that starts at the leftmost matching column: columns are joined while the
// gap to the previous matching column is at most maxGapPx (a second blob of the same colour further
// right is ignored). Nothing when fewer than minPixels sampled pixels match.
std::optional<PrimedBlob> primeCharacter(const uint8_t* rgba, int width, int height, PrimeRegion region,
                                         const PrimeParams& params, int maxGapPx = 24);

}  // namespace saccade::agent::sdk
