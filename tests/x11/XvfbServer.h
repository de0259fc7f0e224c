// Test fixtures for the x11 suites: a private Xvfb server per test case (started with -displayfd, so
// no fixed display number and no race with its start-up) and a test window drawing known pixels.
#pragma once

#include <X11/Xatom.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <X11/extensions/XTest.h>
#undef Status  // Xlib's macro; clashes with core::Status
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::test {

class XvfbServer {
 public:
  XvfbServer() {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe");
    m_pid = fork();
    if (m_pid == 0) {
      close(fds[0]);
      const std::string fd = std::to_string(fds[1]);
      const int devnull = open("/dev/null", O_WRONLY);
      dup2(devnull, 1);
      dup2(devnull, 2);
      execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "1280x800x24", "-nolisten", "tcp",
             "-noreset", static_cast<char*>(nullptr));
      _exit(127);
    }
    close(fds[1]);
    std::string number;
    char c;
    while (read(fds[0], &c, 1) == 1 && c != '\n') number += c;
    close(fds[0]);
    if (number.empty()) throw std::runtime_error("Xvfb did not start (is the xvfb package installed?)");
    m_name = ":" + number;
    setenv("DISPLAY", m_name.c_str(), 1);
  }
  ~XvfbServer() { stop(); }
  XvfbServer(const XvfbServer&) = delete;
  XvfbServer& operator=(const XvfbServer&) = delete;

  // SIGKILL simulates a crashed server: clients get no DestroyNotify/FocusOut first, only a dead socket.
  void stop(int signal = SIGTERM) {
    if (m_pid <= 0) return;
    kill(m_pid, signal);
    waitpid(m_pid, nullptr, 0);
    m_pid = -1;
  }
  const std::string& name() const { return m_name; }

 private:
  pid_t m_pid = -1;
  std::string m_name;
};

// The known pattern: pixel (x, y) of a window whose drawing started at phase p.
inline uint32_t patternPixel(int x, int y, int phase) {  // 0x00RRGGBB
  const auto r = static_cast<uint32_t>((x * 7 + phase) & 255), g = static_cast<uint32_t>((y * 13) & 255),
             b = static_cast<uint32_t>((x ^ y) & 255);
  return (r << 16) | (g << 8) | b;
}

// A top-level window with a title, mapped, focused on request, drawing patternPixel.
class TestWindow {
 public:
  TestWindow(const std::string& title, int x, int y, int width, int height) : m_w(width), m_h(height) {
    m_d = XOpenDisplay(nullptr);
    if (!m_d) throw std::runtime_error("cannot open test display");
    XSetWindowAttributes a{};
    a.override_redirect = False;
    a.event_mask = StructureNotifyMask | KeyPressMask | KeyReleaseMask | FocusChangeMask;
    m_win = XCreateWindow(m_d, DefaultRootWindow(m_d), x, y, static_cast<unsigned>(width),
                          static_cast<unsigned>(height), 0, 24, InputOutput, CopyFromParent, CWEventMask, &a);
    XStoreName(m_d, m_win, title.c_str());
    XChangeProperty(m_d, m_win, XInternAtom(m_d, "_NET_WM_NAME", False), XInternAtom(m_d, "UTF8_STRING", False), 8,
                    PropModeReplace, reinterpret_cast<const unsigned char*>(title.data()), static_cast<int>(title.size()));
    XMapWindow(m_d, m_win);
    for (XEvent e;;) {
      XNextEvent(m_d, &e);
      if (e.type == MapNotify) break;
    }
    draw(0);
  }
  ~TestWindow() {
    if (m_win) XDestroyWindow(m_d, m_win);
    XCloseDisplay(m_d);
  }
  TestWindow(const TestWindow&) = delete;
  TestWindow& operator=(const TestWindow&) = delete;

  void draw(int phase) {
    m_phase = phase;
    std::vector<uint32_t> px(static_cast<size_t>(m_w) * static_cast<size_t>(m_h));
    for (int y = 0; y < m_h; ++y)
      for (int x = 0; x < m_w; ++x) px[static_cast<size_t>(y * m_w + x)] = patternPixel(x, y, phase);
    XImage* img = XCreateImage(m_d, DefaultVisual(m_d, 0), 24, ZPixmap, 0, reinterpret_cast<char*>(px.data()),
                               static_cast<unsigned>(m_w), static_cast<unsigned>(m_h), 32, 0);
    XPutImage(m_d, m_win, DefaultGC(m_d, 0), img, 0, 0, 0, 0, static_cast<unsigned>(m_w), static_cast<unsigned>(m_h));
    img->data = nullptr;  // owned by px
    XDestroyImage(img);
    XSync(m_d, False);
  }
  void move(int x, int y) { XMoveWindow(m_d, m_win, x, y); XSync(m_d, False); }
  void resize(int w, int h) {
    m_w = w;
    m_h = h;
    XResizeWindow(m_d, m_win, static_cast<unsigned>(w), static_cast<unsigned>(h));
    XSync(m_d, False);
    draw(m_phase);
  }
  void focus() { XSetInputFocus(m_d, m_win, RevertToNone, CurrentTime); XSync(m_d, False); }
  void destroy() { XDestroyWindow(m_d, m_win); XSync(m_d, False); m_win = 0; }

  // Counts KeyPress/KeyRelease events received so far.
  void drainEvents() {
    XSync(m_d, False);
    while (XPending(m_d) > 0) {
      XEvent e;
      XNextEvent(m_d, &e);
      if (e.type == KeyPress) ++m_presses;
      if (e.type == KeyRelease) ++m_releases;
    }
  }
  int presses() { drainEvents(); return m_presses; }
  int releases() { drainEvents(); return m_releases; }

  // Whether the X server has `keysym`'s key down right now (XQueryKeymap).
  bool keyDown(unsigned long keysym) {
    char keys[32];
    XQueryKeymap(m_d, keys);
    const KeyCode kc = XKeysymToKeycode(m_d, keysym);
    return (keys[kc / 8] >> (kc % 8)) & 1;
  }

  Display* display() const { return m_d; }
  Window id() const { return m_win; }
  int width() const { return m_w; }
  int height() const { return m_h; }
  int phase() const { return m_phase; }

 private:
  Display* m_d = nullptr;
  Window m_win = 0;
  int m_w, m_h, m_phase = 0;
  int m_presses = 0, m_releases = 0;
};

}  // namespace saccade::test
