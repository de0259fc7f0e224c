// `saccade dump-frames --game rooftop --frames N -o DIR [--seed S]`: writes a PNG-frame recording
// (DIR/000000.png..., DIR/meta.json with index, t_ns and the runner's truth box) from the built-in
// game, for the debugger's frame stepping until the recording format (app/record) lands.
#include <iostream>

#include "host/Command.h"
#include "host/Session.h"

namespace saccade::host {

void addDumpFramesCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("dump-frames", "Write N frames of the built-in game as PNGs + meta.json");
  struct Opts { std::string game = "rooftop", dir; int frames = 300; uint64_t seed = 1; };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--game", o->game, "Game (rooftop)")->check(CLI::IsMember({"rooftop"}));
  cmd->add_option("--frames", o->frames, "Frames (60 Hz ticks)")->check(CLI::PositiveNumber);
  cmd->add_option("-o,--out", o->dir, "Output directory")->required();
  cmd->add_option("--seed", o->seed, "Game seed");
  out.push_back({cmd, [o]() -> int {
    if (auto st = dumpRooftopFrames(o->dir, o->frames, o->seed); !st) return reportError(st.error());
    std::cout << "wrote " << o->frames << " frames to " << o->dir << "\n";
    return 0;
  }});
}

}  // namespace saccade::host
