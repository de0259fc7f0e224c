// KeySinks under a real (private) Xvfb: keys reach the focused target only; hold() releases on its
// timer (ordering asserted, lateness printed); focus loss, the panic key, the sink's destruction, and
// SIGTERM/SIGINT/SIGSEGV/abort/exit of a process holding a key all leave the key released
// (checked with XQueryKeymap). Also keymap parsing and the null sink.
#include <doctest/doctest.h>

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>

#include "core/Clock.h"
#include "input/XTestKeySink.h"
#include "x11/XvfbServer.h"

using namespace saccade;
using test::TestWindow;
using test::XvfbServer;

namespace {

constexpr unsigned long kXKeysym = 0x78;  // XK_x

input::Keymap testKeymap() {
  return input::Keymap{"test", {"x", "z"}};  // JUMP, DASH (aggregate: GCC 12 -Wrestrict misfires on assignment)
}

std::unique_ptr<input::XTestKeySink> makeSink(const TestWindow& target) {
  auto sink = input::XTestKeySink::create(testKeymap(), {.targetWindow = target.id()});
  REQUIRE_MESSAGE(sink.ok(), (sink.ok() ? "" : sink.error().message));
  return std::move(sink.value());
}

// Waits (bounded, 3 s) until pred() holds; the bound only stops a broken build from hanging.
template <class Pred> bool eventually(Pred pred) {
  for (int i = 0; i < 3000; ++i) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return pred();
}

}  // namespace

TEST_CASE("keymaps: the game assets parse, and bad keymaps are one clear error") {
  auto rooftop = input::Keymap::loadFile(SACCADE_SOURCE_DIR "/assets/keymaps/rooftop.toml");
  REQUIRE(rooftop.ok());
  CHECK(rooftop->game == "rooftop");
  CHECK(rooftop->keysym(core::Key::Jump) == "x");
  CHECK(rooftop->keysym(core::Key::Dash) == "");
  CHECK(rooftop->keysym(core::Key::Restart) == "x");
  auto unicorn = input::Keymap::loadFile(SACCADE_SOURCE_DIR "/assets/keymaps/unicorn.toml");
  REQUIRE(unicorn.ok());
  CHECK(unicorn->keysym(core::Key::Jump) == "z");
  CHECK(unicorn->keysym(core::Key::Dash) == "x");
  auto bad = input::Keymap::parse("[keys]\nJUMPP = \"x\"\n", "bad.toml");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message == "bad.toml:2: unknown action 'JUMPP' (known: JUMP, DASH, RESTART)");
  CHECK_FALSE(input::Keymap::parse("[keys\n", "broken.toml").ok());
  auto missing = input::Keymap::loadFile("/nonexistent.toml");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message == "/nonexistent.toml: cannot open keymap file");
}

TEST_CASE("XTestKeySink refuses bad keymaps, panic keys and targets with one clear error") {
  XvfbServer server;
  TestWindow win("Target", 0, 0, 200, 100);
  auto badKey = input::XTestKeySink::create(input::Keymap{"g", {"NoSuchKeysym", ""}}, {.targetWindow = win.id()});
  REQUIRE_FALSE(badKey.ok());
  CHECK(badKey.error().message == "keymap g: keysym 'NoSuchKeysym' for JUMP is not on this keyboard");
  auto badPanic = input::XTestKeySink::create(testKeymap(), {.targetWindow = win.id(), .panicKey = "Nope"});
  REQUIRE_FALSE(badPanic.ok());
  CHECK(badPanic.error().message == "panic key 'Nope' is not a key on this keyboard");
  auto noTarget = input::XTestKeySink::create(testKeymap(), {.targetWindow = 0x7ffff1});
  REQUIRE_FALSE(noTarget.ok());
  CHECK(noTarget.error().message == "no target window 0x7ffff1 on display " + server.name());
  auto noServer = input::XTestKeySink::create(testKeymap(), {.display = ":987", .targetWindow = win.id()});
  REQUIRE_FALSE(noServer.ok());
  CHECK(noServer.error().message == "cannot open X display ':987'");
  auto unmapped = input::XTestKeySink::create(input::Keymap{"g", {"x", ""}}, {.targetWindow = win.id()});
  REQUIRE(unmapped.ok());
  win.focus();
  auto dash = unmapped.value()->press(core::Key::Dash);
  REQUIRE_FALSE(dash.ok());
  CHECK(dash.error().message == "no key is mapped to DASH in this game's keymap");
}

