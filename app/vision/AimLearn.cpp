// Implementation of AIM basis learning: PCA whitening + symmetric FastICA (AimLearn.h).
#include "vision/AimLearn.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "core/Log.h"
#include "core/Rng.h"
#include "vision/ref/AimRef.h"
#include "vision/ref/EarlyVisionRef.h"

namespace saccade::vision {

namespace {

// (W W^T)^(-1/2) W.
Eigen::MatrixXd symmetricDecorrelation(const Eigen::MatrixXd& w) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(w * w.transpose());
  const Eigen::VectorXd d = es.eigenvalues().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  return es.eigenvectors() * d.asDiagonal() * es.eigenvectors().transpose() * w;
}

}  // namespace

core::Result<FastIcaResult> fastIca(const Eigen::MatrixXf& X, double varianceFraction, int maxComponents,
                                    const FastIcaOptions& o) {
  const Eigen::Index d = X.rows(), S = X.cols();
  if (d < 1 || S < 2 || S < d)
    return core::makeError(core::ErrorCode::BadInput, "FastICA: need at least as many samples as dimensions (" +
                                                          std::to_string(S) + " samples, " + std::to_string(d) + " dims)");
  FastIcaResult r;
  // Centre; covariance as one float product in blocks of samples (accumulated in double).
  r.mean = X.cast<double>().rowwise().mean();
  const Eigen::VectorXf meanF = r.mean.cast<float>();
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(d, d);
  const Eigen::Index block = 16384;
  for (Eigen::Index s0 = 0; s0 < S; s0 += block) {
    const Eigen::Index n = std::min(block, S - s0);
    const Eigen::MatrixXf xc = X.middleCols(s0, n).colwise() - meanF;
    Eigen::MatrixXf c = Eigen::MatrixXf::Zero(d, d);
    c.selfadjointView<Eigen::Lower>().rankUpdate(xc);
    cov += c.selfadjointView<Eigen::Lower>().toDenseMatrix().cast<double>();
  }
  cov /= static_cast<double>(S - 1);

  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(cov);
  const Eigen::VectorXd ev = es.eigenvalues().reverse();  // descending
  const Eigen::MatrixXd E = es.eigenvectors().rowwise().reverse();
  const double total = ev.cwiseMax(0.0).sum();
  if (!(total > 0.0)) return core::makeError(core::ErrorCode::BadInput, "FastICA: the samples have no variance");
  int m = 0;
  double acc = 0.0;
  const int limit = static_cast<int>(std::min<Eigen::Index>(d, maxComponents));
  while (m < limit && ev[m] > 1e-12 * ev[0]) {
    acc += ev[m];
    ++m;
    if (acc >= varianceFraction * total) break;
  }
  r.components = m;
  r.varianceKept = acc / total;
  r.whitening = ev.head(m).cwiseSqrt().cwiseInverse().asDiagonal() * E.leftCols(m).transpose();

  // Whitened data Z = K (X - mean), m x S.
  Eigen::MatrixXd Z(m, S);
  for (Eigen::Index s0 = 0; s0 < S; s0 += block) {
    const Eigen::Index n = std::min(block, S - s0);
    Z.middleCols(s0, n) = r.whitening * (X.middleCols(s0, n).cast<double>().colwise() - r.mean);
  }

  core::Rng rng(o.seed);
  Eigen::MatrixXd W(m, m);
  for (Eigen::Index i = 0; i < W.size(); ++i) W.data()[i] = rng.normal();
  W = symmetricDecorrelation(W);
  const double invS = 1.0 / static_cast<double>(S);
  for (r.iterations = 1; r.iterations <= o.maxIterations; ++r.iterations) {
    Eigen::MatrixXd G = (W * Z).array().tanh().matrix();
    const Eigen::VectorXd gp = (1.0 - G.array().square()).rowwise().mean();
    Eigen::MatrixXd W1 = (G * Z.transpose()) * invS - gp.asDiagonal() * W;
    W1 = symmetricDecorrelation(W1);
    r.delta = ((W1 * W.transpose()).diagonal().cwiseAbs().array() - 1.0).abs().maxCoeff();
    W = W1;
    if (r.delta < o.tolerance) {
      r.converged = true;
      break;
    }
  }
  if (!r.converged) r.iterations = o.maxIterations;
  r.rotation = W;
  r.unmixing = W * r.whitening;
  return r;
}

