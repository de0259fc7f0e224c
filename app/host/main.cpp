// saccade: the one program. Without a subcommand it runs the main job; each subcommand is
// registered from its own file (Command.h). Exit codes: 0 ok, 1 runtime failure, 2 bad usage/input.
#include <cstdio>
#include <fstream>

#include "core/FileIO.h"
#include "core/Log.h"
#include "host/Command.h"

namespace saccade::host {

int reportError(const core::Error& error) {
  core::logError(error.message);
  return core::exitCode(error);
}

core::Status writeJsonFile(const std::string& path, const std::string& jsonText) {
  return core::writeFileAtomic(path, jsonText + "\n", "JSON file");
}

}  // namespace saccade::host

int main(int argc, char** argv) {
  using namespace saccade::host;
  CLI::App app{"Saccade: visual attention plays endless runners from pixels (Vulkan compute + ImGui)."};
  app.set_version_flag("--version", "saccade 0.1.0");
  app.require_subcommand(0, 1);
  CommandList commands;
  addGpuInfoCommand(app, commands);
  addFoveateCommand(app, commands);
  addDemoCommand(app, commands);
  addEvalCommand(app, commands);
  addEvalMergeCommand(app, commands);
  addBenchCommand(app, commands);
  addAccuracyCommand(app, commands);
  addCnnBenchCommand(app, commands);
  addTrainCnnCommand(app, commands);
  addFitJumpsCommand(app, commands);
  addAgentInfoCommand(app, commands);
  addCollectPatchesCommand(app, commands);
  addLearnAimCommand(app, commands);
  addAimBenchCommand(app, commands);
  addAimCommand(app, commands);
  addRecordCommand(app, commands);
  addExportCommand(app, commands);
  addCaptureBenchCommand(app, commands);
  addDumpFramesCommand(app, commands);
  addLiveCommand(app, commands);
  addLearnHudCommand(app, commands);
  auto debugger = addDebuggerOptions(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    saccade::core::logError(e.what(), " (see --help)");  // one line, exit 2
    return 2;
  }
  for (const auto& c : commands)
    if (c.app->parsed()) return c.run();
  // No subcommand: the main job, the debugger (headless autoplay without a display).
  return debugger();
}
