// ScanLine implementation (ScanLine.h).
#include "sdk/ScanLine.h"

#include <algorithm>
#include <cstdlib>

#include "sdk/Matcher4.h"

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

namespace {

// findRunRight's test at one pixel that matches: a run of minRunPx, or one cut by the right border.
bool startsRun(const uint8_t* rgba, int width, int x, int y, const ColourSet& c, int minRunPx) {
  int run = 1;
  while (run < minRunPx && x + run < width && c.matches(pixel(rgba, width, x + run, y))) ++run;
  return run >= minRunPx || x + run >= width;
}

}  // namespace

std::optional<RunStart> findRunRight(const uint8_t* rgba, int width, int height, int x0, int y0, int y1,
                                     const ColourSet& c, int minRunPx, int xStep) {
  if (!rgba) return std::nullopt;
  y0 = std::max(0, y0);
  y1 = std::min(height, y1);
  x0 = std::max(0, x0);
  xStep = std::max(1, xStep);
  // Row by row (each row is contiguous in memory; a column-first scan read one cache line per pixel
  // tested): the leftmost run start of each row, searched only left of the best so far, so the
  // result is the column-first answer (the first column, then its topmost row).
  int bestX = width, bestY = 0;
#if defined(__SSE2__)
  const Matcher4 m4(c);
  const bool simd = xStep == 1 && m4.ok();
#else
  const bool simd = false;
#endif
  for (int y = y0; y < y1 && bestX > x0; ++y) {
    int x = x0;
#if defined(__SSE2__)
    if (simd) {
      bool found = false;
      for (; x + 4 <= bestX && !found; x += 4)
        for (int m = m4.mask(pixel(rgba, width, x, y)); m; m &= m - 1) {
          const int lane = __builtin_ctz(static_cast<unsigned>(m));
          if (startsRun(rgba, width, x + lane, y, c, minRunPx)) {
            bestX = x + lane;
            bestY = y;
            found = true;
            break;
          }
        }
      if (found) continue;
    }
#endif
    for (; x < bestX; x += xStep)
      if (c.matches(pixel(rgba, width, x, y)) && startsRun(rgba, width, x, y, c, minRunPx)) {
        bestX = x;
        bestY = y;
        break;
      }
  }
  if (bestX >= width) return std::nullopt;
  return RunStart{bestX, bestY};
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
  // One column's matches (count, top and bottom row) into the box; false: the blob has ended.
  auto column = [&](int x, int n, int top, int bottom) {
    if (n >= (box ? 1 : minPerColumn)) {
      if (!box) box = BlobBox{x, top, x, bottom};
      box->x1 = x;
      box->y0 = std::min(box->y0, top);
      box->y1 = std::max(box->y1, bottom);
      last = x;
    } else if (box && x - last > maxGapPx) {
      return false;
    }
    return true;
  };
  int x = x0;
#if defined(__SSE2__)
  // Four columns counted together, then taken in order: a blob that ends inside a group costs at
  // most three extra columns of counting, never a different box.
  const Matcher4 m4(c);
  if (m4.ok())
    for (; x + 4 <= x1; x += 4) {
      int n[4] = {0, 0, 0, 0}, top[4] = {y1, y1, y1, y1}, bottom[4] = {-1, -1, -1, -1};
      for (int y = y0; y < y1; ++y)
        for (int m = m4.mask(pixel(rgba, width, x, y)); m; m &= m - 1) {
          const int lane = __builtin_ctz(static_cast<unsigned>(m));
          if (n[lane]++ == 0) top[lane] = y;
          bottom[lane] = y;
        }
      for (int i = 0; i < 4; ++i)
        if (!column(x + i, n[i], top[i], bottom[i])) return box;
    }
#endif
  for (; x < x1; ++x) {
    int n = 0, top = y1, bottom = -1;
    for (int y = y0; y < y1; ++y)
      if (c.matches(pixel(rgba, width, x, y))) { ++n; top = std::min(top, y); bottom = std::max(bottom, y); }
    if (!column(x, n, top, bottom)) break;
  }
  return box;
}

}  // namespace saccade::agent::sdk
