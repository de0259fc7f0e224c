// saccade_test_keystate: asks the X server ($DISPLAY) which keys are down right now (XQueryKeymap).
// Prints "no key is down" and exits 0, or names each key that is down and exits 1; 2 without a server.
// For the CLI tests that check no key is left pressed after a live run ends.
#include <X11/XKBlib.h>
#include <X11/Xlib.h>

#include <cstdio>

int main() {
  Display* d = XOpenDisplay(nullptr);
  if (!d) {
    std::fprintf(stderr, "saccade_test_keystate: cannot open the X display\n");
    return 2;
  }
  char keys[32];
  XQueryKeymap(d, keys);
  int down = 0;
  for (int kc = 8; kc < 256; ++kc) {
    if (!((keys[kc / 8] >> (kc % 8)) & 1)) continue;
    const KeySym sym = XkbKeycodeToKeysym(d, static_cast<KeyCode>(kc), 0, 0);
    const char* name = sym ? XKeysymToString(sym) : nullptr;
    std::printf("key %d (%s) is down\n", kc, name ? name : "?");
    ++down;
  }
  if (down == 0) std::printf("no key is down\n");
  XCloseDisplay(d);
  return down ? 1 : 0;
}
