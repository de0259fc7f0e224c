// Where parameter presets come from: the shipped ones in assets/presets/ by name, or a file.
// Used by ParamOptions (--preset) and the debugger's Session (start-up and the preset panel).
#pragma once

#include <string>

namespace saccade::host {

// A bare name (no '/', no ".toml") is a shipped preset, assets/presets/NAME.toml ("default",
// "eval"); anything else is a file path, returned as given.
std::string resolvePresetPath(const std::string& nameOrPath);

}  // namespace saccade::host
