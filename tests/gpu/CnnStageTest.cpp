// Tests of the CNN kernels (cnn_patches, cnn_forward) against the CPU reference (ref/CnnRef.h) on
// random weights, random gray images and sample points, image borders included; validation on.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <utility>

#include "core/Rng.h"
#include "gpu/ComputeBatch.h"
#include "vision/CnnStage.h"
#include "vision/CnnTrainer.h"
#include "vision/ref/CnnRef.h"
#include "GpuTestContext.h"

using namespace saccade;
using namespace saccade::vision;
using saccade::test::gpuContext;
using saccade::test::ValidationGuard;

namespace {

CnnWeights randomWeights(uint64_t seed, CnnLayout L) {
  core::Rng rng(seed);
  CnnWeights w = CnnWeights::randomInit(rng, L);
  for (auto [at, n] : {std::pair{L.b1(), L.maps1}, {L.b2(), L.maps2}, {L.bf(), kCnnClasses}})
    for (int i = 0; i < n; ++i) w.params[static_cast<size_t>(at + i)] = static_cast<float>(rng.uniform(-1, 1));
  return w;
}

struct Case {
  int W, H;
  size_t samples;
  uint32_t workgroup;
  CnnMode mode;
  CnnLayout layout;  // the map counts (the kernels are specialized for them)
};

void checkAgainstReference(const Case& c, uint64_t seed) {
  ValidationGuard guard;
  const CnnWeights w = randomWeights(seed, c.layout);
  core::Rng rng(seed + 1);
  std::vector<float> gray(static_cast<size_t>(c.W) * static_cast<size_t>(c.H));
  for (auto& v : gray) v = static_cast<float>(rng.uniform());
  std::vector<CnnSample> samples;
  // Corners and edges first, one point outside the image (clamped), then random points.
  samples.push_back({0, 0});
  samples.push_back({static_cast<uint32_t>(c.W - 1), static_cast<uint32_t>(c.H - 1)});
  samples.push_back({static_cast<uint32_t>(c.W - 1), 0});
  samples.push_back({3, static_cast<uint32_t>(c.H - 2)});
  samples.push_back({static_cast<uint32_t>(c.W + 40), 5});
  while (samples.size() < c.samples)
    samples.push_back({static_cast<uint32_t>(rng.uniformInt(0, c.W - 1)), static_cast<uint32_t>(rng.uniformInt(0, c.H - 1))});

  auto grayBuf = gpu::Buffer::create(gpuContext(), gray.size() * 4, gpu::MemoryKind::Device);
  REQUIRE(grayBuf.ok());
  REQUIRE(gpu::uploadSpan(gpuContext(), *grayBuf, std::span<const float>(gray)).ok());
  auto stage = CnnStage::create(gpuContext(), w, static_cast<uint32_t>(c.samples), c.mode, c.workgroup);
  REQUIRE(stage.ok());
  auto batch = gpu::ComputeBatch::create(gpuContext());
  REQUIRE(batch.ok());
  REQUIRE(batch->begin().ok());
  REQUIRE(stage->record(*batch, *grayBuf, c.W, c.H, samples).ok());
  REQUIRE(batch->submitAndWait().ok());
  REQUIRE(stage->count() == samples.size());

  std::vector<float> patches;
  REQUIRE(stage->readPatches(*grayBuf, c.W, c.H, samples, patches).ok());
  float patchErr = 0, scoreErr = 0;
  size_t classMismatch = 0;
  float p[kCnnPatchPixels];
  for (size_t i = 0; i < samples.size(); ++i) {
    ref::extractPatch(gray.data(), c.W, c.H, samples[i], p);
    for (int k = 0; k < kCnnPatchPixels; ++k)
      patchErr = std::max(patchErr, std::abs(p[k] - patches[i * kCnnPatchPixels + static_cast<size_t>(k)]));
    const auto o = ref::cnnForward(w, p);
    for (size_t j = 0; j < 4; ++j) scoreErr = std::max(scoreErr, std::abs(o[j] - stage->scores()[i * 4 + j]));
    // Classes agree unless two scores are within rounding of each other.
    const uint32_t cls = ref::argmaxClass(o.data());
    if (cls != stage->classes()[i] && std::abs(o[cls] - o[stage->classes()[i]]) > 1e-5f) ++classMismatch;
  }
  MESSAGE(std::string(c.mode == CnnMode::Dense ? "dense " : "per-patch ") << c.layout.maps1 << "/" << c.layout.maps2 << " maps, " << c.W << "x" << c.H << ", " << c.samples << " samples, local " << c.workgroup << ": patch err " << patchErr
              << ", score err " << scoreErr << ", GPU " << batch->totalMs() << " ms");
  CHECK(patchErr == 0.0f);
  CHECK(scoreErr <= 1e-5f);
  CHECK(classMismatch == 0);

  // The same samples from a buffer (no host copy: dense mode computes every block) give the same
  // bits as the listed blocks.
  const std::vector<float> listed(stage->scores().begin(), stage->scores().end());
  REQUIRE(batch->begin().ok());
  REQUIRE(stage->record(*batch, *grayBuf, c.W, c.H, stage->samplesBuffer(), static_cast<uint32_t>(samples.size())).ok());
  REQUIRE(batch->submitAndWait().ok());
  REQUIRE(stage->scores().size() == listed.size());
  CHECK(std::memcmp(stage->scores().data(), listed.data(), listed.size() * sizeof(float)) == 0);
}

std::string setWeightsError(CnnStage& stage, const CnnWeights& w) {
  auto st = stage.setWeights(w);
  return st.ok() ? std::string() : st.error().message;
}

}  // namespace

