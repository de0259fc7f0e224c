// CPU tests of the CNN stage: weights file (round trip, every corruption gives one clear error),
// the fast dense classifier against the per-patch reference, the backward pass against finite
// differences, and the trainer lowering the loss on a small separable synthetic set.
#include <doctest/doctest.h>

#include <algorithm>

#include <cmath>
#include <cstring>
#include <fstream>
#include <utility>

#include "core/Bytes.h"
#include "core/Rng.h"
#include "vision/CnnTrainer.h"
#include "vision/CnnWeights.h"
#include "vision/ref/CnnRef.h"

using namespace saccade;
using namespace saccade::vision;

namespace {

CnnWeights randomWeights(uint64_t seed, float biasRange = 0.5f, CnnLayout layout = {}) {
  core::Rng rng(seed);
  CnnWeights w = CnnWeights::randomInit(rng, layout);
  // Non-zero biases too, so the test exercises them.
  for (auto [at, n] : {std::pair{layout.b1(), layout.maps1}, {layout.b2(), layout.maps2}, {layout.bf(), kCnnClasses}})
    for (int k = 0; k < n; ++k) w.params[static_cast<size_t>(at + k)] = static_cast<float>(rng.uniform(-biasRange, biasRange));
  return w;
}

// The thesis net and the wider 10/8-map net every shape-generic test runs for.
const CnnLayout kLayouts[] = {CnnLayout{}, CnnLayout{10, 8}};

// The file bytes with the version field set to `version` and the checksum redone.
std::string withVersion(std::string bytes, uint32_t version) {
  std::memcpy(bytes.data() + 4, &version, 4);
  const uint32_t sum = core::fnv1a32(std::string_view(bytes).substr(0, bytes.size() - 4));
  std::memcpy(bytes.data() + bytes.size() - 4, &sum, 4);
  return bytes;
}

cv::Mat randomGray(int w, int h, uint64_t seed) {
  cv::Mat g(h, w, CV_32FC1);
  core::Rng rng(seed);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) g.at<float>(y, x) = static_cast<float>(rng.uniform());
  return g;
}

std::string tempPath(const char* name) { return std::string(SACCADE_BINARY_DIR) + "/tests/" + name; }

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Two classes that a conv net separates easily: horizontal vs vertical stripes with random phase
// and contrast, plus noise.
PatchSet stripes(size_t perClass, uint64_t seed) {
  PatchSet set;
  core::Rng rng(seed);
  float p[kCnnPatchPixels];
  for (size_t i = 0; i < 2 * perClass; ++i) {
    const uint32_t cls = static_cast<uint32_t>(i % 2);
    const double phase = rng.uniform(0, 6.283), contrast = rng.uniform(0.2, 0.5);
    for (int y = 0; y < kCnnPatch; ++y)
      for (int x = 0; x < kCnnPatch; ++x) {
        const double t = (cls == 0 ? y : x) * 0.9 + phase;
        p[y * kCnnPatch + x] = static_cast<float>(0.5 + contrast * std::sin(t) + rng.uniform(-0.1, 0.1));
      }
    set.add(p, cls == 0 ? 0u : 3u);
  }
  return set;
}

}  // namespace

