// Implementation of the preset lookup (Presets.h).
#include "host/Presets.h"

#ifndef SACCADE_ASSET_DIR
#define SACCADE_ASSET_DIR "assets"
#endif

namespace saccade::host {

std::string resolvePresetPath(const std::string& nameOrPath) {
  const bool isPath = nameOrPath.find('/') != std::string::npos ||
                      (nameOrPath.size() >= 5 && nameOrPath.compare(nameOrPath.size() - 5, 5, ".toml") == 0);
  if (isPath || nameOrPath.empty()) return nameOrPath;
  return std::string(SACCADE_ASSET_DIR) + "/presets/" + nameOrPath + ".toml";
}

}  // namespace saccade::host
