// Implementation of the preset lookup (Presets.h).
#include "host/Presets.h"

#include "core/Assets.h"

namespace saccade::host {

std::string resolvePresetPath(const std::string& nameOrPath) {
  const bool isPath = nameOrPath.find('/') != std::string::npos ||
                      (nameOrPath.size() >= 5 && nameOrPath.compare(nameOrPath.size() - 5, 5, ".toml") == 0);
  if (isPath || nameOrPath.empty()) return nameOrPath;
  return core::assetPath("presets/" + nameOrPath + ".toml");
}

}  // namespace saccade::host
