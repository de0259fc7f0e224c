// XTest key sink with focus, panic-key and timer threads (XTestKeySink.h).
#include "input/XTestKeySink.h"

#include <X11/Xlib.h>
#include <X11/extensions/XTest.h>
#undef Status  // Xlib's macro; core::Status is meant below
#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>
#include <vector>

#include "capture/X11Connection.h"
#include "core/Clock.h"
#include "core/Log.h"
#include "input/KeyGuard.h"

namespace saccade::input {

using capture::X11Connection;
using capture::X11ErrorTrap;
using core::ErrorCode;
using core::makeError;

struct XTestKeySink::State {
  X11Connection conn;
  XTestOptions options;
  Window target = 0;
  KeyCode keycodes[core::kKeyCount] = {};
  KeyCode panicKeycode = 0;
  const XTestKeySink* owner = nullptr;

  mutable std::mutex mutex;  // the Display and everything below
  bool down[core::kKeyCount] = {};
  int64_t deadline[core::kKeyCount] = {};  // 0: no timed release pending
  bool stopped = false;
  bool focusHeld = false;  // the last focus query found it on the target, and no FocusOut came since
  std::string reason;
  HoldTiming timing;
  std::vector<core::KeyEvent> pending;  // events to report once the lock is released

  int wakeFd = -1;
  std::atomic<bool> quit{false};
  std::thread thread;

  explicit State(X11Connection c) : conn(std::move(c)) {}
  Display* d() const { return conn.display(); }

  void wake() const {
    const uint64_t one = 1;
    if (write(wakeFd, &one, sizeof one) < 0) {}
  }

  // Whether the target (or a descendant of it) has the input focus: asks the server (round trips).
  // Sets focusHeld when the focus itself is on the target or a descendant. Locked.
  bool hasFocus() {
    focusHeld = false;
    X11ErrorTrap trap(d());
    Window focus = 0;
    int revert = 0;
    XGetInputFocus(d(), &focus, &revert);
    const bool pointerRoot = focus == PointerRoot;
    if (pointerRoot) {  // keys go to the window under the pointer
      Window root = 0, child = 0;
      int rx, ry, wx, wy;
      unsigned int mask;
      if (!XQueryPointer(d(), DefaultRootWindow(d()), &root, &child, &rx, &ry, &wx, &wy, &mask)) return false;
      focus = child;
    }
    for (Window w = focus; w != 0 && trap.code() == 0;) {
      if (w == target) {
        focusHeld = !pointerRoot;  // under PointerRoot a pointer move changes the focus: ask each time
        return true;
      }
      Window root = 0, parent = 0, *children = nullptr;
      unsigned int n = 0;
      if (!XQueryTree(d(), w, &root, &parent, &children, &n)) return false;
      if (children) XFree(children);
      if (w == root) return false;
      w = parent;
    }
    return false;
  }

  // Sends one key event and waits until the server has processed it. Locked. A key-down is refused
  // (false) once the KeyGuard began releasing for a signal or exit().
  bool send(core::Key key, bool isDown, int64_t now) {
    const KeyCode kc = keycodes[static_cast<size_t>(key)];
    if (isDown) {
      if (!KeyGuard::beginPress()) return false;
      KeyGuard::noteDown(kc);  // noted first: a signal in between still releases it
    }
    XTestFakeKeyEvent(d(), kc, isDown ? True : False, CurrentTime);
    XSync(d(), False);  // the guard releases only after this returns (endPress)
    if (isDown) KeyGuard::endPress();
    if (!isDown && !conn.broken()) KeyGuard::noteUp(kc);
    down[static_cast<size_t>(key)] = isDown;
    if (!isDown) deadline[static_cast<size_t>(key)] = 0;
    pending.push_back({now, key, isDown});
    return true;
  }

  void releaseAllLocked() {
    for (int k = 0; k < core::kKeyCount; ++k)
      if (down[k]) send(static_cast<core::Key>(k), false, core::monotonicNs());
    if (conn.broken()) KeyGuard::requestEmergencyRelease();
  }

  void stop(std::string why) {  // locked
    if (conn.broken()) why = "lost the connection to X display " + conn.name();  // the root cause wins
    if (!stopped) {
      stopped = true;
      reason = std::move(why);
      core::logWarn("autopilot stopped: ", reason, "; keys released");
    }
    releaseAllLocked();
  }

  // Handles the events the server has already sent (no round trip: XPending reads what is on the
  // socket): the panic key, the target's destruction, and focus loss (FocusOut on the target or,
  // as a virtual event, on an ancestor of the focus), which clears focusHeld. Returns whether the
  // focus may have moved. Locked.
  bool handleEvents() {
    bool focusOut = false;
    while (!conn.broken() && XPending(d()) > 0) {
      XEvent e;
      XNextEvent(d(), &e);
      if (e.type == KeyPress && e.xkey.keycode == panicKeycode) stop("panic key " + options.panicKey + " pressed");
      if (e.type == FocusOut && e.xfocus.mode != NotifyGrab && e.xfocus.mode != NotifyUngrab) focusOut = true;
      if (e.type == DestroyNotify && e.xdestroywindow.window == target) stop("target window " + capture::hexId(target) + " was closed");
    }
    if (focusOut) focusHeld = false;
    return focusOut;
  }

