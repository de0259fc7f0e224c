// ScanLine implementation (ScanLine.h).
#include "sdk/ScanLine.h"

#include <algorithm>
#include <cstdlib>
#include <vector>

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
  std::optional<RunStart> out;
  findRunsRight(rgba, width, height, x0, y0, y1, std::span<const ColourSet>(&c, 1), minRunPx,
                std::span<std::optional<RunStart>>(&out, 1), xStep);
  return out;
}

void findRunsRight(const uint8_t* rgba, int width, int height, int x0, int y0, int y1, std::span<const ColourSet> sets,
                   int minRunPx, std::span<std::optional<RunStart>> out, int xStep) {
  const size_t n = std::min(sets.size(), out.size());
  for (auto& o : out) o.reset();
  if (!rgba || n == 0) return;
  if (n > kMaxRunSets) {
    findRunsRight(rgba, width, height, x0, y0, y1, sets.first(kMaxRunSets), minRunPx, out.first(kMaxRunSets), xStep);
    findRunsRight(rgba, width, height, x0, y0, y1, sets.subspan(kMaxRunSets), minRunPx, out.subspan(kMaxRunSets), xStep);
    return;
  }
  y0 = std::max(0, y0);
  y1 = std::min(height, y1);
  x0 = std::max(0, x0);
  xStep = std::max(1, xStep);
  // Row by row (each row is contiguous in memory; a column-first scan read one cache line per pixel
  // tested): the leftmost run start of each row, searched only left of the best so far, so the
  // result is the column-first answer (the first column, then its topmost row). Per set its own
  // best; the row's pixels are loaded once for all sets.
  int bestX[kMaxRunSets], bestY[kMaxRunSets];
  bool simd[kMaxRunSets];
#if defined(__SSE2__)
  Matcher4 m4[kMaxRunSets];
#endif
  for (size_t i = 0; i < n; ++i) {
    bestX[i] = width;
    bestY[i] = 0;
#if defined(__SSE2__)
    m4[i] = Matcher4(sets[i]);
    simd[i] = xStep == 1 && m4[i].ok();
#else
    simd[i] = false;
#endif
  }
  for (int y = y0; y < y1; ++y) {
    int xEnd = x0;  // no set can improve at or right of this column in this row
    for (size_t i = 0; i < n; ++i) xEnd = std::max(xEnd, bestX[i]);
    if (xEnd <= x0) break;
    // open[i]: set i is still searching this row (its candidates are the columns below bestX[i]).
    bool open[kMaxRunSets];
    int nOpen = 0;
    for (size_t i = 0; i < n; ++i) nOpen += (open[i] = simd[i] && bestX[i] > x0);
    // A candidate of set i at column xc (in order along the row): a run start ends the row for it.
    auto candidate = [&](size_t i, int xc) {
      if (!startsRun(rgba, width, xc, y, sets[i], minRunPx)) return false;
      bestX[i] = xc;
      bestY[i] = y;
      return true;
    };
    int x = x0;
#if defined(__SSE2__)
    // 16 pixels per step while any set is open, then 4: the same columns in the same order.
    auto block = [&](int count, auto&& maskOf) {
      for (size_t i = 0; i < n; ++i) {
        if (!open[i]) continue;
        if (x >= bestX[i]) { open[i] = false; --nOpen; continue; }
        const int full = maskOf(i);
        int m = bestX[i] - x < count ? full & ((1 << (bestX[i] - x)) - 1) : full;
        for (; m; m &= m - 1) {
          // The run from a candidate lane is read off the mask (its consecutive ones); only a run
          // that reaches the end of the block is followed pixel by pixel. The block lies inside the
          // row, so a run cut inside it is not cut by the border.
          const int lane = __builtin_ctz(static_cast<unsigned>(m));
          const int ones = __builtin_ctz(~(static_cast<unsigned>(full) >> lane));
          const bool starts = ones >= minRunPx || (lane + ones >= count && startsRun(rgba, width, x + lane, y, sets[i], minRunPx));
          if (starts) {
            bestX[i] = x + lane;
            bestY[i] = y;
            open[i] = false;
            --nOpen;
            break;
          }
        }
      }
    };
    for (; nOpen > 0 && x + 16 <= xEnd; x += 16) {
      const uint8_t* p = pixel(rgba, width, x, y);
      const __m128i v[4] = {_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)),
                            _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16)),
                            _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 32)),
                            _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 48))};
      block(16, [&](size_t i) { return m4[i].mask16(v); });
    }
    for (; nOpen > 0 && x + 4 <= xEnd; x += 4) {
      const uint8_t* p = pixel(rgba, width, x, y);
      block(4, [&](size_t i) { return m4[i].mask(p); });
    }
#endif
    // The rest of the row: the columns the vector steps did not reach (all of them for a set
    // without a vector test: xStep > 1, or a tolerance or colour count Matcher4 does not take).
    for (size_t i = 0; i < n; ++i) {
      if (simd[i] && !open[i]) continue;
      for (int xc = simd[i] ? x : x0; xc < bestX[i]; xc += xStep)
        if (sets[i].matches(pixel(rgba, width, xc, y)) && candidate(i, xc)) break;
    }
  }
  for (size_t i = 0; i < n; ++i)
    if (bestX[i] < width) out[i] = RunStart{bestX[i], bestY[i]};
}

namespace {

// findFirstRunRight's choice among per-set results (the rule in ScanLine.h).
std::optional<RunHit> preferred(std::span<const std::optional<RunStart>> runs, int preferPx) {
  std::optional<RunHit> best;
  for (size_t i = 0; i < runs.size(); ++i)
    if (runs[i] && (!best || runs[i]->x < best->at.x - preferPx)) best = RunHit{*runs[i], i};
  return best;
}

}  // namespace

