// `saccade dump-frames --game rooftop --frames N -o FILE.srec [--seed S]`: records N frames of the
// built-in game (no key pressed) as a .srec recording with the runner's ground truth in its PERCEPT
// chunks (host/Session.h dumpRooftopFrames), for the debugger's frame stepping and tests.
#include <iostream>

#include "host/Command.h"
#include "host/Session.h"

namespace saccade::host {

void addDumpFramesCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("dump-frames", "Record N frames of the built-in game (with ground truth) to a .srec");
  struct Opts { std::string game = "rooftop", path; int frames = 300; uint64_t seed = 1; };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--game", o->game, "Game (rooftop)")->check(CLI::IsMember({"rooftop"}));
  cmd->add_option("--frames", o->frames, "Frames (60 Hz ticks)")->check(CLI::PositiveNumber);
  cmd->add_option("-o,--out", o->path, "Recording to write (.srec)")->required();
  cmd->add_option("--seed", o->seed, "Game seed");
  out.push_back({cmd, [o]() -> int {
    if (auto st = dumpRooftopFrames(o->path, o->frames, o->seed); !st) return reportError(st.error());
    std::cout << "wrote " << o->frames << " frames to " << o->path << "\n";
    return 0;
  }});
}

}  // namespace saccade::host
