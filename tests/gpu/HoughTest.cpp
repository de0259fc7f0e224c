// Tests of the Hough stage: GPU accumulator and peaks equal to the CPU reference bit for bit, and
// known synthetic lines (kept, rejected for length or gaps) found with the right endpoints.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "core/Rng.h"
#include "gpu/ComputeBatch.h"
#include "vision/EarlyVision.h"
#include "vision/Hough.h"
#include "vision/ref/HoughRef.h"
#include "GpuTestContext.h"

using namespace saccade;
using saccade::test::gpuContext;
using saccade::test::ValidationGuard;

namespace {

struct GpuHough {
  std::vector<uint32_t> accumulator;
  std::vector<vision::HoughPeak> peaks;
  std::vector<core::LineSegment> segments;
  uint32_t points = 0;
};

GpuHough runGpu(const std::vector<uint32_t>& mask, int W, int H, const vision::HoughSettings& s) {
  auto& ctx = gpuContext();
  auto maskBuf = gpu::Buffer::create(ctx, (mask.size() + 3) / 4 * 16, gpu::MemoryKind::Device);  // hough_compact reads uvec4s
  REQUIRE(maskBuf.ok());
  REQUIRE(gpu::uploadSpan(ctx, *maskBuf, std::span<const uint32_t>(mask)).ok());
  auto hough = vision::Hough::create(ctx, W, H, s);
  REQUIRE(hough.ok());
  auto batch = gpu::ComputeBatch::create(ctx);
  REQUIRE(batch.ok());
  REQUIRE(batch->begin().ok());
  hough->record(*batch, *maskBuf);
  REQUIRE(batch->submitAndWait().ok());
  GpuHough g;
  REQUIRE(hough->readAccumulator(g.accumulator).ok());
  g.peaks = hough->peaks();
  g.segments = hough->segments(mask, s);
  g.points = hough->edgePoints();
  return g;
}

void drawLine(std::vector<uint32_t>& mask, int W, int x0, int y0, int x1, int y1, int period = 0, int on = 0) {
  const int n = std::max(std::abs(x1 - x0), std::abs(y1 - y0));
  for (int i = 0; i <= n; ++i) {
    if (period > 0 && i % period >= on) continue;
    const int x = x0 + (x1 - x0) * i / std::max(n, 1), y = y0 + (y1 - y0) * i / std::max(n, 1);
    mask[static_cast<size_t>(y * W + x)] = 1;
  }
}

void checkSameAsReference(const GpuHough& g, const vision::ref::HoughRef& r) {
  CHECK(g.points == r.points.size());
  CHECK(g.accumulator == r.accumulator);
  REQUIRE(g.peaks.size() == r.peaks.size());
  for (size_t i = 0; i < g.peaks.size(); ++i) {
    CHECK(g.peaks[i].angle == r.peaks[i].angle);
    CHECK(g.peaks[i].rhoBin == r.peaks[i].rhoBin);
    CHECK(g.peaks[i].votes == r.peaks[i].votes);
  }
  CHECK(g.segments.size() == r.segments.size());
}

}  // namespace

