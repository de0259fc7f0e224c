// ScanLine (agent/sdk/ScanLine.h): the vectorised findRunRight (row by row, four pixels at a time)
// and findBlobRight (four columns at a time) return exactly what the plain per-pixel loops below
// return, on random frames of a few colours (so runs, blobs and gaps occur), widths that are not
// multiples of 4, and parameters at their edges (tolerance 0, negative, above 255; xStep > 1;
// windows past the borders).
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <optional>
#include <vector>

#include "core/Rng.h"
#include "sdk/ScanLine.h"
#include "sdk/ScrollShift.h"

using namespace saccade::agent::sdk;

namespace {

const uint8_t* at(const std::vector<uint8_t>& f, int w, int x, int y) { return f.data() + (size_t(y) * size_t(w) + size_t(x)) * 4; }

// The loops as they were before vectorising (column by column).
std::optional<RunStart> refRun(const std::vector<uint8_t>& f, int w, int h, int x0, int y0, int y1, const ColourSet& c,
                               int minRun, int xStep) {
  y0 = std::max(0, y0);
  y1 = std::min(h, y1);
  for (int x = std::max(0, x0); x < w; x += std::max(1, xStep))
    for (int y = y0; y < y1; ++y) {
      if (!c.matches(at(f, w, x, y))) continue;
      int run = 1;
      while (run < minRun && x + run < w && c.matches(at(f, w, x + run, y))) ++run;
      if (run >= minRun || x + run >= w) return RunStart{x, y};
    }
  return std::nullopt;
}

std::optional<BlobBox> refBlob(const std::vector<uint8_t>& f, int w, int h, int x0, int x1, int y0, int y1,
                               const ColourSet& c, int minPerColumn, int maxGap) {
  x0 = std::max(0, x0);
  x1 = std::min(w, x1);
  y0 = std::max(0, y0);
  y1 = std::min(h, y1);
  std::optional<BlobBox> box;
  int last = -1;
  for (int x = x0; x < x1; ++x) {
    int n = 0, top = y1, bottom = -1;
    for (int y = y0; y < y1; ++y)
      if (c.matches(at(f, w, x, y))) { ++n; top = std::min(top, y); bottom = std::max(bottom, y); }
    if (n >= (box ? 1 : minPerColumn)) {
      if (!box) box = BlobBox{x, top, x, bottom};
      box->x1 = x;
      box->y0 = std::min(box->y0, top);
      box->y1 = std::max(box->y1, bottom);
      last = x;
    } else if (box && x - last > maxGap) {
      break;
    }
  }
  return box;
}

}  // namespace

TEST_CASE("findRunRight and findBlobRight (vectorised) equal the per-pixel loops") {
  saccade::core::Rng rng(7);
  const uint32_t palette[4] = {0x404048, 0x41474a, 0x9a6b3c, 0x101010};
  int runsFound = 0, blobsFound = 0, cases = 0;
  for (int iter = 0; iter < 400; ++iter) {
    const int w = static_cast<int>(rng.uniformInt(1, 70)), h = static_cast<int>(rng.uniformInt(1, 24));
    std::vector<uint8_t> f(size_t(w) * size_t(h) * 4);
    // Sparse or dense patches of the palette's colours, +-3 per channel, on random pixels.
    const int density = static_cast<int>(rng.uniformInt(1, 8));
    for (size_t i = 0; i < f.size(); i += 4) {
      const uint32_t c = rng.uniformInt(0, 9) < density ? palette[rng.uniformInt(0, 3)] : static_cast<uint32_t>(rng.uniformInt(0, 0xffffff));
      f[i] = static_cast<uint8_t>(std::clamp(static_cast<int>((c >> 16) & 0xff) + static_cast<int>(rng.uniformInt(-3, 3)), 0, 255));
      f[i + 1] = static_cast<uint8_t>(std::clamp(static_cast<int>((c >> 8) & 0xff) + static_cast<int>(rng.uniformInt(-3, 3)), 0, 255));
      f[i + 2] = static_cast<uint8_t>(std::clamp(static_cast<int>(c & 0xff) + static_cast<int>(rng.uniformInt(-3, 3)), 0, 255));
      f[i + 3] = static_cast<uint8_t>(rng.uniformInt(0, 255));
    }
    const int tolerances[] = {0, 1, 2, 3, -1, 300};
    const ColourSet c{std::span<const uint32_t>(palette, static_cast<size_t>(rng.uniformInt(1, 2))),
                      tolerances[rng.uniformInt(0, 5)]};
    const int x0 = static_cast<int>(rng.uniformInt(-3, w)), x1 = static_cast<int>(rng.uniformInt(x0 - 1, w + 4));
    const int y0 = static_cast<int>(rng.uniformInt(-2, h)), y1 = static_cast<int>(rng.uniformInt(y0, h + 3));
    const int minRun = static_cast<int>(rng.uniformInt(1, 12)), xStep = rng.uniformInt(0, 4) == 0 ? 3 : 1;
    const int minPer = static_cast<int>(rng.uniformInt(1, 4)), gap = static_cast<int>(rng.uniformInt(0, 6));
    CAPTURE(iter);
    const auto r = findRunRight(f.data(), w, h, x0, y0, y1, c, minRun, xStep), rr = refRun(f, w, h, x0, y0, y1, c, minRun, xStep);
    REQUIRE(r.has_value() == rr.has_value());
    if (r) {
      ++runsFound;
      CHECK(r->x == rr->x);
      CHECK(r->y == rr->y);
    }
    const auto b = findBlobRight(f.data(), w, h, x0, x1, y0, y1, c, minPer, gap), rb = refBlob(f, w, h, x0, x1, y0, y1, c, minPer, gap);
    REQUIRE(b.has_value() == rb.has_value());
    if (b) {
      ++blobsFound;
      CHECK(b->x0 == rb->x0);
      CHECK(b->x1 == rb->x1);
      CHECK(b->y0 == rb->y0);
      CHECK(b->y1 == rb->y1);
    }
    ++cases;
  }
  // The frames exercise both outcomes.
  CHECK(runsFound > cases / 5);
  CHECK(blobsFound > cases / 5);
  CHECK(runsFound < cases);
}

