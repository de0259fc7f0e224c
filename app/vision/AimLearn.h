// Learning an AIM basis (algorithms.md 1.5): random p x p x 3 patches from frames at the AIM scale
// (DC kept, centred), PCA whitening keeping a variance fraction, symmetric FastICA with g = tanh,
// B = W * whitening. Used by `saccade learn-aim`; offline, not on the frame path. Eigen, double
// precision except the patch matrix and its covariance product (float).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/Frame.h"
#include "core/Result.h"
#include "vision/AimBasis.h"

namespace saccade::vision {

struct FastIcaOptions {
  int maxIterations = 400;
  double tolerance = 1e-5;  // stop when max_i |1 - |<w_i new, w_i old>|| < tolerance
  uint64_t seed = 1;        // initial W ~ N(0,1), from core::Rng(seed)
};

struct FastIcaResult {
  Eigen::MatrixXd whitening;  // m x d: D^(-1/2) E^T of the top m eigenpairs of the covariance
  Eigen::VectorXd mean;       // d
  Eigen::MatrixXd rotation;   // m x m: the orthogonal W found by FastICA in the whitened space
  Eigen::MatrixXd unmixing;   // m x d: rotation * whitening (rows are the basis B)
  int components = 0;         // m
  double varianceKept = 0.0;  // fraction of the total variance in the kept components
  int iterations = 0;
  bool converged = false;
  double delta = 0.0;         // last convergence measure
};

// X: d x S samples (one per column). Keeps the fewest components whose eigenvalues explain
// `varianceFraction` of the variance (at most maxComponents; variance 1.0 keeps up to rank).
core::Result<FastIcaResult> fastIca(const Eigen::MatrixXf& X, double varianceFraction, int maxComponents,
                                    const FastIcaOptions& options);

using AimPlanes = std::array<cv::Mat, 3>;  // R, G, B as CV_32FC1 at the AIM resolution

// A frame as the AIM stage sees it before projection: resized to the working size (bilinear, as
// EarlyVision's resize), then area-downscaled by `scale` (as aim_downscale.comp).
AimPlanes aimPlanesFromFrame(const core::Frame& frame, int width, int height, float scale);

// S random patches (uniform frame, uniform valid position) as columns, index dy + p*dx + p^2*c.
Eigen::MatrixXf sampleAimPatches(const std::vector<AimPlanes>& frames, int patch, int count, uint64_t seed);

struct AimLearnOptions {
  int patch = 9;
  int patches = 100000;
  double variance = 0.95;
  int maxComponents = 32;
  float scale = 0.25f;
  uint64_t seed = 1;
  FastIcaOptions ica;
};

core::Result<AimBasis> learnAimBasis(const std::vector<AimPlanes>& frames, const AimLearnOptions& options,
                                     FastIcaResult* report = nullptr);

}  // namespace saccade::vision
