// The assets folder (Assets.h); SACCADE_ASSET_DIR is set by app/core/CMakeLists.txt.
#include "core/Assets.h"

namespace saccade::core {

std::string assetPath(std::string_view relative) { return std::string(SACCADE_ASSET_DIR) + "/" + std::string(relative); }

}  // namespace saccade::core
