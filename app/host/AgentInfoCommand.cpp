// `saccade agent-info NAME|PATH`: loads an agent plugin the way the frame loop will (AgentPlugin),
// prints its name, game, file and declared parameters; a bad plugin gives one line and exit 2.
// For plugin authors checking a build, and for the CLI tests of the loader.
#include <cstdio>

#include "host/AgentPlugin.h"
#include "host/Command.h"

namespace saccade::host {

void addAgentInfoCommand(CLI::App& root, CommandList& out) {
  auto name = std::make_shared<std::string>();
  auto* cmd = root.add_subcommand("agent-info", "Load an agent plugin and list what it declares");
  cmd->add_option("plugin", *name, "Plugin name (lib/libsaccade_agent_NAME.so, SACCADE_AGENT_PATH) or path")->required();
  out.push_back({cmd, [name]() -> int {
                   core::ParamRegistry registry;
                   auto plugin = AgentPlugin::load(*name, registry);
                   if (!plugin) return reportError(plugin.error());
                   const AgentPlugin& p = *plugin.value();
                   std::printf("plugin %s (game %s), ABI %u, %s\n", p.name().c_str(), p.game().c_str(),
                               SACCADE_AGENT_ABI_VERSION, p.path().c_str());
                   for (const std::string& n : p.declaredParams()) {
                     const core::Param* prm = registry.find(n);
                     if (!prm) continue;
                     std::printf("  %s = %s%s%s  # %s\n", n.c_str(), core::formatParamValue(*prm).c_str(),
                                 prm->spec.unit.empty() ? "" : " ", prm->spec.unit.c_str(), prm->spec.help.c_str());
                   }
                   return 0;
                 }});
}

}  // namespace saccade::host