TEST_SUITE("gpu") {

TEST_CASE("Hough finds known lines and rejects short and gappy ones") {
  ValidationGuard guard;
  const int W = 1024, H = 256;
  std::vector<uint32_t> mask(static_cast<size_t>(W * H), 0);
  drawLine(mask, W, 50, 100, 349, 100);            // horizontal, 300 px: kept
  drawLine(mask, W, 600, 20, 600, 219);            // vertical, 200 px: kept
  drawLine(mask, W, 700, 240, 749, 240);           // 50 px: too short
  drawLine(mask, W, 100, 30, 499, 30, 10, 6);      // 40% gaps (4 of every 10 px, shorter than a split): rejected
  drawLine(mask, W, 200, 180, 520, 184);           // slightly tilted roof edge (0.7 deg), 321 px: kept
  core::Rng rng(5);
  for (int i = 0; i < 400; ++i)
    mask[static_cast<size_t>(rng.uniformInt(0, H - 1) * W + rng.uniformInt(0, W - 1))] = 1;
  vision::HoughSettings s;
  const auto g = runGpu(mask, W, H, s);
  const auto r = vision::ref::houghLines(mask, W, H, s);
  checkSameAsReference(g, r);
  for (const auto& seg : g.segments)
    MESSAGE("segment " << (seg.horizontal ? "h" : "v") << " (" << seg.x0 << "," << seg.y0 << ")-(" << seg.x1 << ","
                       << seg.y1 << ") len " << seg.lengthPx << " gaps " << seg.gapPx << " votes " << seg.votes);
  REQUIRE(g.segments.size() == 3);
  auto find = [&](bool horizontal, float across) {
    return std::find_if(g.segments.begin(), g.segments.end(), [&](const core::LineSegment& l) {
      return l.horizontal == horizontal && std::abs((horizontal ? l.y0 : l.x0) - across) < 2.5f;
    });
  };
  auto h = find(true, 100);
  REQUIRE(h != g.segments.end());
  CHECK(std::abs(h->x0 - 50) <= 1);
  CHECK(std::abs(h->x1 - 349) <= 1);
  auto v = find(false, 600);
  REQUIRE(v != g.segments.end());
  CHECK(std::abs(v->y0 - 20) <= 1);
  CHECK(std::abs(v->y1 - 219) <= 1);
  auto tilted = find(true, 180);
  REQUIRE(tilted != g.segments.end());
  CHECK(std::abs(tilted->y1 - 184) <= 2.0f);
  CHECK(std::abs(tilted->x1 - 520) <= 1);
}

TEST_CASE("Hough caps the segment count and matches the reference on a random mask") {
  ValidationGuard guard;
  const int W = 333, H = 131;  // odd sizes
  std::vector<uint32_t> mask(static_cast<size_t>(W * H), 0);
  for (int y = 5; y < H; y += 9) drawLine(mask, W, 0, y, W - 1, y);  // 14 full-width lines
  core::Rng rng(9);
  for (auto& m : mask)
    if (rng.chance(0.03)) m = 1;
  vision::HoughSettings s;
  s.maxSegments = 10;
  const auto g = runGpu(mask, W, H, s);
  const auto r = vision::ref::houghLines(mask, W, H, s);
  checkSameAsReference(g, r);
  CHECK(g.segments.size() == 10);
}

TEST_CASE("Hough over the Sobel edges of a generated rooftop frame finds the roof tops") {
  ValidationGuard guard;
  // Two roof blocks on a sky background: tops at source y 200 and 170 (working y 160 and 136).
  core::Frame f = test::solidFrame(960, 320, 176, 176, 191);
  auto block = [&](int x0, int x1, int top) {
    for (int y = top; y < 320; ++y)
      for (int x = x0; x < x1; ++x)
        for (int c = 0; c < 3; ++c) f.rgba[static_cast<size_t>((y * 960 + x) * 4 + c)] = 80;
  };
  block(0, 420, 200);
  block(520, 960, 170);
  vision::EarlyVisionSettings es;  // 1024x256, radius 37.5
  es.radiusPx = 1e5f;              // no blur: edges stay sharp
  auto ev = vision::EarlyVision::create(gpuContext(), es);
  REQUIRE(ev.ok());
  vision::HoughSettings hs;
  auto hough = vision::Hough::create(gpuContext(), es.width, es.height, hs);
  REQUIRE(hough.ok());
  auto batch = gpu::ComputeBatch::create(gpuContext());
  REQUIRE(batch.ok());
  REQUIRE(batch->begin().ok());
  REQUIRE(ev->record(*batch, f, {512, 128}, es).ok());
  hough->record(*batch, ev->maskBuffer());
  REQUIRE(batch->submitAndWait().ok());
  const auto segs = hough->segments(ev->mask(), hs);
  const auto ref = vision::ref::houghLines(ev->mask(), es.width, es.height, hs);
  CHECK(segs.size() == ref.segments.size());
  auto has = [&](float y, float x0, float x1) {
    return std::any_of(segs.begin(), segs.end(), [&](const core::LineSegment& l) {
      return l.horizontal && std::abs(l.y0 - y) < 2.5f && l.x0 < x0 + 10 && l.x1 > x1 - 10;
    });
  };
  CHECK(has(160, 0, 447));     // 420 * 1024/960 = 448
  CHECK(has(136, 555, 1023));  // 520 * 1024/960 = 554.7
}

}  // TEST_SUITE
