// Tests of salient-point candidates on the GPU against the CPU reference, greedy inhibition and
// sampling, on synthetic saliency maps with known peaks.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "core/Rng.h"
#include "gpu/ComputeBatch.h"
#include "vision/SalientPoints.h"
#include "GpuTestContext.h"

using namespace saccade;
using saccade::test::gpuContext;
using saccade::test::ValidationGuard;

namespace {

struct Blob { float x, y, amp, sigma; };

std::vector<float> blobMap(int W, int H, const std::vector<Blob>& blobs) {
  std::vector<float> m(static_cast<size_t>(W * H), 0.0f);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      float v = 0;
      for (const auto& b : blobs) {
        const float dx = static_cast<float>(x) - b.x, dy = static_cast<float>(y) - b.y;
        v = std::max(v, b.amp * std::exp(-(dx * dx + dy * dy) / (2 * b.sigma * b.sigma)));
      }
      m[static_cast<size_t>(y * W + x)] = v;
    }
  return m;
}

std::vector<vision::SalientCandidate> sorted(std::vector<vision::SalientCandidate> c) {
  std::sort(c.begin(), c.end(), [](const auto& a, const auto& b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
  return c;
}

}  // namespace

TEST_SUITE("gpu") {

TEST_CASE("salient candidates on the GPU equal the reference and inhibition keeps the stronger of close peaks") {
  ValidationGuard guard;
  // 257 wide: one pixel per invocation; 256: the ROW4 path (4 pixels per invocation).
  for (const int W : {257, 256}) {
    CAPTURE(W);
    const int H = 129;
    const std::vector<Blob> blobs = {{40, 30, 1.0f, 4}, {48, 30, 0.9f, 4},   // 8 px apart: inhibited
                                     {200, 100, 0.8f, 5}, {120, 64, 0.3f, 5}};  // below half the max: ignored
    const auto map = blobMap(W, H, blobs);
    auto& ctx = gpuContext();
    auto buf = gpu::Buffer::create(ctx, (map.size() + 3) / 4 * 16, gpu::MemoryKind::Device);  // salient_max reads vec4s
    REQUIRE(buf.ok());
    REQUIRE(gpu::uploadSpan(ctx, *buf, std::span<const float>(map)).ok());
    vision::SalientSettings s;
    auto peaks = vision::SalientPeaks::create(ctx, W, H, s);
    REQUIRE(peaks.ok());
    REQUIRE(gpu::submitOnce(ctx, [&](gpu::ComputeBatch& b) { peaks->record(b, *buf, s); }).ok());
    float refMax = 0;
    const auto ref = vision::ref::salientCandidatesRef(map, W, H, s.fraction, refMax);
    CHECK(peaks->maxValue() == refMax);
    const auto gpuC = sorted(peaks->candidates()), refC = sorted(ref);
    REQUIRE(gpuC.size() == refC.size());
    for (size_t i = 0; i < gpuC.size(); ++i) {
      CHECK(gpuC[i].x == refC[i].x);
      CHECK(gpuC[i].y == refC[i].y);
      CHECK(gpuC[i].value == refC[i].value);
  }
  const auto points = vision::selectSalientPoints(peaks->candidates(), peaks->maxValue(), s);
  REQUIRE(points.size() == 2);
  CHECK(points[0].x == 40);
  CHECK(points[0].y == 30);
  CHECK(points[0].saliency == doctest::Approx(1.0f));
  CHECK(points[1].x == 200);
  CHECK(points[1].y == 100);
  }
}

}  // TEST_SUITE