  // Refuses a press unless the sink is live and the target has focus. The focus is asked of the
  // server only when it is not known to be held: a query found it on the target and no FocusOut
  // has arrived since (the events already on the socket are read first). The window in which a key
  // could reach a window that just took the focus is the same as with a query per press: one event
  // in flight. Locked.
  core::Status checkPress(core::Key key) {
    if (KeyGuard::stopRequested() && !stopped) stop(KeyGuard::stopReason());
    if (conn.broken() && !stopped) stop("lost the connection to X display " + conn.name());
    if (!stopped) handleEvents();
    if (stopped) return makeError(ErrorCode::Runtime, "autopilot stopped: " + reason);
    if (!keycodes[static_cast<size_t>(key)])
      return makeError(ErrorCode::BadInput, "no key is mapped to " + std::string(core::keyName(key)) + " in this game's keymap");
    if (!focusHeld && !hasFocus()) {
      stop("target window " + capture::hexId(target) + " does not have the input focus");
      return makeError(ErrorCode::Runtime, "autopilot stopped: " + reason);
    }
    return {};
  }

  // A key-down the KeyGuard refused: the process is stopping.
  core::Status refused() {
    stop(KeyGuard::stopRequested() ? KeyGuard::stopReason() : std::string("the process is exiting"));
    return makeError(ErrorCode::Runtime, "autopilot stopped: " + reason);
  }

  void flushEvents(std::unique_lock<std::mutex>& lock) {
    std::vector<core::KeyEvent> events;
    events.swap(pending);
    if (XQLength(d()) > 0) wake();  // events read by our round trips: the timer thread handles them
    lock.unlock();
    for (const auto& e : events) owner->emit(e);
  }

