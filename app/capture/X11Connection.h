// X11Connection: an RAII Xlib Display with Saccade's error policy, shared by capture
// (X11WindowSource) and input (XTestKeySink). Protocol errors are trapped per thread and returned as
// values (Xlib's default handler would exit the process); a lost connection marks the connection
// broken() instead of exiting (XSetIOErrorExitHandler, libX11 >= 1.7).
#pragma once

#include <memory>
#include <string>

#include "core/Result.h"

typedef struct _XDisplay Display;  // NOLINT: Xlib's own spelling; keeps Xlib.h out of this header

namespace saccade::capture {

class X11Connection {
 public:
  // displayName "" means $DISPLAY. NoDevice error (exit 2) when the server cannot be reached.
  static core::Result<X11Connection> open(const std::string& displayName);
  X11Connection(X11Connection&&) noexcept;
  X11Connection& operator=(X11Connection&&) noexcept;
  ~X11Connection();

  Display* display() const;
  // True once Xlib reported an I/O error (server gone, connection killed); the Display must then
  // only be closed. Thread-safe.
  bool broken() const;
  const std::string& name() const;  // the display name actually used (":99")
  // One round trip (XSync) for callers that include no Xlib header (benchmarks).
  void sync() const;

 private:
  struct State;
  explicit X11Connection(std::unique_ptr<State> state);
  std::unique_ptr<State> m_state;
};

// Records the first X protocol error raised on `display` by this thread while the trap lives.
// Use around requests whose failure is expected (a window that may have closed).
class X11ErrorTrap {
 public:
  explicit X11ErrorTrap(Display* display);
  ~X11ErrorTrap();
  X11ErrorTrap(const X11ErrorTrap&) = delete;
  X11ErrorTrap& operator=(const X11ErrorTrap&) = delete;

  // XSync, then the first error code seen (0: none). For requests without a reply.
  int sync();
  // The first error code seen so far (0: none); enough after a request that waits for its reply.
  int code() const { return m_code; }
  unsigned char requestCode() const { return m_request; }
  std::string text() const;  // "BadWindow (invalid Window parameter)"

 private:
  friend int x11TrapRecord(Display*, int, unsigned char);
  Display* m_display;
  X11ErrorTrap* m_outer;
  int m_code = 0;
  unsigned char m_request = 0;
};

// "0x400001" for window ids in messages.
std::string hexId(unsigned long id);

}  // namespace saccade::capture