TEST_SUITE("gpu") {

TEST_CASE("cnn kernels match the CPU forward pass within 1e-5 (random weights, borders included)") {
  // The thesis net (5/4 maps) and a wider one (10/8): the map counts are specialization constants.
  for (CnnLayout L : {CnnLayout{}, CnnLayout{10, 8}})
    for (CnnMode mode : {CnnMode::Dense, CnnMode::PerPatch}) {
      CAPTURE(L.maps1);
      checkAgainstReference({97, 41, 64, 64, mode, L}, 21);
      checkAgainstReference({1024, 256, 300, 64, mode, L}, 22);
      checkAgainstReference({1024, 256, 12, 64, mode, L}, 25);  // sparse: dense mode computes a few blocks only
      checkAgainstReference({35, 31, 20, 32, mode, L}, 23);   // workgroup size is a specialization constant
      checkAgainstReference({20, 12, 9, 128, mode, L}, 24);   // image smaller than a patch
    }
}

TEST_CASE("cnn stage: a second pass over the same image reuses the computed blocks and gives the same bits") {
  ValidationGuard guard;
  const int W = 160, H = 96;
  const CnnWeights w = randomWeights(11, CnnLayout{10, 8});
  core::Rng rng(12);
  auto image = [&] {
    std::vector<float> g(static_cast<size_t>(W) * H);
    for (auto& v : g) v = static_cast<float>(rng.uniform());
    return g;
  };
  auto points = [&](size_t n) {
    std::vector<CnnSample> s;
    while (s.size() < n) s.push_back({static_cast<uint32_t>(rng.uniformInt(0, W - 1)), static_cast<uint32_t>(rng.uniformInt(0, H - 1))});
    return s;
  };
  const std::vector<float> first = image(), second = image();
  const std::vector<CnnSample> a = points(40);
  std::vector<CnnSample> b = points(30);
  for (size_t i = 0; i < 20; ++i) b.push_back({a[i].x + 3, a[i].y + 1});  // beside the first pass's
  auto grayBuf = gpu::Buffer::create(gpuContext(), first.size() * 4, gpu::MemoryKind::Device);
  REQUIRE(grayBuf.ok());
  auto batch = gpu::ComputeBatch::create(gpuContext());
  REQUIRE(batch.ok());
  auto run = [&](CnnStage& stage, const std::vector<CnnSample>& samples, CnnImage im) {
    REQUIRE(batch->begin().ok());
    REQUIRE(stage.record(*batch, *grayBuf, W, H, samples, im).ok());
    REQUIRE(batch->submitAndWait().ok());
    return std::vector<float>(stage.scores().begin(), stage.scores().end());
  };
  auto fresh = [&](const std::vector<CnnSample>& samples) {
    auto stage = CnnStage::create(gpuContext(), w, 64);
    REQUIRE(stage.ok());
    return run(*stage, samples, CnnImage::New);
  };
  auto stage = CnnStage::create(gpuContext(), w, 64);
  REQUIRE(stage.ok());
  REQUIRE(gpu::uploadSpan(gpuContext(), *grayBuf, std::span<const float>(first)).ok());
  run(*stage, a, CnnImage::New);
  CHECK(run(*stage, b, CnnImage::Same) == fresh(b));
  // A new image recomputes every block its samples read, whatever the earlier passes computed.
  REQUIRE(gpu::uploadSpan(gpuContext(), *grayBuf, std::span<const float>(second)).ok());
  CHECK(run(*stage, b, CnnImage::New) == fresh(b));
  CHECK(run(*stage, a, CnnImage::Same) == fresh(a));
}

TEST_CASE("cnn stage: zero samples, too many samples, bad arguments") {
  ValidationGuard guard;
  core::Rng rng(5);
  const CnnWeights w = CnnWeights::randomInit(rng);
  auto stage = CnnStage::create(gpuContext(), w, 4);
  REQUIRE(stage.ok());
  auto grayBuf = gpu::Buffer::create(gpuContext(), 64 * 64 * 4, gpu::MemoryKind::Device);
  REQUIRE(grayBuf.ok());
  auto batch = gpu::ComputeBatch::create(gpuContext());
  REQUIRE(batch.ok());
  REQUIRE(batch->begin().ok());
  REQUIRE(stage->record(*batch, *grayBuf, 64, 64, std::span<const CnnSample>()).ok());
  std::vector<CnnSample> five(5);
  CHECK_FALSE(stage->record(*batch, *grayBuf, 64, 64, five).ok());
  CHECK_FALSE(stage->record(*batch, *grayBuf, 128, 64, std::span<const CnnSample>(five).first(2)).ok());
  REQUIRE(batch->submitAndWait().ok());
  CHECK(stage->count() == 0);
  CHECK(stage->scores().empty());
  CHECK_FALSE(CnnStage::create(gpuContext(), w, 0).ok());
  // Weights of other map counts than the stage was specialized for are refused.
  const auto wide = setWeightsError(*stage, randomWeights(6, CnnLayout{10, 8}));
  CHECK(wide.find("map counts") != std::string::npos);
}

// Real weights on real patches: the held-out check patches laid side by side in one gray strip,
// sampled at their centres, give the CPU reference's classes on the GPU (both modes).
TEST_CASE("cnn stage with the shipped rooftop weights agrees with the CPU on held-out patches") {
  const std::string weightsPath = std::string(SACCADE_SOURCE_DIR) + "/assets/rooftop/cnn.bin";
  const std::string checkPath = std::string(SACCADE_SOURCE_DIR) + "/tests/data/rooftop_cnn_check.bin";
  if (!std::ifstream(weightsPath) || !std::ifstream(checkPath)) {
    MESSAGE("no shipped weights or check patches; skipped");
    return;
  }
  ValidationGuard guard;
  auto w = loadCnnWeights(weightsPath);
  REQUIRE(w.ok());
  auto check = loadPatchSet(checkPath);
  REQUIRE(check.ok());
  const int n = static_cast<int>(check->size()), W = kCnnPatch * n, H = kCnnPatch;
  std::vector<float> gray(static_cast<size_t>(W) * H);
  std::vector<CnnSample> samples;
  for (int i = 0; i < n; ++i) {
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < kCnnPatch; ++x)
        gray[static_cast<size_t>(y * W + i * kCnnPatch + x)] = check->patch(static_cast<size_t>(i))[y * kCnnPatch + x];
    samples.push_back({static_cast<uint32_t>(i * kCnnPatch + kCnnPatch / 2), static_cast<uint32_t>(kCnnPatch / 2)});
  }
  auto grayBuf = gpu::Buffer::create(gpuContext(), gray.size() * 4, gpu::MemoryKind::Device);
  REQUIRE(grayBuf.ok());
  REQUIRE(gpu::uploadSpan(gpuContext(), *grayBuf, std::span<const float>(gray)).ok());
  for (CnnMode mode : {CnnMode::Dense, CnnMode::PerPatch}) {
    auto stage = CnnStage::create(gpuContext(), w.value(), static_cast<uint32_t>(n), mode);
    REQUIRE(stage.ok());
    REQUIRE(gpu::submitOnce(gpuContext(), [&](gpu::ComputeBatch& b) {
              REQUIRE(stage->record(b, *grayBuf, W, H, samples).ok());
            }).ok());
    size_t correct = 0;
    float err = 0;
    for (int i = 0; i < n; ++i) {
      const auto o = ref::cnnForward(w.value(), check->patch(static_cast<size_t>(i)));
      for (size_t j = 0; j < 4; ++j) err = std::max(err, std::abs(o[j] - stage->scores()[static_cast<size_t>(i) * 4 + j]));
      CHECK(stage->classes()[static_cast<size_t>(i)] == ref::argmaxClass(o.data()));
      correct += stage->classes()[static_cast<size_t>(i)] == check->labels[static_cast<size_t>(i)] ? 1u : 0u;
    }
    MESSAGE(std::string(mode == CnnMode::Dense ? "dense" : "per-patch") << ": " << correct << "/" << n << " correct, max err " << err);
    CHECK(err <= 1e-5f);
  }
}

}  // TEST_SUITE
