// Frame: one captured or rendered screen image as it enters the vision pipeline
// (FrameSource::next() -> Frame -> VisionPipeline). Pixels are RGBA8, row-major, tightly packed,
// in source (screen) pixels; t_capture_ns is on the one clock (core/Clock.h).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace saccade::core {

struct Frame {
  std::vector<uint8_t> rgba;  // width*height*4 bytes: R, G, B, A
  int width = 0;
  int height = 0;
  int64_t tCaptureNs = 0;     // when the pixels were captured (or rendered, headless)
  int64_t index = 0;          // frame number within its source

  bool valid() const {
    return width > 0 && height > 0 && rgba.size() == static_cast<size_t>(width) * static_cast<size_t>(height) * 4u;
  }
  std::span<const uint8_t> pixels() const { return rgba; }
};

// A point in working-image pixels (the 1024x256 frame the kernels see), x right, y down.
struct Point2f {
  float x = 0.0f;
  float y = 0.0f;
};

}  // namespace saccade::core