TEST_SUITE("cnn") {

TEST_CASE("weights file round trip keeps every parameter and the map counts") {
  for (const CnnLayout& layout : kLayouts) {
    CAPTURE(layout.maps1);
    const CnnWeights w = randomWeights(3, 0.5f, layout);
    const std::string path = tempPath("cnn_roundtrip.bin");
    REQUIRE(saveCnnWeights(path, w).ok());
    auto r = loadCnnWeights(path);
    REQUIRE(r.ok());
    CHECK(r->layout == layout);
    CHECK(r->params == w.params);
    CHECK(serializeCnnWeights(w).size() == 4 + 4 + 32 + 8 + static_cast<size_t>(layout.count()) * 4 + 4);
  }
  CHECK(serializeCnnWeights(randomWeights(3)).size() == 4 + 4 + 32 + 8 + 858 * 4 + 4);
  CHECK(serializeCnnWeights(randomWeights(3, 0.5f, {10, 8})).size() == 4 + 4 + 32 + 8 + 2352 * 4 + 4);
}

TEST_CASE("version 1 files (the thesis net only) still load") {
  const CnnWeights w = randomWeights(14);
  auto r = parseCnnWeights(withVersion(serializeCnnWeights(w), 1), "v1.bin");
  REQUIRE(r.ok());
  CHECK(r->layout == CnnLayout{});
  CHECK(r->params == w.params);
  // A version 1 file with other map counts never existed: shape mismatch.
  auto wide = parseCnnWeights(withVersion(serializeCnnWeights(randomWeights(14, 0.5f, {10, 8})), 1), "v1.bin");
  REQUIRE_FALSE(wide.ok());
  CHECK(wide.error().message.find("shape mismatch: file (version 1)") != std::string::npos);
}

TEST_CASE("corrupt, truncated and mismatched weights files give one clear error") {
  const std::string good = serializeCnnWeights(randomWeights(4));
  auto err = [](const std::string& bytes) {
    auto r = parseCnnWeights(bytes, "w.bin");
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().code == core::ErrorCode::BadInput);
    CHECK(r.error().message.find('\n') == std::string::npos);
    CHECK(r.error().message.rfind("w.bin: ", 0) == 0);
    return r.error().message;
  };
  CHECK(err("").find("truncated") != std::string::npos);
  CHECK(err(good.substr(0, 100)).find("truncated") != std::string::npos);
  CHECK(err(good + "x").find("trailing") != std::string::npos);
  std::string magic = good;
  magic[0] = 'X';
  CHECK(err(magic).find("magic") != std::string::npos);
  std::string version = good;
  version[4] = 7;
  CHECK(err(version).find("version 7 (expected 1 or 2)") != std::string::npos);
  std::string shape = good;
  shape[8 + 4] = 6;  // conv1 maps 6
  CHECK(err(shape).find("shape mismatch") != std::string::npos);  // 6 maps with 5 maps' parameters
  // Map counts of 0 or beyond kCnnMaxMaps, and a parameter count that does not fit the maps.
  const std::string wide = serializeCnnWeights(randomWeights(4, 0.5f, {10, 8}));
  for (auto [at, value] : {std::pair{8 + 4, 0u}, {8 + 12, 0u}, {8 + 4, 17u}, {8 + 12, 1000000u}, {8 + 28, 858u}}) {
    CAPTURE(at);
    std::string bad = wide;
    std::memcpy(bad.data() + at, &value, 4);
    CHECK(err(bad).find("shape mismatch") != std::string::npos);
  }
  CHECK(err(wide.substr(0, wide.size() - 8)).find("truncated") != std::string::npos);
  std::string flipped = good;
  flipped[500] = static_cast<char>(flipped[500] ^ 0x10);
  CHECK(err(flipped).find("checksum") != std::string::npos);
  auto missing = loadCnnWeights("/nonexistent/cnn.bin");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message == "/nonexistent/cnn.bin: cannot open CNN weights file");
}

TEST_CASE("patch extraction replicates the image edge") {
  cv::Mat g(8, 10, CV_32FC1);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 10; ++x) g.at<float>(y, x) = static_cast<float>(y * 10 + x);
  float p[kCnnPatchPixels];
  ref::extractPatch(g, {2, 3}, p);
  CHECK(p[0] == 0.0f);                              // (-13, -12) -> (0, 0)
  CHECK(p[15 * 30 + 15] == 32.0f);                  // the centre
  CHECK(p[29 * 30 + 29] == 79.0f);                  // (16, 17) -> (9, 7)
  ref::extractPatch(g, {100, 100}, p);              // centre clamped to (9, 7)
  CHECK(p[15 * 30 + 15] == 79.0f);
  CHECK(p[0] == 0.0f);
}

