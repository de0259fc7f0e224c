// CPU reference of the Hough stage (Hough.h): the same point list (row-major order), accumulator
// (same angle table and rounding) and peak rule; segments come from the shared walk (HoughLines.h).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/Blackboard.h"
#include "vision/HoughLines.h"

namespace saccade::vision::ref {

struct HoughRef {
  std::vector<uint32_t> points;       // x | y << 16, row-major
  std::vector<uint32_t> accumulator;  // nAngles x nRho
  std::vector<HoughPeak> peaks;       // strongest first
  std::vector<core::LineSegment> segments;
};

HoughRef houghLines(std::span<const uint32_t> mask, int width, int height, const HoughSettings& settings);

}  // namespace saccade::vision::ref
