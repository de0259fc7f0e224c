// Hough: the GPU half of line finding (thesis 3.3.3) — compact the edge mask into a point list,
// vote in angle windows around 0 and 90 deg, find accumulator peaks; then the shared CPU walk
// (HoughLines.h) turns peaks into segments. Records into the frame's ComputeBatch after EarlyVision.
#pragma once

#include <vector>

#include "core/Blackboard.h"
#include "gpu/Buffer.h"
#include "gpu/ComputeBatch.h"
#include "gpu/Context.h"
#include "gpu/Kernel.h"
#include "vision/HoughLines.h"

namespace saccade::vision {

class Hough {
 public:
  // Shapes (image size, angle windows, capacities) are fixed at creation.
  static core::Result<Hough> create(const gpu::GpuContext& ctx, int width, int height, const HoughSettings& settings);

  // Records compact -> vote -> peaks for `mask` (uint per pixel, 0/1; the buffer holds
  // ceil(W*H/4)*4 uints, as EarlyVision's mask: hough_compact reads uvec4s), with a stage mark.
  void record(gpu::ComputeBatch& batch, const gpu::Buffer& mask);

  // After the batch completed: the peaks, strongest first, and the segments walked over `mask`.
  std::vector<HoughPeak> peaks() const;
  std::vector<core::LineSegment> segments(std::span<const uint32_t> mask, const HoughSettings& settings) const;
  uint32_t edgePoints() const { return *static_cast<const uint32_t*>(m_pointCount.mapped()); }
  core::Status readAccumulator(std::vector<uint32_t>& acc) const;  // nAngles x nRho, debug tap
  const HoughGeometry& geometry() const { return m_geometry; }

 private:
  const gpu::GpuContext* m_ctx = nullptr;
  int m_width = 0, m_height = 0;
  HoughSettings m_shape;
  HoughGeometry m_geometry;
  gpu::Kernel m_compactKernel, m_argsKernel, m_voteKernel, m_peaksKernel;
  gpu::Buffer m_points, m_pointCount, m_voteArgs, m_angles, m_accumulator, m_candidates, m_candidateCount;
};

}  // namespace saccade::vision