TEST_CASE("dense classifyPoints matches the per-patch forward pass, borders included") {
  for (const CnnLayout& layout : kLayouts) {
  CAPTURE(layout.maps1);
  const CnnWeights w = randomWeights(5, 0.5f, layout);
  const cv::Mat g = randomGray(120, 64, 6);
  core::Rng rng(7);
  std::vector<CnnSample> samples;
  for (int i = 0; i < 300; ++i)
    samples.push_back({static_cast<uint32_t>(rng.uniformInt(0, 119)), static_cast<uint32_t>(rng.uniformInt(0, 63))});
  samples.push_back({0, 0});
  samples.push_back({119, 63});
  samples.push_back({500, 2});  // outside: clamped
  const auto r = ref::classifyPoints(w, g, samples);
  float maxErr = 0;
  size_t classMismatch = 0;
  float p[kCnnPatchPixels];
  for (size_t i = 0; i < samples.size(); ++i) {
    ref::extractPatch(g, samples[i], p);
    const auto o = ref::cnnForward(w, p);
    for (size_t j = 0; j < 4; ++j) maxErr = std::max(maxErr, std::abs(o[j] - r.scores[i * 4 + j]));
    classMismatch += ref::argmaxClass(o.data()) != r.classes[i] ? 1u : 0u;
  }
  MESSAGE(layout.maps1 << "/" << layout.maps2 << " maps: max |dense - per-patch| = " << maxErr);
  CHECK(maxErr < 1e-5f);
  CHECK(classMismatch == 0);
  }
}

TEST_CASE("sparse sample clusters: only the covered runs are computed, scratch reuse leaks nothing") {
  // Clusters far apart split the dense maps into separate row runs; a second call with other
  // samples reuses the per-thread scratch (stale maps from the first call must not be read).
  const cv::Mat g = randomGray(400, 160, 9);
  core::Rng rng(10);
  for (int call = 0; call < 4; ++call) {
    CAPTURE(call);
    const CnnWeights w = randomWeights(8, 0.5f, kLayouts[call % 2]);  // the scratch also changes map counts
    std::vector<CnnSample> samples;
    const int clusters = 2 + call;
    for (int c = 0; c < clusters; ++c) {
      const int cx = static_cast<int>(rng.uniformInt(0, 399)), cy = static_cast<int>(rng.uniformInt(0, 159));
      for (int i = 0; i < 20; ++i)
        samples.push_back({static_cast<uint32_t>(std::clamp(cx + static_cast<int>(rng.uniformInt(-12, 12)), 0, 399)),
                           static_cast<uint32_t>(std::clamp(cy + static_cast<int>(rng.uniformInt(-12, 12)), 0, 159))});
    }
    samples.push_back({static_cast<uint32_t>(call * 150), 0});  // a lone sample on the top border
    const auto r = ref::classifyPoints(w, g, samples);
    float maxErr = 0;
    float p[kCnnPatchPixels];
    for (size_t i = 0; i < samples.size(); ++i) {
      ref::extractPatch(g, samples[i], p);
      const auto o = ref::cnnForward(w, p);
      for (size_t j = 0; j < 4; ++j) maxErr = std::max(maxErr, std::abs(o[j] - r.scores[i * 4 + j]));
    }
    CHECK(maxErr < 1e-5f);
  }
}