TEST_CASE("null sink reports presses, releases and holds") {
  input::NullKeySink sink;
  std::vector<core::KeyEvent> events;
  sink.setListener([&](const core::KeyEvent& e) { events.push_back(e); });
  CHECK(sink.press(core::Key::Jump).ok());
  CHECK(sink.isDown(core::Key::Jump));
  sink.releaseAll();
  CHECK(sink.hold(core::Key::Dash, 1000).ok());
  REQUIRE(events.size() == 4);
  CHECK(events[3].tNs - events[2].tNs == 1000);
  CHECK_FALSE(events[3].down);
}

TEST_CASE("a key press reaches the window that has the focus") {
  XvfbServer server;
  TestWindow win("Target", 0, 0, 200, 100);
  win.focus();
  auto sink = makeSink(win);
  REQUIRE(sink->press(core::Key::Jump).ok());
  CHECK(win.keyDown(kXKeysym));
  CHECK(sink->isDown(core::Key::Jump));
  REQUIRE(sink->release(core::Key::Jump).ok());
  CHECK_FALSE(win.keyDown(kXKeysym));
  CHECK(win.presses() == 1);
  CHECK(win.releases() == 1);
  CHECK_FALSE(sink->autopilotStopped());
}

TEST_CASE("no key is sent while the target lacks the focus, and resume needs the focus back") {
  XvfbServer server;
  TestWindow win("Target", 0, 0, 200, 100), other("Terminal", 300, 0, 200, 100);
  other.focus();
  auto sink = makeSink(win);
  auto st = sink->press(core::Key::Jump);
  REQUIRE_FALSE(st.ok());
  CHECK(st.error().message.find("does not have the input focus") != std::string::npos);
  CHECK_FALSE(win.keyDown(kXKeysym));
  CHECK(win.presses() == 0);
  CHECK(other.presses() == 0);
  CHECK(sink->autopilotStopped());
  CHECK_FALSE(sink->hold(core::Key::Jump, 1'000'000).ok());  // stopped stays stopped
  CHECK_FALSE(sink->resume().ok());
  win.focus();
  REQUIRE(sink->resume().ok());
  REQUIRE(sink->press(core::Key::Jump).ok());
  CHECK(win.presses() == 1);
}

