// Image files in and out of the pipeline: PNG/JPEG/... -> Frame (RGBA8), and float RGBA/gray
// images -> 8-bit PNG. Errors are one line naming the file.
#pragma once

#include <string>
#include <vector>

#include "core/Frame.h"
#include "core/Result.h"

namespace saccade::vision {

core::Result<core::Frame> loadFrame(const std::string& path);
core::Status saveFrame(const std::string& path, const core::Frame& frame);
// Saves float pixels in [0,1] (channels 1 or 4, RGBA order) as an 8-bit image.
core::Status saveFloatImage(const std::string& path, const std::vector<float>& pixels, int width, int height,
                            int channels);

}  // namespace saccade::vision