TEST_CASE("backward pass matches finite differences, for every loss and both nets") {
  const cv::Mat g = randomGray(30, 30, 9);
  PatchSet one;
  one.add(g.ptr<float>(0), 2);
  for (const CnnLayout& layout : kLayouts)
  for (CnnLoss loss : {CnnLoss::Mse, CnnLoss::Logistic, CnnLoss::Softmax}) {
    const CnnWeights w = randomWeights(8, 0.3f, layout);
    CAPTURE(layout.maps1);
    CAPTURE(std::string(cnnLossName(loss)));
    std::vector<float> grad(static_cast<size_t>(layout.count()), 0.0f);
    const float L = cnnGradient(w, g.ptr<float>(0), 2, grad, loss);
    CHECK(std::abs(L - cnnLoss(w, one, loss)) < 1e-5 * std::max(1.0, std::abs(static_cast<double>(L))));
    int checked = 0;
    double worst = 0;
    for (int i = 0; i < layout.count(); i += 7) {
      CnnWeights a = w, b = w;
      const float h = 1e-2f;
      a.params[static_cast<size_t>(i)] += h;
      b.params[static_cast<size_t>(i)] -= h;
      const double fd = (cnnLoss(a, one, loss) - cnnLoss(b, one, loss)) / (2.0 * h);
      const double an = grad[static_cast<size_t>(i)];
      // The losses are summed in float: below ~1e-3 the central difference is rounding noise
      // (the cross-entropy losses are ~10x larger than the MSE one, so their noise floor is too).
      const double err = std::abs(fd - an) / std::max(1e-3, std::abs(fd) + std::abs(an));
      if (std::abs(fd) > 1e-3) worst = std::max(worst, err), ++checked;
    }
    MESSAGE(layout.maps1 << "/" << layout.maps2 << " " << std::string(cnnLossName(loss)) << ": checked " << checked << " parameters, worst relative error " << worst);
    CHECK(checked > 30);
    CHECK(worst < 0.05);
  }
  // The MSE loss is the DeepLearnToolbox one: 1/2 sum (o - y)^2 of the sigmoid outputs.
  const CnnWeights w = randomWeights(8, 0.3f);
  const auto o = ref::cnnForward(w, g.ptr<float>(0));
  double mse = 0;
  for (uint32_t j = 0; j < 4; ++j) mse += 0.5 * std::pow(o[j] - (j == 2 ? 1.0 : 0.0), 2);
  CHECK(std::abs(cnnLoss(w, one, CnnLoss::Mse) - mse) < 1e-6);
}

TEST_CASE("the trainer lowers the loss on a separable synthetic set, deterministically") {
  const PatchSet train = stripes(100, 10), test = stripes(50, 11);
  core::Rng rng(12);
  const CnnWeights init = CnnWeights::randomInit(rng);
  CnnTrainOptions o;
  o.epochs = 30;
  o.batch = 10;
  o.seed = 13;
  const double before = cnnLoss(init, train);
  std::vector<double> losses;
  auto r = trainCnn(train, init, o, [&](const EpochReport& e) { losses.push_back(e.loss); return true; });
  REQUIRE(r.ok());
  const double after = cnnLoss(r.value(), train);
  MESSAGE("loss " << before << " -> " << after << ", test accuracy " << evaluateCnn(r.value(), test).accuracy());
  CHECK(losses.size() == 30);
  CHECK(after < 0.5 * before);
  CHECK(evaluateCnn(r.value(), test).accuracy() > 0.95);
  auto again = trainCnn(train, init, o);
  REQUIRE(again.ok());
  CHECK(again->params == r->params);
  // Cross-entropy with a decaying learning rate learns the same set.
  o.loss = CnnLoss::Softmax;
  o.alpha = 0.5f;
  o.alphaEnd = 0.05f;
  const double ceBefore = cnnLoss(init, train, CnnLoss::Softmax);
  auto ce = trainCnn(train, init, o);
  REQUIRE(ce.ok());
  const double ceAfter = cnnLoss(ce.value(), train, CnnLoss::Softmax);
  MESSAGE("softmax loss " << ceBefore << " -> " << ceAfter << ", test accuracy " << evaluateCnn(ce.value(), test).accuracy());
  CHECK(ceAfter < 0.5 * ceBefore);
  CHECK(evaluateCnn(ce.value(), test).accuracy() > 0.95);
  // Adam (alpha is its step size, not the SGD rate) learns it too, deterministically; the same
  // small step as plain SGD barely moves the loss.
  o.loss = CnnLoss::Mse;
  o.alpha = 0.01f;
  o.alphaEnd = 0.001f;
  auto sgdSmall = trainCnn(train, init, o);
  REQUIRE(sgdSmall.ok());
  o.adam = true;
  auto adam = trainCnn(train, init, o);
  REQUIRE(adam.ok());
  const double sgdSmallAfter = cnnLoss(sgdSmall.value(), train), adamAfter = cnnLoss(adam.value(), train);
  MESSAGE("adam loss " << before << " -> " << adamAfter << " (sgd at the same alpha " << sgdSmallAfter
                       << "), test accuracy " << evaluateCnn(adam.value(), test).accuracy());
  CHECK(adamAfter < 0.5 * before);
  CHECK(adamAfter < 0.5 * sgdSmallAfter);
  CHECK(evaluateCnn(adam.value(), test).accuracy() > 0.95);
  auto adamAgain = trainCnn(train, init, o);
  REQUIRE(adamAgain.ok());
  CHECK(adamAgain->params == adam->params);
}

