// Process-wide key release guard (KeyGuard.h).
#include "input/KeyGuard.h"

#include <X11/Xlib.h>
#include <X11/extensions/XTest.h>
#undef Status  // Xlib's macro; core::Status is meant below
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <mutex>
#include <optional>
#include <thread>

#include "capture/X11Connection.h"
#include "core/Log.h"

namespace saccade::input {
namespace {

constexpr int kCrashSignals[] = {SIGSEGV, SIGABRT, SIGBUS, SIGFPE, SIGILL};
constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

std::atomic<uint64_t> g_down[4];         // bit k: keycode k is held down by this process
std::atomic<bool> g_cooperative{false};
std::atomic<int> g_stopSignal{0};
std::atomic<int> g_releasedGeneration{0};  // bumped by the guard thread after each release
std::atomic<bool> g_refusePresses{false};  // set by the first signal or by exit(): no new key-downs
std::atomic<int> g_pressesInFlight{0};
std::atomic<int> g_generationAtFirstSignal{-1};
std::atomic<int64_t> g_firstSignalNs{0};  // CLOCK_MONOTONIC of the first stop signal
// A stop signal this soon after the first one is the same request delivered twice, not a second
// Ctrl-C: `timeout`, `kill 0` and supervisors signal the process and then its whole group.
constexpr int64_t kDuplicateSignalNs = 100'000'000;
int g_pipe[2] = {-1, -1};

std::mutex g_mutex;  // guards the emergency connection and the display name
std::optional<capture::X11Connection> g_conn;
std::string g_display;

bool anyDown() {
  for (auto& w : g_down)
    if (w.load(std::memory_order_relaxed)) return true;
  return false;
}

// Waits (bounded) until no sink is between beginPress() and endPress().
void waitForPressesInFlight() {
  for (int i = 0; i < 500 && g_pressesInFlight.load() != 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

// Releases every noted keycode; opens a fresh connection when the old one is gone.
void releaseAllLocked() {
  if (!anyDown()) return;
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (!g_conn || g_conn->broken()) {
      g_conn.reset();
      auto c = capture::X11Connection::open(g_display);
      if (!c) return;  // the server is gone: so are its pressed keys
      g_conn.emplace(std::move(c.value()));
    }
    Display* d = g_conn->display();
    for (int kc = 0; kc < 256; ++kc)
      if (g_down[kc / 64].load() & (uint64_t{1} << (kc % 64)))
        XTestFakeKeyEvent(d, static_cast<unsigned>(kc), False, CurrentTime);
    XSync(d, False);
    if (!g_conn->broken()) {
      for (auto& w : g_down) w.store(0);
      return;
    }
  }
}

const char* signalName(int sig) {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "a fatal signal";
  }
}

bool isCrash(int sig) {
  for (int s : kCrashSignals)
    if (s == sig) return true;
  return false;
}

// Async-signal-safe: only write(), atomics, nanosleep, signal(), raise().
void onSignal(int sig) {
  const int saved = errno;
  g_refusePresses.store(true);
  if (isCrash(sig)) {
    if (anyDown()) {
      const int gen = g_releasedGeneration.load();
      const int msg = sig;
      if (write(g_pipe[1], &msg, sizeof msg) == sizeof msg)
        for (int i = 0; i < 200 && g_releasedGeneration.load() == gen; ++i) {
          timespec ts{0, 5'000'000};
          nanosleep(&ts, nullptr);
        }
    }
    signal(sig, SIG_DFL);
    raise(sig);
    return;
  }
  int unset = -1;  // the release generation before the first stop signal (set before the flag below)
  g_generationAtFirstSignal.compare_exchange_strong(unset, g_releasedGeneration.load());
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);  // async-signal-safe
  const int64_t nowNs = int64_t(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
  int64_t unsetNs = 0;
  g_firstSignalNs.compare_exchange_strong(unsetNs, nowNs);
  int none = 0;
  if (!g_stopSignal.compare_exchange_strong(none, sig)) {
    if (none == sig && nowNs - g_firstSignalNs.load() < kDuplicateSignalNs) {  // the same request again
      errno = saved;
      return;
    }
    // a second Ctrl-C: die once the first release is done
    for (int i = 0; i < 200 && g_releasedGeneration.load() == g_generationAtFirstSignal.load(); ++i) {
      timespec ts{0, 5'000'000};
      nanosleep(&ts, nullptr);
    }
    signal(sig, SIG_DFL);
    raise(sig);
  }
  const int msg = sig;
  if (write(g_pipe[1], &msg, sizeof msg) < 0) {}
  errno = saved;
}

void guardThread() {
  for (;;) {
    int msg = 0;
    const ssize_t n = read(g_pipe[0], &msg, sizeof msg);
    if (n < 0 && errno == EINTR) continue;
    if (n != sizeof msg) return;
    if (msg > 0) waitForPressesInFlight();
    {
      std::lock_guard lock(g_mutex);
      releaseAllLocked();
    }
    g_releasedGeneration.fetch_add(1);
    if (msg <= 0 || isCrash(msg)) continue;  // a crash handler re-raises itself
    if (!g_cooperative.load()) {
      signal(msg, SIG_DFL);
      kill(getpid(), msg);
    }
  }
}

void atExitRelease() {
  g_refusePresses.store(true);
  waitForPressesInFlight();
  KeyGuard::emergencyReleaseNow();
}

}  // namespace

void KeyGuard::install(const std::string& display) {
  static std::once_flag once;
  std::call_once(once, [&] {
    {
      std::lock_guard lock(g_mutex);
      g_display = display;
      if (auto c = capture::X11Connection::open(display)) g_conn.emplace(std::move(c.value()));
    }
    if (pipe2(g_pipe, O_CLOEXEC) != 0) {
      core::logWarn("key guard: no self-pipe (", std::strerror(errno), "): signals will not release keys");
      return;
    }
    std::thread(guardThread).detach();
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    for (int s : kStopSignals) sigaction(s, &sa, nullptr);
    for (int s : kCrashSignals) sigaction(s, &sa, nullptr);
    std::atexit(atExitRelease);
  });
}

void KeyGuard::setCooperative(bool cooperative) { g_cooperative.store(cooperative); }
bool KeyGuard::stopRequested() { return g_stopSignal.load() != 0; }
std::string KeyGuard::stopReason() {
  const int sig = g_stopSignal.load();
  return sig ? std::string(signalName(sig)) + " received" : std::string();
}

bool KeyGuard::beginPress() {
  g_pressesInFlight.fetch_add(1);
  if (!g_refusePresses.load()) return true;
  g_pressesInFlight.fetch_sub(1);
  return false;
}
void KeyGuard::endPress() { g_pressesInFlight.fetch_sub(1); }

void KeyGuard::noteDown(int keycode) { g_down[keycode / 64].fetch_or(uint64_t{1} << (keycode % 64)); }
void KeyGuard::noteUp(int keycode) { g_down[keycode / 64].fetch_and(~(uint64_t{1} << (keycode % 64))); }

void KeyGuard::requestEmergencyRelease() {
  const int msg = 0;
  if (g_pipe[1] >= 0 && write(g_pipe[1], &msg, sizeof msg) < 0) {}
}

void KeyGuard::emergencyReleaseNow() {
  std::lock_guard lock(g_mutex);
  releaseAllLocked();
}

}  // namespace saccade::input