std::optional<RunHit> findFirstRunRight(const uint8_t* rgba, int width, int height, int x0, int y0, int y1,
                                        std::span<const ColourSet> sets, int minRunPx, int preferPx) {
  const size_t n = sets.size();
  std::optional<RunStart> runs[kMaxRunSets];
  if (!rgba || n == 0) return std::nullopt;
  bool simd = n <= kMaxRunSets && preferPx >= 0;
#if defined(__SSE2__)
  Matcher4 m4[kMaxRunSets];
  for (size_t i = 0; simd && i < n; ++i) simd = (m4[i] = Matcher4(sets[i])).ok();
#else
  simd = false;
#endif
  if (!simd) {  // the definition itself: every set's run, then the rule
    std::vector<std::optional<RunStart>> all(n);
    findRunsRight(rgba, width, height, x0, y0, y1, sets, minRunPx, all);
    return preferred(all, preferPx);
  }
#if defined(__SSE2__)
  y0 = std::max(0, y0);
  y1 = std::min(height, y1);
  x0 = std::max(0, x0);
  const int reach = static_cast<int>(n - 1) * preferPx;  // how far right of the leftmost run a run can matter
  int found = 0, leftmost = width;
  for (int bx = x0; bx < width && found < static_cast<int>(n) && !(found > 0 && bx > leftmost + reach); bx += 16) {
    // Per open set, the leftmost column of this block with a run start (16: none yet) and its top row.
    int col[kMaxRunSets], row[kMaxRunSets];
    for (size_t i = 0; i < n; ++i) col[i] = runs[i] ? 0 : 16;
    const int bw = std::min(16, width - bx);
    // The next block's line of each row, asked for while this one is tested: one cache line per row,
    // rows a page apart, which the hardware prefetcher does not follow (live: 0.066 -> 0.041 ms/frame).
    const bool ahead = bx + 32 <= width;
    for (int y = y0; y < y1; ++y) {
      const uint8_t* p = pixel(rgba, width, bx, y);
      if (ahead) __builtin_prefetch(p + 64 + 63);
      if (bw == 16) {
        const __m128i v[4] = {_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)),
                              _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16)),
                              _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 32)),
                              _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 48))};
        for (size_t i = 0; i < n; ++i) {
          if (col[i] == 0) continue;  // found earlier, or column bx already holds its start
          const int full = m4[i].mask16(v);
          // A run from a lane is read off the mask (its consecutive ones); only one that reaches the
          // end of the block is followed pixel by pixel. The block lies inside the row, so a run
          // cut inside it is not cut by the border.
          for (int m = full & ((1 << col[i]) - 1); m; m &= m - 1) {
            const int lane = __builtin_ctz(static_cast<unsigned>(m));
            const int ones = __builtin_ctz(~(static_cast<unsigned>(full) >> lane));
            if (ones >= minRunPx || (lane + ones >= 16 && startsRun(rgba, width, bx + lane, y, sets[i], minRunPx))) {
              col[i] = lane;
              row[i] = y;
              break;
            }
          }
        }
      } else {  // the last, narrower block: pixel by pixel
        for (size_t i = 0; i < n; ++i)
          for (int lane = 0; lane < std::min(bw, col[i]); ++lane)
            if (sets[i].matches(p + 4 * lane) && startsRun(rgba, width, bx + lane, y, sets[i], minRunPx)) {
              col[i] = lane;
              row[i] = y;
              break;
            }
      }
    }
    for (size_t i = 0; i < n; ++i)
      if (!runs[i] && col[i] < 16) {
        runs[i] = RunStart{bx + col[i], row[i]};
        ++found;
        leftmost = std::min(leftmost, bx + col[i]);
      }
  }
  return preferred(std::span<const std::optional<RunStart>>(runs, n), preferPx);
#endif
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
  // Sixteen columns (one cache line of a row) tested together down the rows first: most hold none of
  // the colours and cost three operations per colour and vector. Columns with a match are counted in
  // groups of four, then taken in order: a blob that ends inside a group costs at most fifteen extra
  // columns of counting, never a different box.
  const Matcher4 m4(c);
  auto group4 = [&](int xg) {
    int n[4] = {0, 0, 0, 0}, top[4] = {y1, y1, y1, y1}, bottom[4] = {-1, -1, -1, -1};
    for (int y = y0; y < y1; ++y)
      for (int m = m4.mask(pixel(rgba, width, xg, y)); m; m &= m - 1) {
        const int lane = __builtin_ctz(static_cast<unsigned>(m));
        if (n[lane]++ == 0) top[lane] = y;
        bottom[lane] = y;
      }
    for (int i = 0; i < 4; ++i)
      if (!column(xg + i, n[i], top[i], bottom[i])) return false;
    return true;
  };
  if (m4.ok()) {
    for (; x + 16 <= x1; x += 16) {
      __m128i any[4] = {_mm_setzero_si128(), _mm_setzero_si128(), _mm_setzero_si128(), _mm_setzero_si128()};
      for (int y = y0; y < y1; ++y) {
        const uint8_t* p = pixel(rgba, width, x, y);
        for (int k = 0; k < 4; ++k) any[k] = _mm_or_si128(any[k], m4.lanes(p + 16 * k));
      }
      for (int k = 0; k < 4; ++k) {
        if (_mm_movemask_epi8(any[k]) != 0) {
          if (!group4(x + 4 * k)) return box;
        } else {
          for (int i = 0; i < 4; ++i)
            if (!column(x + 4 * k + i, 0, y1, -1)) return box;
        }
      }
    }
    for (; x + 4 <= x1; x += 4)
      if (!group4(x)) return box;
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
