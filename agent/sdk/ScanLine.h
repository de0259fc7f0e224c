// ScanLine (thesis 3.3.3 "scan right along the rooftop"): walks the source frame along a row or down
// a column looking for a primed colour (a rooftop's top edge). Pixel-level CPs methods the rules
// use to find where the current roof ends and where the next one starts. Units: source-frame px.
// Pure functions of the frame: deterministic.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <span>

namespace saccade::agent::sdk {

struct ColourSet {
  std::span<const uint32_t> rgb;  // 0xRRGGBB colours that count as the line
  int tolerance = 2;              // per channel
  // Inline: the scans call it once per pixel (an out-of-line call through the plugin's PLT was
  // half of the agent's tick).
  bool matches(const uint8_t* px) const {
    for (uint32_t c : rgb) {
      const int r = static_cast<int>((c >> 16) & 0xff), g = static_cast<int>((c >> 8) & 0xff), b = static_cast<int>(c & 0xff);
      if (std::abs(px[0] - r) <= tolerance && std::abs(px[1] - g) <= tolerance && std::abs(px[2] - b) <= tolerance)
        return true;
    }
    return false;
  }
};

// The first row in [y0, y1) of column x whose pixel is in the set (nothing if none).
std::optional<int> scanDown(const uint8_t* rgba, int width, int height, int x, int y0, int y1, const ColourSet& c);

// From (x0, y), right along the row while the pixels are in the set, bridging runs of at most
// maxGapPx other pixels and any run of `occluders` pixels (foreground drawn over the line). Returns
// the last matching x (x0 - 1 if nothing matches before the scan stops).
int scanRight(const uint8_t* rgba, int width, int height, int x0, int y, const ColourSet& c, int maxGapPx,
              const ColourSet* occluders = nullptr);

struct RunStart {
  int x = 0, y = 0;  // the leftmost column of the run and its top row
};

// The first column >= x0 (stepping xStep) holding, in rows [y0, y1), a pixel of the set that starts a
// horizontal run of at least minRunPx matching pixels; the topmost such row of that column.
std::optional<RunStart> findRunRight(const uint8_t* rgba, int width, int height, int x0, int y0, int y1,
                                     const ColourSet& c, int minRunPx, int xStep = 1);

// findRunRight for several colour sets in one pass (each row is read once for all of them, which is
// what a scan of a frame the cache no longer holds costs): out[i] = findRunRight(..., sets[i], ...)
// for i < min(sets.size(), out.size()); the other entries of out are reset.
inline constexpr size_t kMaxRunSets = 4;  // sets per pass (more are scanned in further passes)
void findRunsRight(const uint8_t* rgba, int width, int height, int x0, int y0, int y1, std::span<const ColourSet> sets,
                   int minRunPx, std::span<std::optional<RunStart>> out, int xStep = 1);

// The leftmost run start of several colour sets, earlier sets preferred: exactly what the rule
//   best = none; for i in order: if out[i] && (!best || out[i]->x < best->x - preferPx) best = out[i]
// picks from findRunsRight's results (a later set wins only where it starts more than preferPx
// columns left of the best so far). Scanned in blocks of 16 columns over all rows, left to right,
// so it stops soon after the first run start instead of reading every row to the right border
// for a colour that is not on screen: a set's run found right of (the leftmost found) +
// (sets - 1) * preferPx cannot change the choice. `set` is the index of the winning set.
struct RunHit {
  RunStart at;
  size_t set = 0;
};
std::optional<RunHit> findFirstRunRight(const uint8_t* rgba, int width, int height, int x0, int y0, int y1,
                                        std::span<const ColourSet> sets, int minRunPx, int preferPx);

struct BlobBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // inclusive, screen px
};

// The leftmost object of the set's colours in [x0, x1) x [y0, y1): from the first column with at
// least minPerColumn matching pixels, right while columns keep matching (gaps up to maxGapPx); the
// box of those matches. Finds "the first obstacle on the roof" (FIFO) for the rules.
std::optional<BlobBox> findBlobRight(const uint8_t* rgba, int width, int height, int x0, int x1, int y0, int y1,
                                     const ColourSet& c, int minPerColumn, int maxGapPx);

}  // namespace saccade::agent::sdk
