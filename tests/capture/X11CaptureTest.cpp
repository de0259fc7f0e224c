// X11WindowSource under a real (private) Xvfb: pixel-exact capture on the XShm and XGetImage paths,
// by title, id and rectangle; following moves and resizes; clean ends on close and on a lost server;
// clear errors for unknown windows and unreachable displays. Capture timings are printed.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <thread>

#include <unistd.h>

#include "capture/RecordingSource.h"
#include "capture/X11WindowSource.h"
#include "record/RecordingWriter.h"
#include "core/Clock.h"
#include "x11/XvfbServer.h"

using namespace saccade;
using test::TestWindow;
using test::XvfbServer;

namespace {

// Counts pixels of `f` differing from the window's pattern (alpha must be 255).
long mismatches(const core::Frame& f, const TestWindow& w) {
  long bad = 0;
  if (f.width != w.width() || f.height != w.height()) return -1;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) {
      const uint8_t* p = &f.rgba[(static_cast<size_t>(y) * static_cast<size_t>(f.width) + static_cast<size_t>(x)) * 4];
      const uint32_t want = test::patternPixel(x, y, w.phase());
      bad += p[0] != ((want >> 16) & 255) || p[1] != ((want >> 8) & 255) || p[2] != (want & 255) || p[3] != 255;
    }
  return bad;
}

std::unique_ptr<capture::X11WindowSource> openByName(const std::string& name, bool shm) {
  capture::CaptureTarget t;
  t.windowName = name;
  auto src = capture::X11WindowSource::open(t, {.useShm = shm});
  REQUIRE_MESSAGE(src.ok(), (src.ok() ? "" : src.error().message));
  return std::move(src.value());
}

// Captures until the frame has the window's size (configure events are asynchronous).
core::Frame captureSized(capture::FrameSource& src, const TestWindow& w) {
  core::Frame f;
  for (int i = 0; i < 200; ++i) {
    auto r = src.next(f);
    if (r.ok() && r.value() && f.width == w.width() && f.height == w.height()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return f;
}

}  // namespace

TEST_CASE("capture matches the drawn pixels exactly, XShm and XGetImage, by title, id and rectangle") {
  XvfbServer server;
  TestWindow win("Saccade Test Game - level 1", 50, 60, 320, 120);
  for (bool shm : {true, false}) {
    CAPTURE(shm);
    auto src = openByName("Test Game", shm);
    CHECK(src->usingShm() == shm);
    CHECK(src->windowId() == win.id());
    core::Frame f;
    auto r = src->next(f);
    REQUIRE(r.ok());
    REQUIRE(r.value());
    CHECK(mismatches(f, win) == 0);
    CHECK(f.index == 0);
    CHECK(f.tCaptureNs > 0);
    CHECK(f.tCaptureNs <= core::monotonicNs());
  }
  capture::CaptureTarget byId;
  byId.windowId = win.id();
  auto src = capture::X11WindowSource::open(byId);
  REQUIRE(src.ok());
  CHECK(mismatches(captureSized(*src.value(), win), win) == 0);

  auto rect = capture::CaptureTarget::parseRect("50,60,320,120");
  REQUIRE(rect.ok());
  auto rsrc = capture::X11WindowSource::open(rect.value());
  REQUIRE(rsrc.ok());
  CHECK(mismatches(captureSized(*rsrc.value(), win), win) == 0);
}

TEST_CASE("the white count of the conversion pass equals a count over the captured frame") {
  // saccade_percept::white_pixels in live mode: all of R, G, B >= 250. A width that is not a multiple
  // of the 4-pixel vector; the test pattern has one such pixel.
  XvfbServer server;
  TestWindow win("White count", 0, 0, 323, 120);
  for (bool shm : {true, false}) {
    CAPTURE(shm);
    auto src = openByName("White count", shm);
    const core::Frame f = captureSized(*src, win);
    REQUIRE(mismatches(f, win) == 0);
    uint32_t white = 0;
    for (size_t i = 0; i < f.rgba.size(); i += 4) white += f.rgba[i] >= 250 && f.rgba[i + 1] >= 250 && f.rgba[i + 2] >= 250;
    CHECK(white >= 1);
    CHECK(src->lastWhitePixels() == white);
  }
}

TEST_CASE("capture follows a move and a resize") {
  XvfbServer server;
  TestWindow win("Mover", 10, 10, 200, 100);
  for (bool shm : {true, false}) {
    CAPTURE(shm);
    auto src = openByName("Mover", shm);
    win.move(400, 300);
    win.draw(shm ? 3 : 4);
    CHECK(mismatches(captureSized(*src, win), win) == 0);
    win.resize(shm ? 333 : 150, shm ? 77 : 210);
    CHECK(mismatches(captureSized(*src, win), win) == 0);
  }
}

TEST_CASE("unknown window, bad ids and unreachable X servers are one clear error") {
  XvfbServer server;
  capture::CaptureTarget t;
  t.windowName = "no such window zz";
  auto r = capture::X11WindowSource::open(t);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message == "no visible window titled '*no such window zz*' on display " + server.name());
  CHECK(core::exitCode(r.error()) == 2);

  capture::CaptureTarget id;
  id.windowId = 0x7ffff1;
  auto ri = capture::X11WindowSource::open(id);
  REQUIRE_FALSE(ri.ok());
  CHECK(ri.error().message == "no window 0x7ffff1 on display " + server.name());

  auto rr = capture::X11WindowSource::open(capture::CaptureTarget::parseRect("1200,700,200,200").value());
  REQUIRE_FALSE(rr.ok());
  CHECK(rr.error().message.find("is not inside the 1280x800 screen") != std::string::npos);
  CHECK_FALSE(capture::CaptureTarget::parseRect("1,2,3").ok());
  CHECK_FALSE(capture::CaptureTarget::parseWindowId("zz").ok());

  auto rd = capture::X11WindowSource::open(t, {.display = ":987"});
  REQUIRE_FALSE(rd.ok());
  CHECK(rd.error().message == "cannot open X display ':987'");
  CHECK(core::exitCode(rd.error()) == 2);
}