TEST_CASE("ScrollShift's profile and columns (vectorised at step 2) equal the per-pixel loop") {
  saccade::core::Rng rng(11);
  const uint32_t occluder[1] = {0x101010};
  int occluded = 0;
  for (int iter = 0; iter < 300; ++iter) {
    const int w = static_cast<int>(rng.uniformInt(10, 90)), h = static_cast<int>(rng.uniformInt(2, 20));
    std::vector<uint8_t> f(size_t(w) * size_t(h) * 4);
    for (size_t i = 0; i < f.size(); i += 4) {
      const bool occ = rng.uniformInt(0, 30) == 0;
      for (int k = 0; k < 3; ++k) f[i + size_t(k)] = occ ? 0x10 : static_cast<uint8_t>(rng.uniformInt(0, 255));
      f[i + 3] = static_cast<uint8_t>(rng.uniformInt(0, 255));
    }
    ScrollShiftParams p;
    p.step = rng.uniformInt(0, 3) == 0 ? 3 : 2;
    const int top = static_cast<int>(rng.uniformInt(0, h - 1)), bottom = static_cast<int>(rng.uniformInt(top + 1, h));
    const ColourSet occ{std::span<const uint32_t>(occluder, 1), 0};
    const bool withOcc = rng.uniformInt(0, 1) == 1;
    const std::pair<int, int> span{static_cast<int>(rng.uniformInt(0, w / 2)), static_cast<int>(rng.uniformInt(w / 2, w))};
    const bool withSpan = rng.uniformInt(0, 1) == 1;
    ScrollShift shift(p);
    shift.update(f.data(), w, h, top, bottom, withSpan ? std::span<const std::pair<int, int>>(&span, 1) : std::span<const std::pair<int, int>>{},
                 withOcc ? &occ : nullptr);
    // The reference: the loop as it was before vectorising.
    const int step = p.step, cols = (w - step) / step;
    if (cols < 4 || bottom - top < step) {
      CHECK(shift.profile().empty());
      continue;
    }
    std::vector<float> ref(size_t(cols), 0.0f);
    std::vector<uint8_t> used(size_t(cols), withSpan ? 0 : 1);
    if (withSpan)
      for (int i = std::max(0, span.first / step); i < cols && i * step + step < span.second; ++i) used[size_t(i)] = 1;
    int rows = 0;
    for (int y = top; y < bottom; y += step, ++rows)
      for (int i = 0; i < cols; ++i) {
        auto luma = [&](int x) { const uint8_t* q = at(f, w, x, y); return q[0] + q[1] + q[2]; };
        ref[size_t(i)] += static_cast<float>(std::abs(luma((i + 1) * step) - luma(i * step)));
        if (withOcc && occ.matches(at(f, w, i * step, y)) && used[size_t(i)]) { used[size_t(i)] = 0; ++occluded; }
      }
    for (float& v : ref) v /= static_cast<float>(rows);
    CAPTURE(iter);
    CHECK(shift.profile() == ref);
    CHECK(shift.columnsUsed() == used);
  }
  CHECK(occluded > 50);  // the occluder test is exercised
}