TEST_CASE("patch file round trip and corruption") {
  PatchSet set = stripes(3, 14);
  set.origins[1] = {7, 8, 9, 10};
  const std::string path = tempPath("patches_roundtrip.bin");
  REQUIRE(savePatchSet(path, set).ok());
  auto r = loadPatchSet(path);
  REQUIRE(r.ok());
  CHECK(r->pixels == set.pixels);
  CHECK(r->labels == set.labels);
  CHECK(r->origins[1].frame == 8);
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  bytes[100] = static_cast<char>(bytes[100] ^ 1);
  writeBytes(path, bytes);
  auto bad = loadPatchSet(path);
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.find("checksum") != std::string::npos);
}

}  // TEST_SUITE

TEST_SUITE("cnn") {

// The shipped rooftop weights (assets/rooftop/cnn.bin) on held-out patches that train-cnn wrote
// (--check-out, 10 per class from test games): they load and classify these as well as their
// recorded test accuracy says.
TEST_CASE("shipped rooftop weights load and classify held-out patches") {
  const std::string weightsPath = std::string(SACCADE_SOURCE_DIR) + "/assets/rooftop/cnn.bin";
  const std::string checkPath = std::string(SACCADE_SOURCE_DIR) + "/tests/data/rooftop_cnn_check.bin";
  std::ifstream probeW(weightsPath), probeC(checkPath);
  if (!probeW || !probeC) {
    MESSAGE("no shipped weights or check patches; skipped");
    return;
  }
  auto w = loadCnnWeights(weightsPath);
  REQUIRE(w.ok());
  auto check = loadPatchSet(checkPath);
  REQUIRE(check.ok());
  REQUIRE(check->size() == 40);
  const auto ev = evaluateCnn(w.value(), check.value());
  MESSAGE("check patches: " << ev.correct << "/" << ev.total << ", recorded test accuracy " << w->testAccuracy << "\n"
                            << ev.table());
  CHECK(w->testAccuracy > 0.5f);
  CHECK(ev.accuracy() >= static_cast<double>(w->testAccuracy) - 0.15);
  for (uint32_t c = 0; c < kCnnClasses; ++c) CHECK(ev.confusion[c][c] >= 5);  // every class recognised
}

}  // TEST_SUITE

#include "vision/CnnSamples.h"

TEST_SUITE("cnn") {

TEST_CASE("sample points convert to CNN samples and take back class and score") {
  std::vector<core::SamplePoint> pts(2);
  pts[0].x = 3.6f, pts[0].y = -2.0f;
  pts[1].x = 10.2f, pts[1].y = 7.5f;
  const auto s = toCnnSamples(pts);
  CHECK(s[0].x == 4);
  CHECK(s[0].y == 0);
  CHECK(s[1].x == 10);
  CHECK(s[1].y == 8);
  const std::vector<float> scores = {0.1f, 0.2f, 0.9f, 0.3f, 0.7f, 0.1f, 0.1f, 0.2f};
  const std::vector<uint32_t> classes = {2, 0};
  applyCnnResults(pts, scores, classes);
  CHECK(pts[0].cls == core::ObjectClass::Lethal);
  CHECK(pts[0].score == 0.9f);
  CHECK(pts[1].cls == core::ObjectClass::Runner);
  static_assert(static_cast<int>(CnnClass::NonLethal) == static_cast<int>(core::ObjectClass::NonLethal));
}

}  // TEST_SUITE