  // The timer/watch thread: timed releases, panic key, focus loss, lost connection.
  void run() {
    const int xfd = ConnectionNumber(d());
    while (!quit.load()) {
      int64_t next = core::monotonicNs() + options.focusPollNs;
      {
        std::lock_guard lock(mutex);
        for (int64_t t : deadline)
          if (t) next = std::min(next, t);
      }
      const int64_t waitNs = std::max<int64_t>(0, next - core::monotonicNs());
      pollfd fds[2] = {{xfd, POLLIN, 0}, {wakeFd, POLLIN, 0}};
      const timespec ts{static_cast<time_t>(waitNs / 1'000'000'000), static_cast<long>(waitNs % 1'000'000'000)};
      ppoll(fds, 2, &ts, nullptr);
      if (fds[1].revents & POLLIN) {
        uint64_t v;
        if (read(wakeFd, &v, sizeof v) < 0) {}
      }
      std::unique_lock lock(mutex);
      const int64_t now = core::monotonicNs();
      for (int k = 0; k < core::kKeyCount; ++k)
        if (deadline[k] && deadline[k] <= now) {
          const int64_t late = now - deadline[k];
          timing.count++;
          timing.sumLateNs += late;
          timing.maxLateNs = std::max(timing.maxLateNs, late);
          send(static_cast<core::Key>(k), false, now);
        }
      const bool periodic = (fds[0].revents & POLLIN) == 0;
      const bool checkFocus = handleEvents() || periodic;
      if (!conn.broken() && KeyGuard::stopRequested()) stop(KeyGuard::stopReason());
      if (!conn.broken() && checkFocus && !stopped && !hasFocus())
        stop("target window " + capture::hexId(target) + " lost the input focus");
      if (conn.broken()) {
        stop("lost the connection");
        quit.store(true);
      }
      flushEvents(lock);
    }
  }
};

XTestKeySink::XTestKeySink(std::unique_ptr<State> state) : m_state(std::move(state)) { m_state->owner = this; }

core::Result<std::unique_ptr<XTestKeySink>> XTestKeySink::create(const Keymap& keymap, const XTestOptions& options) {
  auto conn = X11Connection::open(options.display);
  if (!conn) return conn.error();
  auto s = std::make_unique<State>(std::move(conn.value()));
  s->options = options;
  s->target = options.targetWindow;
  Display* d = s->d();
  int ev = 0, err = 0, major = 0, minor = 0;
  if (!XTestQueryExtension(d, &ev, &err, &major, &minor))
    return makeError(ErrorCode::NoDevice, "X display " + s->conn.name() + " has no XTEST extension: cannot send keys");
  for (int k = 0; k < core::kKeyCount; ++k) {
    const std::string& name = keymap.keysyms[static_cast<size_t>(k)];
    if (name.empty()) continue;
    const KeySym sym = XStringToKeysym(name.c_str());
    const KeyCode kc = sym == NoSymbol ? 0 : XKeysymToKeycode(d, sym);
    if (!kc)
      return makeError(ErrorCode::BadInput, "keymap " + keymap.game + ": keysym '" + name + "' for " +
                                                std::string(core::keyName(static_cast<core::Key>(k))) +
                                                " is not on this keyboard");
    s->keycodes[k] = kc;
  }
  {
    X11ErrorTrap trap(d);
    XSelectInput(d, s->target, FocusChangeMask | StructureNotifyMask);
    if (!s->target || trap.sync() != 0)
      return makeError(ErrorCode::BadInput, "no target window " + capture::hexId(s->target) + " on display " + s->conn.name());
  }
  if (!options.panicKey.empty()) {
    const KeySym sym = XStringToKeysym(options.panicKey.c_str());
    s->panicKeycode = sym == NoSymbol ? 0 : XKeysymToKeycode(d, sym);
    if (!s->panicKeycode)
      return makeError(ErrorCode::BadInput, "panic key '" + options.panicKey + "' is not a key on this keyboard");
    X11ErrorTrap trap(d);
    XGrabKey(d, s->panicKeycode, AnyModifier, DefaultRootWindow(d), False, GrabModeAsync, GrabModeAsync);
    if (trap.sync() != 0) {
      core::logWarn("panic key ", options.panicKey, " is grabbed by another program: no panic key this run");
      s->panicKeycode = 0;
    }
  }
  KeyGuard::install(s->conn.name());
  s->wakeFd = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  auto sink = std::unique_ptr<XTestKeySink>(new XTestKeySink(std::move(s)));
  sink->m_state->thread = std::thread([st = sink->m_state.get()] { st->run(); });
  return sink;
}

XTestKeySink::~XTestKeySink() {
  State& s = *m_state;
  s.quit.store(true);
  s.wake();
  if (s.thread.joinable()) s.thread.join();
  {
    std::unique_lock lock(s.mutex);
    s.releaseAllLocked();
    if (s.panicKeycode && !s.conn.broken()) {
      XUngrabKey(s.d(), s.panicKeycode, AnyModifier, DefaultRootWindow(s.d()));
      XSync(s.d(), False);
    }
    s.flushEvents(lock);
  }
  close(s.wakeFd);
}

core::Status XTestKeySink::press(core::Key key) {
  std::unique_lock lock(m_state->mutex);
  auto st = m_state->checkPress(key);
  if (st && !m_state->down[static_cast<size_t>(key)] && !m_state->send(key, true, core::monotonicNs()))
    st = m_state->refused();
  if (st) m_state->deadline[static_cast<size_t>(key)] = 0;  // a plain press cancels a pending timed release
  m_state->flushEvents(lock);
  return st;
}

core::Status XTestKeySink::release(core::Key key) {
  std::unique_lock lock(m_state->mutex);
  if (m_state->down[static_cast<size_t>(key)]) m_state->send(key, false, core::monotonicNs());
  m_state->flushEvents(lock);
  return {};
}

core::Status XTestKeySink::hold(core::Key key, int64_t durationNs) {
  std::unique_lock lock(m_state->mutex);
  auto st = m_state->checkPress(key);
  if (st) {
    const int64_t now = core::monotonicNs();
    if (!m_state->down[static_cast<size_t>(key)] && !m_state->send(key, true, now)) {
      st = m_state->refused();
    } else {
      m_state->deadline[static_cast<size_t>(key)] = now + std::max<int64_t>(durationNs, 1);
      m_state->wake();
    }
  }
  m_state->flushEvents(lock);
  return st;
}

void XTestKeySink::releaseAll() {
  std::unique_lock lock(m_state->mutex);
  m_state->releaseAllLocked();
  m_state->flushEvents(lock);
}

bool XTestKeySink::isDown(core::Key key) const {
  std::lock_guard lock(m_state->mutex);
  return m_state->down[static_cast<size_t>(key)];
}

bool XTestKeySink::autopilotStopped() const {
  std::lock_guard lock(m_state->mutex);
  return m_state->stopped || KeyGuard::stopRequested();
}

std::string XTestKeySink::stopReason() const {
  std::lock_guard lock(m_state->mutex);
  return m_state->stopped ? m_state->reason : KeyGuard::stopReason();
}

core::Status XTestKeySink::resume() {
  std::unique_lock lock(m_state->mutex);
  if (KeyGuard::stopRequested() || m_state->conn.broken())
    return makeError(ErrorCode::Runtime, "cannot resume: " + m_state->reason);
  if (!m_state->hasFocus())
    return makeError(ErrorCode::Runtime, "cannot resume: target window " + capture::hexId(m_state->target) +
                                             " does not have the input focus");
  m_state->stopped = false;
  m_state->reason.clear();
  return {};
}

XTestKeySink::HoldTiming XTestKeySink::holdTiming() const {
  std::lock_guard lock(m_state->mutex);
  return m_state->timing;
}

}  // namespace saccade::input
