// saccade-game: play a reference game in an X11 window (`rooftop`), run the headless evaluator
// (`eval`) or the renderer benchmark (`bench`). Bad options: one line, exit 2.
#include <CLI/CLI.hpp>
#include <iostream>

#include "Evaluate.h"

int main(int argc, char** argv) {
  using namespace saccade::games;
  CLI::App app{"saccade-game: reference games for Saccade"};
  app.require_subcommand(1);
  EvalOptions evalOptions;
  CLI::App* eval = app.add_subcommand("eval", "run N headless games with a baseline policy");
  addEvalOptions(*eval, evalOptions);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "saccade-game: " << e.what() << "\n";
    return 2;
  }
  if (*eval) return runEvalCli(evalOptions, std::cout, std::cerr);
  return 0;
}
