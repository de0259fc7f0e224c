// `saccade eval --game rooftop --agent random|oracle ...`: headless evaluation over seeded games,
// one line per game and a summary (games/Evaluate.h does the work; the vision agent joins here).
#include <iostream>

#include "Evaluate.h"
#include "host/Command.h"

namespace saccade::host {

void addEvalCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("eval", "Play N seeded games headless and print distances and death causes");
  auto o = std::make_shared<games::EvalOptions>();
  games::addEvalOptions(*cmd, *o);
  out.push_back({cmd, [o]() -> int { return games::runEvalCli(*o, std::cout, std::cerr); }});
}

}  // namespace saccade::host