TEST_CASE("a press right after the focus moved away is refused, though the last press found the focus") {
  // The sink skips the focus query while it knows the focus is held; a FocusOut already sent by the
  // server must still refuse the next press (whichever of the sink's threads reads it first).
  XvfbServer server;
  TestWindow win("Target", 0, 0, 200, 100), other("Terminal", 300, 0, 200, 100);
  win.focus();
  auto sink = input::XTestKeySink::create(testKeymap(), {.targetWindow = win.id(), .focusPollNs = 60'000'000'000});
  REQUIRE(sink.ok());
  for (int i = 0; i < 3; ++i) {
    REQUIRE(sink.value()->press(core::Key::Jump).ok());
    REQUIRE(sink.value()->release(core::Key::Jump).ok());
  }
  other.focus();  // XSync'd on the test's connection: the FocusOut is on its way to the sink
  const auto st = sink.value()->press(core::Key::Jump);
  REQUIRE_FALSE(st.ok());
  CHECK(st.error().message.find("input focus") != std::string::npos);
  CHECK(other.presses() == 0);
  CHECK(win.presses() == 3);
  CHECK_FALSE(win.keyDown(kXKeysym));
}

TEST_CASE("hold(duration) is released by the sink's timer, not by the next call") {
  XvfbServer server;
  TestWindow win("Target", 0, 0, 200, 100);
  win.focus();
  auto sink = makeSink(win);
  std::mutex mutex;
  std::vector<core::KeyEvent> events;
  sink->setListener([&](const core::KeyEvent& e) {
    std::lock_guard lock(mutex);
    events.push_back(e);
  });
  constexpr int64_t kHoldNs = 30'000'000;
  std::vector<double> lateMs;
  for (int i = 0; i < 10; ++i) {
    REQUIRE(sink->hold(core::Key::Jump, kHoldNs).ok());
    CHECK(win.keyDown(kXKeysym));  // down while held
    REQUIRE(eventually([&] { return !win.keyDown(kXKeysym); }));
    // The listener hears of the release just after the server has it.
    REQUIRE(eventually([&] { std::lock_guard lock(mutex); return events.size() == size_t(2 * (i + 1)); }));
    std::lock_guard lock(mutex);
    const auto& down = events[events.size() - 2];
    const auto& up = events.back();
    CHECK(down.down);
    CHECK_FALSE(up.down);
    CHECK(up.tNs - down.tNs >= kHoldNs);  // never released early
    lateMs.push_back(double(up.tNs - down.tNs - kHoldNs) * 1e-6);
  }
  std::sort(lateMs.begin(), lateMs.end());
  const auto t = sink->holdTiming();
  std::printf("hold 30 ms x10: release late by median %.3f ms, max %.3f ms (timer thread, XSync'd)\n",
              lateMs[lateMs.size() / 2], double(t.maxLateNs) * 1e-6);
  CHECK(t.count == 10);
  CHECK(win.presses() == 10);
  CHECK(win.releases() == 10);
}

TEST_CASE("focus loss while a key is held releases it and stops the autopilot") {
  XvfbServer server;
  TestWindow win("Target", 0, 0, 200, 100), other("Terminal", 300, 0, 200, 100);
  win.focus();
  auto sink = makeSink(win);
  REQUIRE(sink->hold(core::Key::Jump, 60'000'000'000).ok());
  REQUIRE(win.keyDown(kXKeysym));
  other.focus();
  REQUIRE(eventually([&] { return !win.keyDown(kXKeysym); }));
  CHECK(sink->autopilotStopped());
  CHECK(sink->stopReason().find("lost the input focus") != std::string::npos);
  CHECK_FALSE(sink->press(core::Key::Jump).ok());
  CHECK(other.presses() == 0);
}

TEST_CASE("the panic key releases keys and stops the autopilot") {
  XvfbServer server;
  TestWindow win("Target", 0, 0, 200, 100);
  win.focus();
  auto sink = makeSink(win);
  REQUIRE(sink->press(core::Key::Jump).ok());
  REQUIRE(sink->press(core::Key::Dash).ok());
  Display* d = win.display();
  const KeyCode f12 = XKeysymToKeycode(d, 0xffc9);  // XK_F12
  XTestFakeKeyEvent(d, f12, True, CurrentTime);
  XTestFakeKeyEvent(d, f12, False, CurrentTime);
  XSync(d, False);
  REQUIRE(eventually([&] { return sink->autopilotStopped(); }));
  CHECK(sink->stopReason() == "panic key F12 pressed");
  CHECK_FALSE(win.keyDown(kXKeysym));
  CHECK_FALSE(win.keyDown(0x7a));
  CHECK_FALSE(sink->isDown(core::Key::Jump));
}

TEST_CASE("destroying the sink releases every key (normal and error exit paths)") {
  XvfbServer server;
  TestWindow win("Target", 0, 0, 200, 100);
  win.focus();
  auto sink = makeSink(win);
  REQUIRE(sink->press(core::Key::Jump).ok());
  REQUIRE(sink->hold(core::Key::Dash, 60'000'000'000).ok());
  CHECK(win.keyDown(kXKeysym));
  sink.reset();
  CHECK_FALSE(win.keyDown(kXKeysym));
  CHECK_FALSE(win.keyDown(0x7a));
}

TEST_CASE("a process holding a key releases it on SIGTERM, SIGINT (also cooperative), SIGSEGV, abort(), exit()") {
  XvfbServer server;
  TestWindow win("Target", 0, 0, 200, 100);
  win.focus();
  struct Case { const char* mode; int signal; int expectSignal; int expectExit; };
  for (const Case c : {Case{"wait", SIGTERM, SIGTERM, 0}, Case{"wait", SIGINT, SIGINT, 0},
                       Case{"cooperative", SIGTERM, 0, 0}, Case{"segv", 0, SIGSEGV, 0}, Case{"abort", 0, SIGABRT, 0}, Case{"exit", 0, 0, 4}}) {
    CAPTURE(c.mode);
    CAPTURE(c.signal);
    int out[2];
    REQUIRE(pipe(out) == 0);
    const pid_t pid = fork();
    if (pid == 0) {
      dup2(out[1], 1);
      close(out[0]);
      const std::string id = std::to_string(win.id());
      execl(SACCADE_KEYHOLD_CHILD, SACCADE_KEYHOLD_CHILD, id.c_str(), c.mode, static_cast<char*>(nullptr));
      _exit(127);
    }
    close(out[1]);
    std::string line;
    char ch;
    while (read(out[0], &ch, 1) == 1 && ch != '\n') line += ch;
    close(out[0]);
    REQUIRE(line == "down");
    if (c.signal) {
      CHECK(win.keyDown(kXKeysym));
      kill(pid, c.signal);
    }
    int status = 0;
    REQUIRE(waitpid(pid, &status, 0) == pid);
    if (c.expectSignal) {
      REQUIRE(WIFSIGNALED(status));
      CHECK(WTERMSIG(status) == c.expectSignal);
    } else {
      REQUIRE(WIFEXITED(status));
      CHECK(WEXITSTATUS(status) == c.expectExit);
    }
    CHECK_FALSE(win.keyDown(kXKeysym));
  }
}

namespace {
// The socket file descriptors of this process (to find the X connection a sink just opened).
std::set<int> socketFds() {
  std::set<int> fds;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) {
    struct stat st {};
    const int fd = std::stoi(entry.path().filename().string());
    if (fstat(fd, &st) == 0 && S_ISSOCK(st.st_mode)) fds.insert(fd);
  }
  return fds;
}
}  // namespace

TEST_CASE("a sink whose X connection is cut (server alive) stops, and the guard releases its keys") {
  XvfbServer server;
  TestWindow win("Target", 0, 0, 200, 100);
  win.focus();
  makeSink(win).reset();  // the first sink opens the KeyGuard's emergency connection
  const auto before = socketFds();
  auto sink = makeSink(win);
  std::vector<int> opened;
  for (int fd : socketFds())
    if (!before.count(fd)) opened.push_back(fd);
  REQUIRE(opened.size() == 1);  // the sink's own connection
  REQUIRE(sink->press(core::Key::Jump).ok());
  REQUIRE(win.keyDown(kXKeysym));
  shutdown(opened[0], SHUT_RDWR);  // as if the connection died; the server and the key stay
  REQUIRE(eventually([&] { return sink->autopilotStopped(); }));
  CHECK(sink->stopReason().find("lost the connection") != std::string::npos);
  CHECK(eventually([&] { return !win.keyDown(kXKeysym); }));
}

// Last in the file: after a server death, a new XTest connection in the same process crashed in
// libXext (XextFindDisplay; see docs/live.md, known limits). CTest runs each case in its own process.
TEST_CASE("a lost X server stops the autopilot instead of exiting") {
  XvfbServer server;
  auto win = std::make_unique<TestWindow>("Target", 0, 0, 200, 100);
  win->focus();
  auto sink = makeSink(*win);
  REQUIRE(sink->press(core::Key::Jump).ok());
  server.stop(SIGKILL);
  (void)win.release();  // leaked: closing a Display of a dead server would exit via Xlib's default handler
  REQUIRE(eventually([&] { return sink->autopilotStopped(); }));
  CHECK_MESSAGE(sink->stopReason().find("lost the connection") != std::string::npos, sink->stopReason());
  CHECK_FALSE(sink->press(core::Key::Jump).ok());
}
