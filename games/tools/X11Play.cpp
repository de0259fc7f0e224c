// The live `saccade-game rooftop` window: see X11Play.h. Fixed 1/60 s steps paced against the
// monotonic clock; signals only set a flag that the frame loop checks.
#include "tools/X11Play.h"

// The game headers come before Xlib, whose macros (None, Bool, Status) would clash with them.
#include "rooftop/RooftopGame.h"

#include <X11/XKBlib.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <X11/keysym.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <vector>

namespace {

volatile std::sig_atomic_t g_quit = 0;
void onSignal(int) { g_quit = 1; }

int maskShift(unsigned long mask) {
  int s = 0;
  while (mask && !(mask & 1ul)) { mask >>= 1; ++s; }
  return s;
}

}  // namespace

int playRooftop(const PlayOptions& options) {
  using namespace saccade::games;
  std::signal(SIGTERM, onSignal);
  std::signal(SIGINT, onSignal);

  Display* dpy = XOpenDisplay(nullptr);
  if (!dpy) {
    const char* name = std::getenv("DISPLAY");
    std::fprintf(stderr, "saccade-game: cannot open X display '%s'\n", name ? name : "(DISPLAY not set)");
    return 2;
  }
  const int screen = DefaultScreen(dpy);
  Visual* visual = DefaultVisual(dpy, screen);
  const int depth = DefaultDepth(dpy, screen);
  if (depth < 24 || visual->c_class != TrueColor) {
    std::fprintf(stderr, "saccade-game: the X display needs a 24-bit TrueColor visual (depth %d)\n", depth);
    XCloseDisplay(dpy);
    return 2;
  }
  Window win = XCreateSimpleWindow(dpy, RootWindow(dpy, screen), 0, 0, kFrameWidth, kFrameHeight, 0,
                                   BlackPixel(dpy, screen), BlackPixel(dpy, screen));
  XStoreName(dpy, win, "Saccade rooftop");
  XClassHint classHint{const_cast<char*>("saccade-game"), const_cast<char*>("Saccade")};
  XSetClassHint(dpy, win, &classHint);
  XSizeHints* hints = XAllocSizeHints();
  hints->flags = PMinSize | PMaxSize;
  hints->min_width = hints->max_width = kFrameWidth;
  hints->min_height = hints->max_height = kFrameHeight;
  XSetWMNormalHints(dpy, win, hints);
  XFree(hints);
  Atom wmDelete = XInternAtom(dpy, "WM_DELETE_WINDOW", False);
  XSetWMProtocols(dpy, win, &wmDelete, 1);
  XSelectInput(dpy, win, KeyPressMask | KeyReleaseMask | StructureNotifyMask | FocusChangeMask | ExposureMask);
  Bool supported = False;
  XkbSetDetectableAutoRepeat(dpy, True, &supported);  // held keys: no fake release/press pairs
  XMapWindow(dpy, win);
  GC gc = XCreateGC(dpy, win, 0, nullptr);

  std::vector<uint8_t> rgba(kFrameBytes);
  std::vector<uint32_t> pixels(static_cast<size_t>(kFrameWidth) * kFrameHeight);
  XImage* image = XCreateImage(dpy, visual, static_cast<unsigned>(depth), ZPixmap, 0,
                               reinterpret_cast<char*>(pixels.data()), kFrameWidth, kFrameHeight, 32, 0);
  const int rs = maskShift(visual->red_mask), gs = maskShift(visual->green_mask), bs = maskShift(visual->blue_mask);

  rooftop::RooftopGame game(options.noDistractors ? rooftop::RenderOptions::none() : rooftop::RenderOptions{});
  game.reset(options.seed);
  bool jumpX = false, jumpC = false, pause = false, running = true;
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  constexpr long kStepNs = 16666667;

  while (running && !g_quit) {
    while (XPending(dpy)) {
      XEvent ev;
      XNextEvent(dpy, &ev);
      switch (ev.type) {
        case KeyPress:
        case KeyRelease: {
          const bool down = ev.type == KeyPress;
          const KeySym sym = XLookupKeysym(&ev.xkey, 0);
          if (sym == XK_x || sym == XK_X) jumpX = down;
          else if (sym == XK_c || sym == XK_C) jumpC = down;
          else if (sym == XK_p || sym == XK_P) pause = down;
          else if (sym == XK_Escape && down) running = false;
          break;
        }
        case MapNotify: XSetInputFocus(dpy, win, RevertToParent, CurrentTime); break;
        case FocusOut: jumpX = jumpC = pause = false; break;  // never leave a key held
        case ClientMessage:
          if (static_cast<Atom>(ev.xclient.data.l[0]) == wmDelete) running = false;
          break;
        case DestroyNotify: running = false; break;
        default: break;
      }
    }
    if (!running || g_quit) break;

    const uint64_t seedBefore = game.seed();
    game.step(GameKeys{jumpX || jumpC, pause});
    if (options.verbose) {
      const auto& w = game.world();
      if (game.seed() != seedBefore) std::fprintf(stderr, "rooftop: restart seed=%llu\n", static_cast<unsigned long long>(game.seed()));
      else if (game.lastEvents().jumped) std::fprintf(stderr, "rooftop: jump frame=%lld x=%.1f\n", static_cast<long long>(w.frame()), w.runner().x);
      if (game.lastEvents().died) std::fprintf(stderr, "rooftop: died cause=%s distance=%dm\n", rooftop::toString(w.runner().cause), w.distanceM());
    }
    game.render(rgba);
    for (size_t i = 0; i < pixels.size(); ++i) {
      const uint8_t* p = &rgba[i * 4];
      pixels[i] = (static_cast<uint32_t>(p[0]) << rs) | (static_cast<uint32_t>(p[1]) << gs) | (static_cast<uint32_t>(p[2]) << bs);
    }
    XPutImage(dpy, win, gc, image, 0, 0, 0, 0, kFrameWidth, kFrameHeight);
    XFlush(dpy);

    next.tv_nsec += kStepNs;
    if (next.tv_nsec >= 1000000000L) { next.tv_nsec -= 1000000000L; ++next.tv_sec; }
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    const double behind = static_cast<double>(now.tv_sec - next.tv_sec) + static_cast<double>(now.tv_nsec - next.tv_nsec) * 1e-9;
    if (behind > 0.1) next = now;  // fell far behind (suspended): do not race to catch up
    else clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
  }

  image->data = nullptr;  // the pixels belong to the vector
  XDestroyImage(image);
  XFreeGC(dpy, gc);
  XDestroyWindow(dpy, win);
  XCloseDisplay(dpy);
  if (options.verbose) std::fprintf(stderr, "rooftop: exit\n");
  return 0;
}
