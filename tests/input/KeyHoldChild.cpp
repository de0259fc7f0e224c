// Helper process for the key-release tests: presses JUMP ("x") into window ARGV[1] through an
// XTestKeySink, prints "down", then ends the way ARGV[2] says (wait for a signal, segv, abort, exit, cooperative: return
// normally after SIGTERM, checking that presses are refused).
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "input/KeyGuard.h"
#include "input/XTestKeySink.h"

int main(int argc, char** argv) {
  using namespace saccade;
  if (argc != 3) return 2;
  const input::Keymap keymap{"test", {"x", ""}};
  auto sink = input::XTestKeySink::create(keymap, {.targetWindow = std::strtoul(argv[1], nullptr, 0)});
  if (!sink) {
    std::fprintf(stderr, "%s\n", sink.error().message.c_str());
    return 2;
  }
  const std::string mode = argv[2];
  if (mode == "cooperative") input::KeyGuard::setCooperative(true);
  if (!sink.value()->press(core::Key::Jump)) return 3;
  std::printf("down\n");
  std::fflush(stdout);
  if (mode == "segv") raise(SIGSEGV);
  if (mode == "abort") std::abort();
  if (mode == "exit") std::exit(4);  // no destructors run: the atexit guard must release
  if (mode == "cooperative") {  // the loop sees the stop, presses are refused, it returns normally
    while (!input::KeyGuard::stopRequested()) pause();
    if (sink.value()->press(core::Key::Dash).ok()) return 5;
    return sink.value()->autopilotStopped() ? 0 : 6;
  }
  for (;;) pause();
}
