// The --preset NAME|FILE and --set name=value options every pipeline subcommand shares, and their
// application to a registry (preset first, then each --set in order).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/Params.h"
#include "host/Presets.h"

namespace saccade::host {

struct ParamOptions {
  std::string preset;
  std::vector<std::string> sets;

  void addTo(CLI::App& cmd) {
    cmd.add_option("--preset", preset,
                   "Parameter preset to load before --set overrides: a shipped name (default, eval: "
                   "assets/presets/NAME.toml) or a TOML file");
    cmd.add_option("--set", sets, "Override a parameter: --set name=value (repeatable)")->take_all();
  }
  core::Status apply(core::ParamRegistry& registry) const {
    if (!preset.empty()) SACCADE_TRY(registry.loadTomlFile(resolvePresetPath(preset)));
    return registry.applyOverrides(sets);
  }
};

}  // namespace saccade::host
