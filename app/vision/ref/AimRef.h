// CPU reference of the AIM saliency stage (Aim.h): the oracle the GPU kernels are tested against
// and the cpu backend's AIM. Same steps and rules as the kernels: area downscale -> projection onto
// the basis (valid correlation straight from the planes with a register-blocked AVX-512/AVX2 FMA kernel,
// ref/AimCorrelate.h; rows split over threads) -> min/max scaling -> 256-bin histograms, bin = round(v*255) ->
// self-information sum_n -ln(p + 1e-6) -> optional Gaussian blur (BORDER_REFLECT_101) ->
// normalization to [0,1] -> padding to w x h with the minimum (0) -> bilinear resample to W x H.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/AimBasis.h"
#include "vision/AimParams.h"

namespace saccade::vision::ref {

struct AimRefTimes {
  double downscaleMs = 0, projectMs = 0, histogramMs = 0, infoMs = 0, blurMs = 0, outputMs = 0;
  double totalMs() const { return downscaleMs + projectMs + histogramMs + infoMs + blurMs + outputMs; }
};

struct AimRefResult {
  AimGeometry geometry;
  std::vector<cv::Mat> planes;      // 3 x CV_32FC1 h x w: R, G, B of the AIM image
  std::vector<cv::Mat> features;    // K x CV_32FC1 vh x vw: raw projections
  std::vector<float> minValue, maxValue;  // per feature (raw)
  std::vector<uint32_t> histograms; // K * 256 counts
  std::vector<uint8_t> bins;        // K * vw*vh: the bin of every feature value
  cv::Mat info;                     // vh x vw self-information
  cv::Mat smoothed;                 // vh x vw after the optional blur (a copy of info without it)
  cv::Mat map;                      // h x w saliency in [0,1], border padded with 0
  cv::Mat working;                  // H x W: map resampled to the working image
  AimRefTimes times;
};

// Area-average resampling weights along one axis (n_src -> n_dst), as aim_downscale.comp computes
// them: destination pixel d covers [d*s, (d+1)*s), s = n_src/n_dst; weight = overlap / s, with
// the overlaps computed exactly in integers (units of 1/n_dst source px).
struct AreaTap { int index; float weight; };
std::vector<std::vector<AreaTap>> areaTaps(int nSrc, int nDst);

// Normalized Gaussian taps exp(-i^2 / (2 sigma^2)), i = -r..r, as aim_blur.comp computes them.
std::vector<float> gaussianTaps(float sigma, int radius);

// Scaling, binning and information rules shared with the kernels (v in [0,1] -> bin).
inline int aimBin(float v) {
  float b = std::floor(v * static_cast<float>(kAimBins - 1) + 0.5f);
  b = b < 0.0f ? 0.0f : (b > static_cast<float>(kAimBins - 1) ? static_cast<float>(kAimBins - 1) : b);
  return static_cast<int>(b);
}

class AimRef {
 public:
  // Shapes (W, H, scale, basis) are fixed here; the rest of `settings` applies per run().
  AimRef(const AimBasis& basis, int width, int height, float scale);
  const AimGeometry& geometry() const { return m_geometry; }
  // rgba: CV_32FC4 W x H in [0,1] (the foveated image); alpha is ignored.
  const AimRefResult& run(const cv::Mat& rgba, const AimSettings& settings);

 private:
  AimGeometry m_geometry;
  int m_features = 0;
  int m_featuresPad = 0;             // K rounded up to kAimCorrRows
  std::vector<float> m_basis;        // 3p^2 x m_featuresPad, tap-major, zero after K
  std::vector<std::vector<AreaTap>> m_tapsX, m_tapsY;
  AimRefResult m_result;
};

// One call for tests: builds an AimRef and runs it once.
AimRefResult runAim(const AimBasis& basis, const cv::Mat& rgba, const AimSettings& settings);

}  // namespace saccade::vision::ref
