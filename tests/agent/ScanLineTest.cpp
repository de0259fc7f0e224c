// The SDK's vectorised pixel scans (agent/sdk: ScanLine, Matcher4, ScrollShift, CharacterPrime):
// findRunRight / findRunsRight (row by row, 16 and 4 pixels at a time), findFirstRunRight (16-column
// blocks), findBlobRight (16- and 4-column groups), the ScrollShift profile and primeCharacter return
// exactly what the plain per-pixel loops below return, on random frames of a few colours (so runs,
// blobs and gaps occur), widths that are not multiples of 4 or 16, and parameters at their edges
// (tolerance 0, negative, above 255; xStep > 1; windows past the borders).
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <iterator>
#include <optional>
#include <vector>

#include "core/Rng.h"
#include "sdk/CharacterPrime.h"
#include "sdk/Matcher4.h"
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

TEST_CASE("findRunRight, findRunsRight, findFirstRunRight and findBlobRight (vectorised) equal the per-pixel loops") {
  saccade::core::Rng rng(7);
  const uint32_t palette[4] = {0x404048, 0x41474a, 0x9a6b3c, 0x101010};
  int runsFound = 0, blobsFound = 0, cases = 0, firstFound = 0, multiSet = 0;
  for (int iter = 0; iter < 800; ++iter) {
    // Widths up to 300: several 16-pixel blocks, runs across their borders, a narrower last block.
    const int w = static_cast<int>(rng.uniformInt(1, iter % 2 ? 70 : iter % 4 ? 140 : 300)), h = static_cast<int>(rng.uniformInt(1, 24));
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
    // Several sets in one pass (findRunsRight), and the preferred run among them (findFirstRunRight:
    // the rule applied to the per-set results), with up to 3 sets and preferPx 0..5.
    {
      const size_t nSets = static_cast<size_t>(rng.uniformInt(1, 3));
      std::vector<ColourSet> sets;
      for (size_t k = 0; k < nSets; ++k)
        sets.push_back({std::span<const uint32_t>(palette + rng.uniformInt(0, 3), 1), tolerances[rng.uniformInt(0, 5)]});
      std::vector<std::optional<RunStart>> refs, got(nSets + 1, RunStart{});
      for (const auto& set : sets) refs.push_back(refRun(f, w, h, x0, y0, y1, set, minRun, xStep));
      findRunsRight(f.data(), w, h, x0, y0, y1, sets, minRun, got, xStep);
      CHECK_FALSE(got[nSets].has_value());  // an entry without a set is reset
      for (size_t k = 0; k < nSets; ++k) {
        REQUIRE(got[k].has_value() == refs[k].has_value());
        if (got[k]) CHECK((got[k]->x == refs[k]->x && got[k]->y == refs[k]->y));
      }
      refs.clear();  // findFirstRunRight tests every column
      for (const auto& set : sets) refs.push_back(refRun(f, w, h, x0, y0, y1, set, minRun, 1));
      const int prefer = static_cast<int>(rng.uniformInt(0, 5));
      std::optional<RunStart> best;
      size_t bestSet = 0;
      for (size_t k = 0; k < nSets; ++k)
        if (refs[k] && (!best || refs[k]->x < best->x - prefer)) { best = refs[k]; bestSet = k; }
      const auto hit = findFirstRunRight(f.data(), w, h, x0, y0, y1, sets, minRun, prefer);
      REQUIRE(hit.has_value() == best.has_value());
      if (hit) {
        ++firstFound;
        multiSet += nSets > 1 && std::count_if(refs.begin(), refs.end(), [](const auto& run) { return run.has_value(); }) > 1;
        CHECK(hit->set == bestSet);
        CHECK(hit->at.x == best->x);
        CHECK(hit->at.y == best->y);
      }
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
  CHECK(blobsFound > cases / 8);
  CHECK(runsFound < cases);
  CHECK(firstFound > cases / 5);
  CHECK(multiSet > cases / 20);  // the preference between sets is exercised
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

#if defined(__SSE2__)
TEST_CASE("Matcher4's range test equals ColourSet::matches, channels and tolerances at their limits") {
  saccade::core::Rng rng(3);
  const uint32_t colours[] = {0x000000, 0xffffff, 0x00ff05, 0xfa0302, 0x74747f, 0x808080};
  const int tolerances[] = {0, 1, 2, 3, 6, 127, 128, 250, 254, 255};
  int matched = 0, tested = 0;
  for (int tol : tolerances)
    for (size_t n = 1; n <= 2; ++n)
      for (size_t first = 0; first + n <= std::size(colours); ++first) {
        const ColourSet set{std::span<const uint32_t>(colours + first, n), tol};
        const Matcher4 m4(set);
        REQUIRE(m4.ok());
        for (int iter = 0; iter < 200; ++iter) {
          uint8_t px[16];
          for (int i = 0; i < 16; ++i) {  // near a colour's channel (wrapping past 0 and 255), or anything
            const uint32_t c = colours[first + static_cast<size_t>(rng.uniformInt(0, static_cast<int64_t>(n) - 1))];
            const int ch = 16 - 8 * (i % 4);
            const int v = i % 4 == 3 || rng.uniformInt(0, 3) == 0 ? static_cast<int>(rng.uniformInt(0, 255))
                                                                   : static_cast<int>((c >> ch) & 0xff) + static_cast<int>(rng.uniformInt(-tol - 2, tol + 2));
            px[i] = static_cast<uint8_t>(v & 0xff);
          }
          int want = 0;
          for (int k = 0; k < 4; ++k) want |= set.matches(px + 4 * k) ? 1 << k : 0;
          CHECK(m4.mask(px) == want);
          matched += __builtin_popcount(static_cast<unsigned>(want));
          tested += 4;
        }
      }
  CHECK(matched > tested / 10);
  CHECK(matched < tested * 9 / 10);
  CHECK_FALSE(Matcher4(ColourSet{std::span<const uint32_t>(colours, 1), -1}).ok());
  CHECK_FALSE(Matcher4(ColourSet{std::span<const uint32_t>(colours, 1), 256}).ok());
}
#endif

TEST_CASE("primeCharacter (vectorised at step 2) equals the per-pixel loop") {
  saccade::core::Rng rng(5);
  const uint32_t runner = 0x24242c;
  int found = 0;
  for (int iter = 0; iter < 300; ++iter) {
    const int w = static_cast<int>(rng.uniformInt(1, 90)), h = static_cast<int>(rng.uniformInt(1, 30));
    std::vector<uint8_t> f(size_t(w) * size_t(h) * 4);
    const int density = static_cast<int>(rng.uniformInt(0, 6));
    for (size_t i = 0; i < f.size(); i += 4) {
      const bool near = rng.uniformInt(0, 9) < density;  // the runner's colour +-4 per channel, or anything
      for (int k = 0; k < 4; ++k) {
        const int c = static_cast<int>((runner >> (16 - 8 * k)) & 0xff);
        f[i + size_t(k)] = static_cast<uint8_t>(k < 3 && near ? std::clamp(c + static_cast<int>(rng.uniformInt(-4, 4)), 0, 255)
                                                              : static_cast<int>(rng.uniformInt(0, 255)));
      }
    }
    PrimeParams pp;
    pp.step = static_cast<int>(rng.uniformInt(0, 3)) == 0 ? 3 : 2;
    const int tolerances[] = {0, 3, 4, -1};
    pp.tolerance = tolerances[rng.uniformInt(0, 3)];
    pp.minPixels = static_cast<int>(rng.uniformInt(1, 6));
    const PrimeRegion region{static_cast<int>(rng.uniformInt(-2, w / 2)), static_cast<int>(rng.uniformInt(-2, h / 2)),
                             static_cast<int>(rng.uniformInt(w / 2, w + 3)), static_cast<int>(rng.uniformInt(h / 2, h + 3))};
    const int gap = static_cast<int>(rng.uniformInt(0, 12));
    // The reference: the loop as it was before vectorising.
    const int x0 = std::clamp(region.x0, 0, w), x1 = std::clamp(region.x1, x0, w), y0 = std::clamp(region.y0, 0, h),
              y1 = std::clamp(region.y1, y0, h);
    std::optional<PrimedBlob> ref;
    {
      PrimedBlob blob;
      double sumX = 0, sumY = 0;
      int lastX = -1;
      bool ended = false;
      for (int x = x0; x < x1 && !ended; x += pp.step) {
        int n = 0, minY = 0, maxY = 0;
        long colSumY = 0;
        for (int y = y0; y < y1; y += pp.step) {
          const uint8_t* q = at(f, w, x, y);
          if (std::abs(q[0] - 0x24) > pp.tolerance || std::abs(q[1] - 0x24) > pp.tolerance || std::abs(q[2] - 0x2c) > pp.tolerance) continue;
          if (n == 0) minY = y;
          maxY = y;
          ++n;
          colSumY += y;
        }
        if (n == 0) continue;
        if (lastX >= 0 && x - lastX > gap) { ended = true; continue; }
        if (blob.pixels == 0) { blob.x0 = x; blob.y0 = minY; blob.y1 = maxY; }
        blob.x1 = x;
        blob.y0 = std::min(blob.y0, minY);
        blob.y1 = std::max(blob.y1, maxY);
        blob.pixels += n;
        sumX += static_cast<double>(x) * n;
        sumY += static_cast<double>(colSumY);
        lastX = x;
      }
      if (blob.pixels >= pp.minPixels) {
        blob.cx = static_cast<float>(sumX / blob.pixels);
        blob.cy = static_cast<float>(sumY / blob.pixels);
        ref = blob;
      }
    }
    const auto got = primeCharacter(f.data(), w, h, region, pp, gap);
    CAPTURE(iter);
    REQUIRE(got.has_value() == ref.has_value());
    if (!got) continue;
    ++found;
    CHECK(got->x0 == ref->x0);
    CHECK(got->x1 == ref->x1);
    CHECK(got->y0 == ref->y0);
    CHECK(got->y1 == ref->y1);
    CHECK(got->pixels == ref->pixels);
    CHECK(got->cx == ref->cx);
    CHECK(got->cy == ref->cy);
  }
  CHECK(found > 50);
}
