// Where the shipped models, presets, keymaps and fonts live: the source tree's assets/ folder
// (compiled in, so the binaries work from any working directory).
#pragma once

#include <string>
#include <string_view>

namespace saccade::core {

// assets/<relative>, e.g. assetPath("rooftop/cnn.bin").
std::string assetPath(std::string_view relative);

}  // namespace saccade::core