TEST_CASE("a window closed mid-run ends the source cleanly") {
  XvfbServer server;
  auto win = std::make_unique<TestWindow>("Closer", 0, 0, 100, 50);
  auto src = openByName("Closer", true);
  core::Frame f;
  REQUIRE(src->next(f).value());
  win->destroy();
  bool ended = false;
  for (int i = 0; i < 200 && !ended; ++i) {
    auto r = src->next(f);
    ended = r.ok() && !r.value();
  }
  REQUIRE(ended);
  CHECK(src->endReason().find("'Closer' was closed") != std::string::npos);
  auto again = src->next(f);
  CHECK((again.ok() && !again.value()));
}

TEST_CASE("a lost X server ends the source cleanly instead of exiting the process") {
  XvfbServer server;
  auto win = std::make_unique<TestWindow>("Doomed", 0, 0, 100, 50);
  auto src = openByName("Doomed", true);
  core::Frame f;
  REQUIRE(src->next(f).value());
  win.reset();
  server.stop();
  auto r = src->next(f);
  REQUIRE(r.ok());
  CHECK_FALSE(r.value());
  CHECK(src->endReason() == "lost the connection to X display " + server.name());
}

TEST_CASE("capture time of a 960x320 window (printed, not asserted)") {
  XvfbServer server;
  TestWindow win("Bench", 0, 0, 960, 320);
  for (bool shm : {true, false}) {
    auto src = openByName("Bench", shm);
    core::Frame f;
    std::vector<double> ms, req, conv;
    for (int i = 0; i < (shm ? 300 : 40); ++i) {
      const int64_t t0 = core::monotonicNs();
      REQUIRE(src->next(f).value());
      ms.push_back(double(core::monotonicNs() - t0) * 1e-6);
      req.push_back(double(src->lastTiming().requestNs) * 1e-6);
      conv.push_back(double(src->lastTiming().convertNs) * 1e-6);
    }
    for (auto* v : {&ms, &req, &conv}) std::sort(v->begin(), v->end());
    std::printf("capture 960x320 %s: next() median %.3f ms p90 %.3f ms (X request %.3f ms + BGRX->RGBA %.3f ms)\n",
                shm ? "XShm" : "XGetImage", ms[ms.size() / 2], ms[ms.size() * 9 / 10], req[req.size() / 2],
                conv[conv.size() / 2]);
    CHECK(mismatches(f, win) == 0);
  }
}

TEST_CASE("a recording of a live capture replays frame-exact through RecordingSource") {
  XvfbServer server;
  TestWindow win("Replay", 0, 0, 240, 90);
  auto src = openByName("Replay", true);
  const std::string path = "/tmp/saccade_replay_" + std::to_string(::getpid()) + ".srec";
  std::vector<core::Frame> live;
  std::vector<core::KeyEvent> keys;
  {
    auto writer = record::RecordingWriter::create(path, {"test", 7, 240, 90, "a = 1\n"}, {.queueFrames = 64});
    REQUIRE(writer.ok());
    for (int i = 0; i < 30; ++i) {
      win.draw(i * 3);
      core::Frame f;
      REQUIRE(src->next(f).value());
      REQUIRE(mismatches(f, win) == 0);
      REQUIRE(writer.value()->addFrame(f));
      if (i % 5 == 0) {
        keys.push_back({f.tCaptureNs + 1, core::Key::Jump, i % 10 == 0});
        writer.value()->addKey(keys.back());
      }
      live.push_back(std::move(f));
    }
    REQUIRE(writer.value()->close().ok());
  }
  auto replay = capture::RecordingSource::open(path);
  REQUIRE(replay.ok());
  core::Frame f;
  size_t n = 0, keysSeen = 0;
  while (true) {
    auto r = replay.value()->next(f);
    REQUIRE(r.ok());
    if (!r.value()) break;
    REQUIRE(n < live.size());
    CHECK(f.rgba == live[n].rgba);
    CHECK(f.tCaptureNs == live[n].tCaptureNs);
    CHECK(f.index == live[n].index);
    for (const auto& k : replay.value()->newKeyEvents()) {
      CHECK(k.tNs == keys[keysSeen].tNs);
      CHECK(k.tNs <= f.tCaptureNs);
      ++keysSeen;
    }
    ++n;
  }
  CHECK(n == live.size());
  CHECK(keysSeen == keys.size());
  CHECK(replay.value()->endReason() == path + ": end of recording (30 frames)");
  std::remove(path.c_str());
}
