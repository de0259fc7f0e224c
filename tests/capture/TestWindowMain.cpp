// saccade_test_window TITLE W H SECONDS: a window on $DISPLAY drawing the known test pattern with a
// phase that advances every 16 ms, closed after SECONDS. The CLI tests record it and watch it close.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "x11/XvfbServer.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: saccade_test_window TITLE W H SECONDS\n");
    return 2;
  }
  saccade::test::TestWindow win(argv[1], 20, 30, std::atoi(argv[2]), std::atoi(argv[3]));
  win.focus();
  std::printf("%lu\n", win.id());
  std::fflush(stdout);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(std::atof(argv[4]));
  for (int phase = 1; std::chrono::steady_clock::now() < end; ++phase) {
    std::this_thread::sleep_for(std::chrono::milliseconds(16));
    win.draw(phase);
  }
  return 0;
}
