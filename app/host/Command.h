// Subcommand plumbing for the `saccade` CLI: each subcommand lives in its own file and registers
// itself with add<Name>Command(root, list); main() runs the one that was parsed.
#pragma once

#include <functional>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/Result.h"

namespace saccade::host {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;  // returns the process exit code (0 ok, 1 runtime, 2 usage/input)
};
using CommandList = std::vector<Command>;

// Prints "saccade: error: <message>" and returns the exit code for it.
int reportError(const core::Error& error);

// Writes a JSON document to path (atomically: temp file + rename). Used by every --json option.
core::Status writeJsonFile(const std::string& path, const std::string& jsonText);

void addGpuInfoCommand(CLI::App& root, CommandList& out);
void addFoveateCommand(CLI::App& root, CommandList& out);
void addDemoCommand(CLI::App& root, CommandList& out);
void addEvalCommand(CLI::App& root, CommandList& out);
void addEvalMergeCommand(CLI::App& root, CommandList& out);
void addBenchCommand(CLI::App& root, CommandList& out);
void addAccuracyCommand(CLI::App& root, CommandList& out);
void addCnnBenchCommand(CLI::App& root, CommandList& out);
void addTrainCnnCommand(CLI::App& root, CommandList& out);
void addFitJumpsCommand(CLI::App& root, CommandList& out);
void addAgentInfoCommand(CLI::App& root, CommandList& out);
void addCollectPatchesCommand(CLI::App& root, CommandList& out);
void addLearnAimCommand(CLI::App& root, CommandList& out);
void addAimBenchCommand(CLI::App& root, CommandList& out);
void addAimCommand(CLI::App& root, CommandList& out);
void addRecordCommand(CLI::App& root, CommandList& out);
void addExportCommand(CLI::App& root, CommandList& out);
void addCaptureBenchCommand(CLI::App& root, CommandList& out);
void addDumpFramesCommand(CLI::App& root, CommandList& out);
void addLiveCommand(CLI::App& root, CommandList& out);
void addLearnHudCommand(CLI::App& root, CommandList& out);
// The top-level options of the debugger (the main job); returns its runner (DebuggerCommand.cpp).
std::function<int()> addDebuggerOptions(CLI::App& root);

}  // namespace saccade::host
