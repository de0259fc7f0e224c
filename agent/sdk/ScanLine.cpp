// ScanLine implementation (ScanLine.h).
#include "sdk/ScanLine.h"

#include <algorithm>
#include <cstdlib>

namespace saccade::agent::sdk {

namespace {
const uint8_t* pixel(const uint8_t* rgba, int width, int x, int y) {
  return rgba + (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 4;
}
}  // namespace

std::optional<int> scanDown(const uint8_t* rgba, int width, int height, int x, int y0, int y1, const ColourSet& c) {
  if (!rgba || x < 0 || x >= width) return std::nullopt;
  for (int y = std::max(0, y0); y < std::min(height, y1); ++y)
    if (c.matches(pixel(rgba, width, x, y))) return y;
  return std::nullopt;
}

int scanRight(const uint8_t* rgba, int width, int height, int x0, int y, const ColourSet& c, int maxGapPx,
              const ColourSet* occluders) {
  int last = x0 - 1, gapFrom = x0 - 1;  // gapFrom: the last matching or occluded x
  if (!rgba || y < 0 || y >= height) return last;
  for (int x = std::max(0, x0); x < width; ++x) {
    const uint8_t* px = pixel(rgba, width, x, y);
    if (c.matches(px)) last = gapFrom = x;
    else if (occluders && occluders->matches(px)) gapFrom = x;
    else if (x - gapFrom > maxGapPx) break;
  }
  return last;
}

std::optional<RunStart> findRunRight(const uint8_t* rgba, int width, int height, int x0, int y0, int y1,
                                     const ColourSet& c, int minRunPx, int xStep) {
  if (!rgba) return std::nullopt;
  y0 = std::max(0, y0);
  y1 = std::min(height, y1);
  for (int x = std::max(0, x0); x < width; x += std::max(1, xStep))
    for (int y = y0; y < y1; ++y) {
      if (!c.matches(pixel(rgba, width, x, y))) continue;
      int run = 1;
      while (run < minRunPx && x + run < width && c.matches(pixel(rgba, width, x + run, y))) ++run;
      if (run >= minRunPx || x + run >= width) return RunStart{x, y};
    }
  return std::nullopt;
}

std::optional<BlobBox> findBlobRight(const uint8_t* rgba, int width, int height, int x0, int x1, int y0, int y1,
                                     const ColourSet& c, int minPerColumn, int maxGapPx) {
  if (!rgba) return std::nullopt;
  x0 = std::max(0, x0);
  x1 = std::min(width, x1);
  y0 = std::max(0, y0);
  y1 = std::min(height, y1);
  std::optional<BlobBox> box;
  int last = -1;
  for (int x = x0; x < x1; ++x) {
    int n = 0, top = y1, bottom = -1;
    for (int y = y0; y < y1; ++y)
      if (c.matches(pixel(rgba, width, x, y))) { ++n; top = std::min(top, y); bottom = std::max(bottom, y); }
    if (n >= (box ? 1 : minPerColumn)) {
      if (!box) box = BlobBox{x, top, x, bottom};
      box->x1 = x;
      box->y0 = std::min(box->y0, top);
      box->y1 = std::max(box->y1, bottom);
      last = x;
    } else if (box && x - last > maxGapPx) {
      break;
    }
  }
  return box;
}

}  // namespace saccade::agent::sdk
