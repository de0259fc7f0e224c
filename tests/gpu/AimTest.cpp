// Tests of the AIM saliency kernels (Aim.h) against the CPU reference (ref/AimRef.h): a known
// answer (an odd square on a uniform background is the maximum), exact histograms on inputs whose
// scaled values sit on bin centres, and random images of several sizes and scales (odd ones
// included) with tolerances for float-rounding bin flips; validation layers on.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "gpu/ComputeBatch.h"
#include "vision/Aim.h"
#include "vision/EarlyVision.h"
#include "vision/ref/AimRef.h"
#include "GpuTestContext.h"

using namespace saccade;
using saccade::test::gpuContext;
using saccade::test::ValidationGuard;

namespace {

struct AimGpuRun {
  std::vector<float> planes, features, info, smoothed, map, saliency;
  std::vector<uint32_t> histograms;
};

AimGpuRun runGpu(const vision::AimBasis& basis, const cv::Mat& rgba, const vision::AimSettings& s) {
  auto& ctx = gpuContext();
  auto input = gpu::Buffer::create(ctx, rgba.total() * 16, gpu::MemoryKind::Device);
  REQUIRE(input.ok());
  REQUIRE(gpu::uploadSpan(ctx, *input, std::span<const float>(reinterpret_cast<const float*>(rgba.data), rgba.total() * 4)).ok());
  auto stage = vision::AimStage::create(ctx, basis, rgba.cols, rgba.rows, s);
  REQUIRE_MESSAGE(stage.ok(), (stage.ok() ? "" : stage.error().message));
  auto batch = gpu::ComputeBatch::create(ctx);
  REQUIRE(batch.ok());
  REQUIRE(batch->begin().ok());
  REQUIRE(stage->record(*batch, *input, s).ok());
  REQUIRE(batch->submitAndWait().ok());
  AimGpuRun r;
  REQUIRE(stage->readPlanes(r.planes).ok());
  REQUIRE(stage->readFeatures(r.features).ok());
  REQUIRE(stage->readHistograms(r.histograms).ok());
  REQUIRE(stage->readInfo(r.info).ok());
  REQUIRE(stage->readSmoothed(r.smoothed).ok());
  REQUIRE(stage->readMap(r.map).ok());
  REQUIRE(stage->readSaliency(r.saliency).ok());
  return r;
}

cv::Mat toFloatRgba(const core::Frame& f) {
  cv::Mat rgba8(f.height, f.width, CV_8UC4, const_cast<uint8_t*>(f.rgba.data()));
  cv::Mat out;
  rgba8.convertTo(out, CV_32FC4, 1.0 / 255.0);
  return out;
}

struct Diff {
  double maxAbs = 0, meanAbs = 0;
  size_t over = 0;  // elements with |a - b| > threshold
};
Diff diff(const std::vector<float>& a, const cv::Mat& b, double threshold = 1e-3) {
  REQUIRE(b.isContinuous());
  REQUIRE(a.size() == b.total());
  const auto* p = b.ptr<float>(0);
  Diff d;
  for (size_t i = 0; i < a.size(); ++i) {
    const double e = std::abs(static_cast<double>(a[i]) - p[i]);
    d.maxAbs = std::max(d.maxAbs, e);
    d.meanAbs += e;
    if (e > threshold) ++d.over;
  }
  d.meanAbs /= static_cast<double>(std::max<size_t>(1, a.size()));
  return d;
}

cv::Mat blobImage(int w, int h, cv::Rect square) {
  cv::Mat m(h, w, CV_32FC4, cv::Scalar(0.5f, 0.5f, 0.5f, 1.0f));
  m(square).setTo(cv::Scalar(0.9f, 0.1f, 0.2f, 1.0f));
  return m;
}

}  // namespace

