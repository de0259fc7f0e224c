// X11 connection and error policy (X11Connection.h).
#include "capture/X11Connection.h"

#include <X11/Xlib.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>

#include "core/Log.h"

namespace saccade::capture {

namespace {
thread_local X11ErrorTrap* t_trap = nullptr;
}  // namespace

int x11TrapRecord(Display* display, int code, unsigned char request) {
  for (X11ErrorTrap* t = t_trap; t; t = t->m_outer)
    if (t->m_display == display) {
      if (t->m_code == 0) {
        t->m_code = code;
        t->m_request = request;
      }
      return 1;
    }
  return 0;
}

namespace {

int onXError(Display* display, XErrorEvent* e) {
  if (!x11TrapRecord(display, e->error_code, e->request_code)) {
    char text[128];
    XGetErrorText(display, e->error_code, text, sizeof text);
    core::logDebug("X error outside a trap ignored: ", text, " (request ", int(e->request_code), ")");
  }
  return 0;
}

int onXIoError(Display*) { return 0; }  // the per-display exit handler below decides what happens

void installHandlersOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    XInitThreads();  // capture, key timer and panic threads each own a Display; harmless when default
    XSetErrorHandler(onXError);
    XSetIOErrorHandler(onXIoError);
  });
}

}  // namespace

struct X11Connection::State {
  Display* display = nullptr;
  std::string name;
  std::atomic<bool> broken{false};
};

namespace {
void onIoExit(Display*, void* user) {
  auto* broken = static_cast<std::atomic<bool>*>(user);
  broken->store(true);  // returning (instead of exit()) leaves the Display unusable but the process alive
}
}  // namespace

X11Connection::X11Connection(std::unique_ptr<State> state) : m_state(std::move(state)) {}
X11Connection::X11Connection(X11Connection&&) noexcept = default;
X11Connection& X11Connection::operator=(X11Connection&&) noexcept = default;

X11Connection::~X11Connection() {
  // A broken Display is leaked, not closed: XCloseDisplay after an I/O error runs extension close
  // hooks on a dead connection and crashed (libXext 1.3.4) when two threads did it at once.
  if (m_state && m_state->display && !m_state->broken.load()) XCloseDisplay(m_state->display);
}

core::Result<X11Connection> X11Connection::open(const std::string& displayName) {
  installHandlersOnce();
  const char* env = std::getenv("DISPLAY");
  const std::string name = !displayName.empty() ? displayName : env ? env : "";
  if (name.empty())
    return core::makeError(core::ErrorCode::NoDevice, "no X display: DISPLAY is not set (use --display or run under X)");
  Display* d = XOpenDisplay(name.c_str());
  if (!d) return core::makeError(core::ErrorCode::NoDevice, "cannot open X display '" + name + "'");
  auto state = std::make_unique<State>();
  state->display = d;
  state->name = name;
  XSetIOErrorExitHandler(d, onIoExit, &state->broken);
  return X11Connection(std::move(state));
}

Display* X11Connection::display() const { return m_state->display; }
void X11Connection::sync() const {
  if (!broken()) XSync(m_state->display, False);
}
bool X11Connection::broken() const { return m_state->broken.load(); }
const std::string& X11Connection::name() const { return m_state->name; }

X11ErrorTrap::X11ErrorTrap(Display* display) : m_display(display), m_outer(t_trap) { t_trap = this; }
X11ErrorTrap::~X11ErrorTrap() { t_trap = m_outer; }

int X11ErrorTrap::sync() {
  XSync(m_display, False);
  return m_code;
}

std::string X11ErrorTrap::text() const {
  if (m_code == 0) return "no error";
  char text[128];
  XGetErrorText(m_display, m_code, text, sizeof text);
  return text;
}

std::string hexId(unsigned long id) {
  char text[32];
  std::snprintf(text, sizeof text, "0x%lx", id);
  return text;
}

}  // namespace saccade::capture
