// EarlyVision: the first GPU stages of the pipeline — frame resize to the working size, the
// foveation pyramid and blend (thesis 3.3.3), gray conversion and Sobel edges with their count.
// Records into a caller's ComputeBatch so later stages share one submission; outputs stay on the
// GPU for those stages and can be read back as debug taps. Owned by one thread.
#pragma once

#include <cstdint>
#include <vector>

#include "core/Frame.h"
#include "core/Result.h"
#include "gpu/Buffer.h"
#include "gpu/ComputeBatch.h"
#include "gpu/Context.h"
#include "gpu/Kernel.h"
#include "vision/VisionParams.h"

namespace saccade::vision {

// Source pixel -> working-image pixel (pixel-centre mapping, as the resize kernel samples).
core::Point2f toWorking(core::Point2f sourcePx, int sourceW, int sourceH, int workW, int workH);

class EarlyVision {
 public:
  // Shapes (width, height, levels) are fixed at creation; other settings apply per record().
  static core::Result<EarlyVision> create(const gpu::GpuContext& ctx, const EarlyVisionSettings& settings);

  // Uploads `frame` and records resize -> pyramid -> foveate -> gray -> sobel with a stage mark after
  // each step. `gaze` is in working-image px. Call before the batch is submitted. With `aimPlanes`
  // (AimStage::quarterPlanes(), rows of `planePitch` floats; only when blockBlend(settings)) the
  // blend also writes AIM's W/4 x H/4 input planes. Without `debugOutputs` the outputs that only
  // the debug taps and tests read are not stored: the Sobel magnitude (readMagnitude), and the
  // foveated image when AIM's planes are written (readFovea, foveaBuffer).
  core::Status record(gpu::ComputeBatch& batch, const core::Frame& frame, core::Point2f gaze,
                      const EarlyVisionSettings& settings, const gpu::Buffer* aimPlanes = nullptr,
                      uint32_t planePitch = 0, bool debugOutputs = true);
  // Records a copy of the sharp gray into a Host buffer of the stage (after record(), before the batch
  // is submitted; it ends with a barrier): sharpGrayHost() then reads it with no submission of its own
  // (readSharpGray's download makes a staging buffer and a batch per call).
  core::Status recordSharpGrayReadback(gpu::ComputeBatch& batch);
  // Whether record() blends 4x4 blocks (foveate_blend's BLOCK4) with these settings.
  bool blockBlend(const EarlyVisionSettings& settings) const { return row4() && settings.radiusPx >= 6.0f; }

  // Valid after the batch has been submitted and waited for.
  uint32_t edgeCount() const;
  core::Status readWorking(std::vector<float>& rgba) const;    // resized frame, W*H*4
  core::Status readPyramid(std::vector<float>& rgba) const;    // every level, back to back
  core::Status readFovea(std::vector<float>& rgba) const;      // foveated image, W*H*4
  core::Status readGray(std::vector<float>& gray) const;       // W*H
  core::Status readSharpGray(std::vector<float>& gray) const;  // W*H, gray of the unfoveated working image
  core::Status readMagnitude(std::vector<float>& mag) const;   // W*H
  core::Status readMask(std::vector<uint32_t>& mask) const;    // W*H, 0 or 1

  const gpu::Buffer& foveaBuffer() const { return m_fovea; }
  const gpu::Buffer& grayBuffer() const { return m_gray; }
  // Gray of the unfoveated working image (pyramid level 0), float W*H: the CNN's input when cnn.input = sharp.
  const gpu::Buffer& sharpGrayBuffer() const { return m_sharpGray; }
  const gpu::Buffer& maskBuffer() const { return m_mask; }
  // The sharp gray in host memory (W*H), valid after a batch with recordSharpGrayReadback() completed;
  // empty before the first one.
  std::span<const float> sharpGrayHost() const {
    if (!m_sharpGrayHost.valid()) return {};
    return m_sharpGrayHost.as<const float>().first(static_cast<size_t>(m_width) * static_cast<size_t>(m_height));
  }
  // The edge mask in host memory (W*H, 0 or 1), valid after the batch completed.
  std::span<const uint32_t> mask() const { return m_mask.as<const uint32_t>().first(static_cast<size_t>(m_width) * static_cast<size_t>(m_height)); }
  int width() const { return m_width; }
  int height() const { return m_height; }
  int levels() const { return m_levels; }
  // Pixel count of all pyramid levels together (level l is max(1, W>>l) x max(1, H>>l)).
  static size_t pyramidPixels(int width, int height, int levels);

 private:
  const gpu::GpuContext* m_ctx = nullptr;
  // The 4-pixel paths of edges_sobel and frame_resize (ROW4) and foveate_blend (BLOCK4): rows of a multiple of 4 pixels.
  bool row4() const { return m_width % 4 == 0; }
  int m_width = 0, m_height = 0, m_levels = 0;
  gpu::Kernel m_resizeKernel, m_resizeRow4Kernel, m_downsampleKernel, m_blendKernel, m_blendBlock4Kernel,
      m_blendPlanesKernel, m_blendPlanesOnlyKernel, m_sobelKernel,
      m_sobelMaskKernel;
  gpu::Buffer m_input;    // Host: the frame's RGBA8 pixels, grown as needed
  gpu::Buffer m_pyramid;  // all levels, vec4 per pixel; level 0 is the resized frame
  gpu::Buffer m_fovea;    // foveated image, vec4
  gpu::Buffer m_gray;     // float per pixel, gray of the foveated image (written by foveate_blend)
  gpu::Buffer m_sharpGray;  // float per pixel, gray of pyramid level 0 (written by frame_resize)
  gpu::Buffer m_sharpGrayHost;  // Host: copy of m_sharpGray (recordSharpGrayReadback), made on first use
  gpu::Buffer m_magnitude;
  gpu::Buffer m_mask;
  gpu::Buffer m_counter;  // Host: uint edge count
  gpu::Buffer m_noPlanes;  // bound as foveate_blend's planes when it does not write them
};

}  // namespace saccade::vision