TEST_SUITE("gpu") {

TEST_CASE("AIM: an odd square on a uniform background is the saliency maximum (GPU and reference)") {
  ValidationGuard guard;
  const auto basis = vision::randomAimBasis(6, 5, 5);
  const cv::Rect square(61, 23, 5, 5);
  const cv::Mat img = blobImage(97, 51, square);
  for (bool blur : {false, true}) {
    vision::AimSettings s;
    s.scale = 1.0f;
    s.blur = blur;
    s.blurSigmaPx = 1.5f;
    const auto g = runGpu(basis, img, s);
    const auto r = vision::ref::runAim(basis, img, s);
    const auto it = std::max_element(g.saliency.begin(), g.saliency.end());
    const int at = static_cast<int>(it - g.saliency.begin());
    const int x = at % img.cols, y = at / img.cols, slack = basis.patch / 2 + 1;
    CHECK(*it == doctest::Approx(1.0f));
    CHECK(x >= square.x - slack);
    CHECK(x < square.x + square.width + slack);
    CHECK(y >= square.y - slack);
    CHECK(y < square.y + square.height + slack);
    const Diff d = diff(g.saliency, r.working);
    CHECK(d.maxAbs < 1e-4);
    for (size_t i = 0; i < g.histograms.size(); ++i) CHECK(g.histograms[i] == r.histograms[i]);
  }
}

TEST_CASE("AIM: histograms match exactly when scaled values sit on bin centres") {
  ValidationGuard guard;
  // Delta filters: feature n reads one pixel of channel n % 3, so features are pixel values. The
  // image holds multiples of 1/255 with 0 and 1 in every channel, so v*255 is an integer +- ulps
  // and no value is near a bin boundary (k + 0.5): bins must agree exactly, in both scalings.
  const int p = 3, K = 5;
  vision::AimBasis basis;
  basis.features = K;
  basis.patch = p;
  basis.rows.assign(static_cast<size_t>(K * basis.dims()), 0.0f);
  for (int n = 0; n < K; ++n) {
    const int c = n % 3, dy = n % p, dx = (n / 3) % p;
    basis.rows[static_cast<size_t>(n * basis.dims() + dy + p * dx + p * p * c)] = 1.0f;
  }
  core::Frame f = test::randomFrame(67, 41, 77);
  for (int c = 0; c < 3; ++c) {
    f.rgba[static_cast<size_t>(4 * (1 * 67 + 1) + c)] = 0;    // inside the valid region of every feature
    f.rgba[static_cast<size_t>(4 * (20 * 67 + 30) + c)] = 255;
  }
  const cv::Mat img = toFloatRgba(f);
  for (auto scaling : {vision::AimScaling::Global, vision::AimScaling::PerFeature}) {
    vision::AimSettings s;
    s.scale = 1.0f;
    s.scaling = scaling;
    s.blur = true;
    s.blurSigmaPx = 2.0f;
    const auto g = runGpu(basis, img, s);
    const auto r = vision::ref::runAim(basis, img, s);
    REQUIRE(g.histograms.size() == r.histograms.size());
    size_t mismatches = 0;
    for (size_t i = 0; i < g.histograms.size(); ++i) mismatches += g.histograms[i] != r.histograms[i];
    CHECK(mismatches == 0);
    CHECK(diff(g.info, r.info).maxAbs < 1e-4);
    CHECK(diff(g.smoothed, r.smoothed).maxAbs < 1e-4);
    CHECK(diff(g.map, r.map).maxAbs < 1e-4);  // blur taps: GPU exp vs std::exp, ~1e-7 relative, over the map range
    CHECK(diff(g.saliency, r.working).maxAbs < 1e-4);
  }
}

TEST_CASE("AIM: kernels match the reference on random images of several sizes and scales") {
  ValidationGuard guard;
  struct Case { int w, h; float scale; int K, p; vision::AimScaling scaling; bool blur; };
  const Case cases[] = {
      {64, 48, 1.0f, 5, 5, vision::AimScaling::Global, false},
      {77, 39, 1.0f, 9, 3, vision::AimScaling::PerFeature, true},
      {131, 67, 0.5f, 12, 7, vision::AimScaling::Global, true},
      {160, 40, 0.25f, 3, 5, vision::AimScaling::PerFeature, true},
      {101, 53, 0.37f, 17, 9, vision::AimScaling::Global, true},
  };
  for (const auto& c : cases) {
    CAPTURE(c.w);
    CAPTURE(c.h);
    CAPTURE(c.scale);
    CAPTURE(c.K);
    CAPTURE(c.p);
    // Smooth random content (a blurred random frame) so features are not pure noise.
    cv::Mat img = toFloatRgba(test::randomFrame(c.w, c.h, static_cast<uint64_t>(c.w * 1000 + c.h)));
    cv::GaussianBlur(img, img, cv::Size(5, 5), 1.2);
    const auto basis = vision::randomAimBasis(c.K, c.p, static_cast<uint64_t>(c.K));
    vision::AimSettings s;
    s.scale = c.scale;
    s.scaling = c.scaling;
    s.blur = c.blur;
    s.blurSigmaPx = 4.0f;
    const auto g = runGpu(basis, img, s);
    const auto r = vision::ref::runAim(basis, img, s);
    const auto& geo = r.geometry;
    const size_t N = static_cast<size_t>(geo.validCount());

    // Area downscale: same taps, float sums in the same order.
    cv::Mat planes;
    cv::vconcat(std::vector<cv::Mat>{r.planes[0], r.planes[1], r.planes[2]}, planes);
    CHECK(diff(g.planes, planes).maxAbs < 1e-5);
    // Projection: sums of 3p^2 products in another order; relative to the feature's range.
    double featErr = 0;
    for (int n = 0; n < c.K; ++n) {
      const std::vector<float> one(g.features.begin() + static_cast<ptrdiff_t>(static_cast<size_t>(n) * N),
                                   g.features.begin() + static_cast<ptrdiff_t>(static_cast<size_t>(n + 1) * N));
      const double range = std::max(1e-6, static_cast<double>(r.maxValue[static_cast<size_t>(n)] - r.minValue[static_cast<size_t>(n)]));
      featErr = std::max(featErr, diff(one, r.features[static_cast<size_t>(n)].clone()).maxAbs / range);
    }
    CHECK(featErr < 5e-5);  // 3p^2-term float sums in another order: ~1e-6 typical, 1e-5 seen
    // Histograms: a value within ~1e-5 of a bin boundary may land in the neighbour bin. Count the
    // moved values: each flip changes two bins by one, so half the L1 distance is the flip count.
    size_t l1 = 0, total = 0;
    for (size_t i = 0; i < g.histograms.size(); ++i) {
      l1 += static_cast<size_t>(std::abs(static_cast<long>(g.histograms[i]) - static_cast<long>(r.histograms[i])));
      total += g.histograms[i];
    }
    CHECK(total == N * static_cast<size_t>(c.K));
    CHECK(l1 / 2 <= std::max<size_t>(2, total / 1000));
    // Information: a flip changes the count, hence -ln p, of two bins, and so the information of
    // every pixel with a value in one of them. Pixels none of whose K bins changed count must
    // agree to float rounding; the others are bounded by the map checks below.
    const Diff dInfo = diff(g.info, r.info, 1e-3);
    size_t unaffectedOver = 0, affected = 0;
    for (size_t i = 0; i < N; ++i) {
      bool hit = false;
      for (size_t n = 0; n < static_cast<size_t>(c.K); ++n) {
        const size_t bin = n * 256 + r.bins[n * N + i];
        hit = hit || g.histograms[bin] != r.histograms[bin];
      }
      affected += hit;
      if (!hit && std::abs(g.info[i] - r.info.ptr<float>(0)[i]) > 1e-3f) ++unaffectedOver;
    }
    CHECK(unaffectedOver == 0);
    const Diff dMap = diff(g.saliency, r.working, 1e-3);
    MESSAGE("flips " << l1 / 2 << " of " << total << " (pixels affected " << affected << "), info mean " << dInfo.meanAbs << " max " << dInfo.maxAbs
                     << ", saliency mean " << dMap.meanAbs << " max " << dMap.maxAbs << " over1e-3 " << dMap.over);
    CHECK(dMap.meanAbs < 2e-3);
    CHECK(dMap.maxAbs < 0.1);
    CHECK(*std::max_element(g.saliency.begin(), g.saliency.end()) <= 1.0f + 1e-6f);
    CHECK(*std::min_element(g.saliency.begin(), g.saliency.end()) >= 0.0f);
  }
}

TEST_CASE("AIM: the planes the foveation's 4x4 blocks write are those aim_downscale makes, bit for bit") {
  ValidationGuard guard;
  auto& ctx = gpuContext();
  vision::EarlyVisionSettings ev;
  ev.width = 512;
  ev.height = 128;
  ev.levels = 6;
  ev.radiusPx = 37.5f;
  vision::AimSettings s;  // scale 0.25: a 128 x 32 AIM image
  const auto basis = vision::randomAimBasis(6, 9, 3);
  const auto frame = test::randomFrame(480, 160, 11);
  // The same frame three times: AIM's own downscale of the fovea, then the planes from the blend,
  // with and without the foveated image written.
  std::vector<float> planes[3], saliency[3];
  for (int mode = 0; mode < 3; ++mode) {
    const bool fused = mode > 0;
    auto early = vision::EarlyVision::create(ctx, ev);
    REQUIRE(early.ok());
    auto aim = vision::AimStage::create(ctx, basis, ev.width, ev.height, s);
    REQUIRE(aim.ok());
    REQUIRE(aim->quarterPlanes() != nullptr);
    REQUIRE(early->blockBlend(ev));
    auto batch = gpu::ComputeBatch::create(ctx);
    REQUIRE(batch.ok());
    REQUIRE(batch->begin().ok());
    REQUIRE(early->record(*batch, frame, {170, 60}, ev, fused ? aim->quarterPlanes() : nullptr, aim->planePitch(), mode != 2).ok());
    REQUIRE(aim->record(*batch, early->foveaBuffer(), s, fused).ok());
    REQUIRE(batch->submitAndWait().ok());
    REQUIRE(aim->readPlanes(planes[mode]).ok());
    REQUIRE(aim->readSaliency(saliency[mode]).ok());
  }
  CHECK(planes[0].size() == 3u * 128u * 32u);
  for (int mode = 1; mode < 3; ++mode) {
    CAPTURE(mode);
    CHECK(planes[mode] == planes[0]);
    CHECK(saliency[mode] == saliency[0]);
  }
  // Another AIM scale has no quarter planes; the blend refuses planes it cannot write.
  vision::AimSettings half;
  half.scale = 0.5f;
  auto aimHalf = vision::AimStage::create(ctx, basis, ev.width, ev.height, half);
  REQUIRE(aimHalf.ok());
  CHECK(aimHalf->quarterPlanes() == nullptr);
  auto early = vision::EarlyVision::create(ctx, ev);
  REQUIRE(early.ok());
  auto aim = vision::AimStage::create(ctx, basis, ev.width, ev.height, s);
  REQUIRE(aim.ok());
  auto batch = gpu::ComputeBatch::create(ctx);
  REQUIRE(batch.ok());
  REQUIRE(batch->begin().ok());
  auto small = ev;
  small.radiusPx = 3.0f;  // per-pixel blend: no 4x4 blocks
  CHECK_FALSE(early->record(*batch, frame, {170, 60}, small, aim->quarterPlanes(), aim->planePitch()).ok());
  CHECK_FALSE(aimHalf->record(*batch, early->foveaBuffer(), half, true).ok());
  REQUIRE(batch->submitAndWait().ok());
}

TEST_CASE("AIM: a patch larger than the AIM image is a clear error") {
  ValidationGuard guard;
  const auto basis = vision::randomAimBasis(3, 21, 1);
  vision::AimSettings s;
  s.scale = 0.25f;
  auto st = vision::AimStage::create(gpuContext(), basis, 64, 64, s);
  REQUIRE_FALSE(st.ok());
  CHECK(st.error().message.find("smaller than the 21 px patch") != std::string::npos);
}

}  // TEST_SUITE
