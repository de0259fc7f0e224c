// The live `saccade-game rooftop` window: an Xlib window of 960x320 running the game at 60 Hz in
// real time. Key state comes from KeyPress/KeyRelease events, so XTest-synthesized keys work too.
#pragma once

#include <cstdint>

struct PlayOptions {
  uint64_t seed = 1;
  bool noDistractors = false;
  bool verbose = false;   // one stderr line per jump, death and restart
};

// Returns the process exit code: 0 on Escape, window close, SIGTERM or SIGINT; 2 without a display.
int playRooftop(const PlayOptions& options);
