// CPU-only tests of the AIM pieces: FastICA recovers known sources, the basis file format rejects
// missing/truncated/corrupt/mismatched files with one clear error, basis learning on synthetic
// frames, and known answers of the CPU reference (an odd patch on a uniform background is the
// saliency maximum; area taps and the bin rule).
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <opencv2/imgproc.hpp>

#include "core/Rng.h"
#include "vision/AimBasis.h"
#include "vision/AimLearn.h"
#include "vision/ref/AimCorrelate.h"
#include "vision/ref/AimRef.h"

using namespace saccade;

namespace {

std::filesystem::path tempDir() {
  auto d = std::filesystem::temp_directory_path() / ("saccade_aim_cpu_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

void writeBytes(const std::filesystem::path& p, const std::vector<uint8_t>& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

double correlation(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::ArrayXd x = a.array() - a.mean(), y = b.array() - b.mean();
  return (x * y).sum() / std::sqrt((x * x).sum() * (y * y).sum());
}

// A uniform background with an odd square in another colour (CV_32FC4).
cv::Mat blobImage(int w, int h, cv::Rect square) {
  cv::Mat m(h, w, CV_32FC4, cv::Scalar(0.5f, 0.5f, 0.5f, 1.0f));
  m(square).setTo(cv::Scalar(0.9f, 0.1f, 0.2f, 1.0f));
  return m;
}

}  // namespace

TEST_SUITE("vision") {

TEST_CASE("FastICA recovers four non-Gaussian sources from a random mixture") {
  const int S = 20000, n = 4;
  core::Rng rng(42);
  Eigen::MatrixXd src(n, S);
  for (int s = 0; s < S; ++s) {
    const double u = rng.uniform() - 0.5;
    src(0, s) = rng.uniform(-1.7320508, 1.7320508);                                     // uniform
    src(1, s) = (u < 0 ? 1.0 : -1.0) * std::log(1.0 - 2.0 * std::abs(u) + 1e-12);        // Laplace
    src(2, s) = std::sin(0.013 * s);                                                      // sine
    src(3, s) = rng.chance(0.5) ? 1.0 + 0.1 * rng.normal() : -1.0 + 0.1 * rng.normal();  // bimodal
  }
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n * n; ++i) A.data()[i] = rng.normal();
  const Eigen::MatrixXf X = (A * src).cast<float>();
  vision::FastIcaOptions o;
  o.seed = 7;
  auto r = vision::fastIca(X, 1.0, n, o);
  REQUIRE(r.ok());
  CHECK(r->components == n);
  CHECK(r->converged);
  MESSAGE("FastICA: " << r->iterations << " iterations, delta " << r->delta);
  const Eigen::MatrixXd Y = r->unmixing * (X.cast<double>().colwise() - r->mean);
  std::vector<int> match(n, -1);
  for (int i = 0; i < n; ++i) {
    double best = 0;
    for (int j = 0; j < n; ++j) {
      const double c = std::abs(correlation(src.row(i).transpose(), Y.row(j).transpose()));
      if (c > best) { best = c; match[static_cast<size_t>(i)] = j; }
    }
    MESSAGE("source " << i << " -> component " << match[static_cast<size_t>(i)] << ", |corr| " << best);
    CHECK(best > 0.95);
  }
  std::sort(match.begin(), match.end());
  CHECK(std::unique(match.begin(), match.end()) == match.end());  // a permutation
  // Whitened rows are orthonormal: W W^T = I.
  CHECK((r->rotation * r->rotation.transpose() - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff() < 1e-6);
}

TEST_CASE("PCA keeps the fewest components that explain the variance fraction") {
  core::Rng rng(3);
  Eigen::MatrixXf X(5, 4000);
  const double sd[5] = {10, 5, 1, 0.1, 0.01};
  for (int s = 0; s < X.cols(); ++s)
    for (int i = 0; i < 5; ++i) X(i, s) = static_cast<float>(rng.uniform(-1, 1) * sd[i]);
  auto r = vision::fastIca(X, 0.95, 5, {});
  REQUIRE(r.ok());
  CHECK(r->components == 2);  // 100 + 25 of 126.01 = 99.2% > 95% > 100/126 = 79%
  CHECK(r->varianceKept > 0.95);
  auto few = vision::fastIca(Eigen::MatrixXf::Ones(3, 2), 0.95, 3, {});
  CHECK_FALSE(few.ok());
}

TEST_CASE("AIM basis files round-trip and reject missing, truncated, corrupt or mismatched files") {
  const auto dir = tempDir();
  const auto basis = vision::randomAimBasis(6, 5, 11);
  const auto path = (dir / "basis.bin").string();
  REQUIRE(vision::saveAimBasis(path, basis).ok());
  auto back = vision::loadAimBasis(path);
  REQUIRE(back.ok());
  CHECK(back->features == 6);
  CHECK(back->patch == 5);
  CHECK(back->rows == basis.rows);

  auto expectError = [&](const std::vector<uint8_t>& bytes, const std::string& what) {
    const auto p = (dir / "bad.bin").string();
    writeBytes(p, bytes);
    auto r = vision::loadAimBasis(p);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().code == core::ErrorCode::BadInput);
    CHECK(r.error().message.find(what) != std::string::npos);
    CHECK(r.error().message.find(p) == 0);  // names the file first
    CHECK(r.error().message.find('\n') == std::string::npos);
    MESSAGE(r.error().message);
  };
  const auto good = vision::serializeAimBasis(basis);
  auto missing = vision::loadAimBasis((dir / "nope.bin").string());
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message.find("cannot open AIM basis file") != std::string::npos);
  expectError({good.begin(), good.begin() + 10}, "truncated");
  expectError({good.begin(), good.end() - 4}, "truncated");
  auto trailing = good;
  trailing.push_back(0);
  expectError(trailing, "trailing bytes");
  auto corrupt = good;
  corrupt[40] ^= 0x10;
  expectError(corrupt, "checksum mismatch");
  auto magic = good;
  magic[0] = 'X';
  expectError(magic, "bad magic");
  auto version = good;
  version[8] = 9;
  expectError(version, "version 9");
  auto even = good;
  even[16] = 4;  // p = 4: even
  expectError(even, "not supported");
  expectError(std::vector<uint8_t>(100, 0), "bad magic");
}

TEST_CASE("the projection correlation matches a naive loop on both kernels") {
  // Widths below, at and above the AVX2 block of 16 and the AVX-512 block of 32 (the shifted last
  // block), K not a multiple of 6.
  for (const int w : {12, 24, 37, 60, 75}) {
    CAPTURE(w);
    const int K = 7, kPad = 12, p = 5, h = 9, vw = w - p + 1, vh = h - p + 1, taps = 3 * p * p;
    core::Rng rng(static_cast<uint64_t>(12 + w));
    std::vector<float> weights(static_cast<size_t>(taps * kPad), 0.0f), planes(static_cast<size_t>(3 * w * h));
    for (int t = 0; t < taps; ++t)
      for (int n = 0; n < K; ++n) weights[static_cast<size_t>(t * kPad + n)] = static_cast<float>(rng.normal());
    for (auto& v : planes) v = static_cast<float>(rng.uniform());
    vision::ref::AimCorrelation a;
    a.weights = weights.data();
    a.kPad = kPad;
    a.p = p;
    for (int c = 0; c < 3; ++c) a.planes[c] = planes.data() + c * w * h;
    a.w = w;
    a.vw = vw;
    std::vector<std::vector<float>> fast(K, std::vector<float>(static_cast<size_t>(vw * vh), -1.0f)), slow = fast;
    std::vector<float*> fo, so;
    for (int n = 0; n < K; ++n) fo.push_back(fast[static_cast<size_t>(n)].data()), so.push_back(slow[static_cast<size_t>(n)].data());
    vision::ref::aimCorrelate(a, K, 0, vh, fo.data());
    vision::ref::aimCorrelatePortable(a, K, 0, vh, so.data());
    MESSAGE("dispatched kernel: " << std::string(vision::ref::aimCorrelateKernel()));
    for (int n = 0; n < K; ++n)
      for (int y = 0; y < vh; ++y)
        for (int x = 0; x < vw; ++x) {
          double want = 0;
          for (int c = 0; c < 3; ++c)
            for (int dx = 0; dx < p; ++dx)
              for (int dy = 0; dy < p; ++dy)
                want += static_cast<double>(weights[static_cast<size_t>((dy + p * dx + p * p * c) * kPad + n)]) *
                        planes[static_cast<size_t>(c * w * h + (y + dy) * w + x + dx)];
          const size_t i = static_cast<size_t>(y * vw + x);
          CHECK(fast[static_cast<size_t>(n)][i] == doctest::Approx(want).epsilon(1e-4).scale(10));
          CHECK(slow[static_cast<size_t>(n)][i] == doctest::Approx(want).epsilon(1e-4).scale(10));
        }
  }
}

TEST_CASE("area taps partition each source pixel and the bin rule rounds half up") {
  for (auto [src, dst] : {std::pair{1024, 256}, {1024, 768}, {256, 64}, {77, 29}, {10, 10}}) {
    const auto taps = vision::ref::areaTaps(src, dst);
    std::vector<double> cover(static_cast<size_t>(src), 0.0);
    for (const auto& t : taps) {
      double sum = 0;
      for (const auto& a : t) { sum += a.weight; cover[static_cast<size_t>(a.index)] += a.weight; }
      CHECK(sum == doctest::Approx(1.0).epsilon(1e-5));
    }
    const double ratio = static_cast<double>(dst) / src;
    for (double c : cover) CHECK(c == doctest::Approx(ratio).epsilon(1e-4));
  }
  CHECK(vision::ref::aimBin(0.0f) == 0);
  CHECK(vision::ref::aimBin(1.0f) == 255);
  CHECK(vision::ref::aimBin(0.5f / 255.0f - 1e-4f) == 0);
  CHECK(vision::ref::aimBin(0.5f / 255.0f + 1e-4f) == 1);
  CHECK(vision::ref::aimBin(7.0f / 255.0f) == 7);
  CHECK(vision::aimBlurRadius(2.0f) == 4);
}

TEST_CASE("CPU reference: an odd square on a uniform background is the saliency maximum") {
  const auto basis = vision::randomAimBasis(6, 5, 5);
  const cv::Rect square(61, 23, 5, 5);
  const cv::Mat img = blobImage(97, 51, square);
  for (auto scaling : {vision::AimScaling::Global, vision::AimScaling::PerFeature})
    for (bool blur : {false, true}) {
      vision::AimSettings s;
      s.scale = 1.0f;
      s.scaling = scaling;
      s.blur = blur;
      s.blurSigmaPx = 1.5f;
      const auto r = vision::ref::runAim(basis, img, s);
      cv::Point at;
      double lo = 0, hi = 0;
      cv::minMaxLoc(r.working, &lo, &hi, nullptr, &at);
      CHECK(hi == doctest::Approx(1.0));
      CHECK(lo == doctest::Approx(0.0));
      const int slack = basis.patch / 2 + 1;
      CHECK(at.x >= square.x - slack);
      CHECK(at.x < square.x + square.width + slack);
      CHECK(at.y >= square.y - slack);
      CHECK(at.y < square.y + square.height + slack);
      // Far from the square the map is at its minimum.
      CHECK(r.working.at<float>(5, 5) == doctest::Approx(0.0).epsilon(1e-3));
      uint32_t total = 0;
      for (auto c : r.histograms) total += c;
      CHECK(total == static_cast<uint32_t>(basis.features * r.geometry.validCount()));
    }
}

TEST_CASE("CPU reference: downscaled AIM keeps the geometry and the answer") {
  const auto basis = vision::randomAimBasis(4, 3, 9);
  const cv::Rect square(120, 40, 8, 8);
  const cv::Mat img = blobImage(200, 100, square);
  vision::AimSettings s;
  s.scale = 0.5f;
  s.blur = false;
  const auto r = vision::ref::runAim(basis, img, s);
  CHECK(r.geometry.w == 100);
  CHECK(r.geometry.h == 50);
  CHECK(r.geometry.vw == 98);
  CHECK(r.map.cols == 100);
  CHECK(r.working.cols == 200);
  CHECK(r.working.rows == 100);
  cv::Point at;
  cv::minMaxLoc(r.working, nullptr, nullptr, nullptr, &at);
  CHECK(std::abs(at.x - 124) <= 6);
  CHECK(std::abs(at.y - 44) <= 6);
}

TEST_CASE("learning a basis from synthetic frames gives a valid basis") {
  std::vector<vision::AimPlanes> frames;
  core::Rng rng(5);
  for (int f = 0; f < 4; ++f) {
    core::Frame fr;
    fr.width = 96;
    fr.height = 64;
    fr.rgba.assign(96 * 64 * 4, 128);
    for (int k = 0; k < 12; ++k) {
      const int x0 = static_cast<int>(rng.uniformInt(0, 80)), y0 = static_cast<int>(rng.uniformInt(0, 50));
      const auto r = static_cast<uint8_t>(rng.uniformInt(0, 255)), g = static_cast<uint8_t>(rng.uniformInt(0, 255));
      for (int y = y0; y < y0 + 10; ++y)
        for (int x = x0; x < x0 + 12; ++x) {
          uint8_t* px = &fr.rgba[static_cast<size_t>(y * 96 + x) * 4];
          px[0] = r;
          px[1] = g;
        }
    }
    frames.push_back(vision::aimPlanesFromFrame(fr, 96, 64, 0.5f));
  }
  CHECK(frames[0][0].cols == 48);
  vision::AimLearnOptions o;
  o.patch = 5;
  o.patches = 6000;
  o.scale = 0.5f;
  vision::FastIcaResult report;
  auto b = vision::learnAimBasis(frames, o, &report);
  REQUIRE(b.ok());
  CHECK(b->features == report.components);
  CHECK(b->features >= 2);
  CHECK(b->validate().ok());
  CHECK(report.varianceKept >= 0.95);
  MESSAGE("learned " << b->features << " components, " << report.iterations << " iterations, converged "
                     << report.converged);
}

}  // TEST_SUITE