AimPlanes aimPlanesFromFrame(const core::Frame& frame, int width, int height, float scale) {
  const cv::Mat working = ref::resizeFrame(frame, width, height);
  const AimGeometry g = aimGeometry(width, height, scale, 1);
  const auto tx = ref::areaTaps(width, g.w), ty = ref::areaTaps(height, g.h);
  AimPlanes planes;
  for (auto& pl : planes) pl.create(g.h, g.w, CV_32FC1);
  for (int y = 0; y < g.h; ++y)
    for (int x = 0; x < g.w; ++x) {
      float acc[3] = {0, 0, 0};
      for (const auto& a : ty[static_cast<size_t>(y)])
        for (const auto& b : tx[static_cast<size_t>(x)]) {
          const cv::Vec4f& px = working.at<cv::Vec4f>(a.index, b.index);
          for (int c = 0; c < 3; ++c) acc[c] += a.weight * b.weight * px[c];
        }
      for (int c = 0; c < 3; ++c) planes[static_cast<size_t>(c)].at<float>(y, x) = acc[c];
    }
  return planes;
}

Eigen::MatrixXf sampleAimPatches(const std::vector<AimPlanes>& frames, int p, int count, uint64_t seed) {
  Eigen::MatrixXf X(3 * p * p, count);
  core::Rng rng = core::Rng(seed).fork(0xA1u);
  for (int s = 0; s < count; ++s) {
    const auto& f = frames[static_cast<size_t>(rng.uniformInt(0, static_cast<int64_t>(frames.size()) - 1))];
    const int x0 = static_cast<int>(rng.uniformInt(0, f[0].cols - p));
    const int y0 = static_cast<int>(rng.uniformInt(0, f[0].rows - p));
    float* col = X.col(s).data();
    for (int c = 0; c < 3; ++c)
      for (int dx = 0; dx < p; ++dx)
        for (int dy = 0; dy < p; ++dy)
          col[dy + p * dx + p * p * c] = f[static_cast<size_t>(c)].at<float>(y0 + dy, x0 + dx);
  }
  return X;
}

core::Result<AimBasis> learnAimBasis(const std::vector<AimPlanes>& frames, const AimLearnOptions& o,
                                     FastIcaResult* report) {
  if (frames.empty()) return core::makeError(core::ErrorCode::BadInput, "learn-aim: no frames");
  if (o.patch < 1 || o.patch > kAimMaxPatch || o.patch % 2 == 0)
    return core::makeError(core::ErrorCode::Usage, "learn-aim: --patch must be odd in 1.." + std::to_string(kAimMaxPatch));
  for (const auto& f : frames)
    if (f[0].cols < o.patch || f[0].rows < o.patch)
      return core::makeError(core::ErrorCode::BadInput, "learn-aim: frames at the AIM scale are smaller than the patch");
  const Eigen::MatrixXf X = sampleAimPatches(frames, o.patch, o.patches, o.seed);
  auto ica = fastIca(X, o.variance, std::min(o.maxComponents, kAimMaxFeatures), o.ica);
  if (!ica) return ica.error();
  AimBasis b;
  b.features = ica->components;
  b.patch = o.patch;
  b.channels = 3;
  b.learnedScale = o.scale;
  b.rows.resize(static_cast<size_t>(b.features) * static_cast<size_t>(b.dims()));
  for (int n = 0; n < b.features; ++n)
    for (int i = 0; i < b.dims(); ++i)
      b.rows[static_cast<size_t>(n) * static_cast<size_t>(b.dims()) + static_cast<size_t>(i)] =
          static_cast<float>(ica->unmixing(n, i));
  if (report) *report = std::move(ica.value());
  return b;
}

}  // namespace saccade::vision
