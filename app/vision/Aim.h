// AimStage: bottom-up saliency by AIM (Bruce & Tsotsos; thesis 3.3.3, algorithms.md 1) on the GPU.
// Input: the foveated working image (EarlyVision::foveaBuffer(), vec4 RGBA W x H). Steps (one
// dispatch each, barrier between): area downscale by aim.scale -> projection onto the K x p x p x 3
// basis (valid correlation) -> per-feature min/max -> scaling (global or per feature) + partial
// 256-bin histograms -> histogram sum + -ln(p + 1e-6) table -> self-information per pixel ->
// optional separable Gaussian blur -> min/max -> normalization to [0,1] and padding to w x h ->
// bilinear resample to W x H. Output buffers stay on the GPU for the salient-point stage.
// Owned by one thread; the CPU reference is ref/AimRef.h.
#pragma once

#include <cstdint>
#include <vector>

#include "core/Result.h"
#include "gpu/Buffer.h"
#include "gpu/ComputeBatch.h"
#include "gpu/Context.h"
#include "gpu/Kernel.h"
#include "vision/AimBasis.h"
#include "vision/AimParams.h"

namespace saccade::vision {

class AimStage {
 public:
  // Shapes are fixed here: working size W x H, settings.scale, the basis (K, p; uploaded once).
  // Errors: a basis that fails validate(), or a valid region smaller than 1 px at this scale.
  static core::Result<AimStage> create(const gpu::GpuContext& ctx, const AimBasis& basis, int width, int height,
                                       const AimSettings& settings);

  // Records the whole stage reading `fovea` (vec4 W*H) with stage marks "aim_project",
  // "aim_histogram", "aim_info", "aim_output". Live settings: scaling, blur, blurSigmaPx.
  // `planesWritten`: the batch has already written quarterPlanes() from the fovea (the foveation's
  // 4x4 blocks, EarlyVision::record), so the area downscale is skipped.
  core::Status record(gpu::ComputeBatch& batch, const gpu::Buffer& fovea, const AimSettings& settings,
                      bool planesWritten = false);
  // The input planes (R, G, B, rows of planePitch() floats) when the AIM image is exactly W/4 x H/4,
  // for EarlyVision::record to write; else null.
  const gpu::Buffer* quarterPlanes() const;
  uint32_t planePitch() const;

  const AimGeometry& geometry() const { return m_geometry; }
  int features() const { return m_features; }
  // Saliency in [0,1] resampled to the working image: float W*H, row-major. For the salient points.
  const gpu::Buffer& saliencyBuffer() const { return m_saliency; }
  // Saliency in [0,1] at the AIM resolution: float w*h, border (p/2 px) = 0.
  const gpu::Buffer& mapBuffer() const { return m_map; }

  // Debug taps, valid after the batch has been submitted and waited for.
  core::Status readSaliency(std::vector<float>& out) const;    // W*H
  core::Status readMap(std::vector<float>& out) const;         // w*h
  core::Status readPlanes(std::vector<float>& out) const;      // 3*w*h (R, G, B planes)
  core::Status readFeatures(std::vector<float>& out) const;    // K*vw*vh
  core::Status readHistograms(std::vector<uint32_t>& out) const;  // K*256
  core::Status readInfo(std::vector<float>& out) const;        // vw*vh, before the blur
  core::Status readSmoothed(std::vector<float>& out) const;    // vw*vh, after the blur (= info without)

 private:
  const gpu::GpuContext* m_ctx = nullptr;
  AimGeometry m_geometry;
  int m_features = 0;
  uint32_t m_histGroups = 1, m_minmaxGroups = 1;
  bool m_lastBlur = false;
  gpu::Kernel m_downscale, m_project, m_minmax, m_histogram, m_histSum, m_info, m_blurX, m_blurY, m_normalize, m_resample;
  bool m_unrolled = false;  // aim_project_unrolled.comp (the basis fits its uniform buffer) or aim_project.comp
  uint32_t m_blocks = 1;    // feature blocks (dispatches of aim_project_unrolled; z groups of aim_project)
  bool m_resampleRow4 = false;  // aim_resample's ROW4 specialization
  gpu::Buffer m_basisT;    // aim_project: (3p^2) x KPAD, transposed and zero-padded; aim_project_unrolled:
                           // a 64 KiB uniform buffer, block-major (see the shader)
  gpu::Buffer m_planes;    // 3 planes of pitch*h (pitch = w rounded up to 4) and slack
  gpu::Buffer m_featuresBuf;  // K*N
  gpu::Buffer m_featMin, m_featMax;  // K uint keys
  gpu::Buffer m_bins;      // K*N uint
  gpu::Buffer m_partial;   // K*G*256 uint
  gpu::Buffer m_hist;      // K*256 uint
  gpu::Buffer m_table;     // K*256 float
  gpu::Buffer m_infoBuf, m_blurTmp, m_smoothed;  // N floats each
  gpu::Buffer m_infoMin, m_infoMax;  // 1 uint key each
  gpu::Buffer m_map;       // w*h
  gpu::Buffer m_saliency;  // W*H
};

}  // namespace saccade::vision
