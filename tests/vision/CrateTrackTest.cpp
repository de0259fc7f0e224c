// CPU tests of the crate track (vision/CrateTrack.h) and the steps around it in MeanShift.h: the
// world's shift measured around a crate on a synthetic scrolling image, a crate carried onto the
// frames that miss it (min_seen, max_unseen, a restart), the confirmation and the girder rule in
// the crate localize step, its top-scoring mean, and the entry recheck's targets.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "vision/CrateTrack.h"
#include "vision/MeanShift.h"

using namespace saccade;
using core::ObjectClass;

namespace {
constexpr int kW = 1024, kH = 256;

// A textured world: 6 x 6 px blocks of gray in [0.2, 0.8] from a hash of the block (deterministic).
float world(int x, int y) {
  const int bx = x >= 0 ? x / 6 : (x - 5) / 6, by = y >= 0 ? y / 6 : (y - 5) / 6;
  uint32_t h = static_cast<uint32_t>(bx) * 73856093u ^ static_cast<uint32_t>(by) * 19349663u;
  h ^= h >> 13, h *= 0x5bd1e995u, h ^= h >> 15;
  return 0.2f + 0.6f * static_cast<float>(h & 1023u) / 1023.0f;
}
// The frame whose camera sits at (camX, camY) world px: the world moves by -cam on screen.
std::vector<float> frameAt(int camX, int camY) {
  std::vector<float> img(static_cast<size_t>(kW) * kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) img[static_cast<size_t>(y) * kW + static_cast<size_t>(x)] = world(x + camX, y + camY);
  return img;
}
core::DetectedObject crateAt(float x, float y, bool tracked = false) {
  core::DetectedObject o;
  o.cls = ObjectClass::NonLethal;
  o.x = x, o.y = y, o.support = tracked ? 0 : 20, o.clusterSize = 40, o.tracked = tracked;
  return o;
}
}  // namespace

TEST_CASE("the world shift: the window around a crate finds the scroll, not where the window leaves the image") {
  vision::WorldShift shift;
  const vision::CrateTrackSettings s;  // up to 208 px left, +-32 px vertically
  const auto a = frameAt(1000, 40), b = frameAt(1137, 34);  // the camera moved 137 px right and 6 px up
  CHECK(shift.update({a.data(), kW, kH}, s, {{600, 120}}).front() == std::nullopt);  // the first frame
  const auto out = shift.update({b.data(), kW, kH}, s, {{600, 120}, {150, 120}, {30, 120}});
  REQUIRE(out.size() == 3);
  REQUIRE(out[0].has_value());
  CHECK(out[0]->x == -137.0f);  // content at p then lies at p + shift now
  CHECK(out[0]->y == 6.0f);
  REQUIRE(out[1].has_value());  // 150 - 137: the window still (3/4) on the image
  CHECK(out[1]->x == -137.0f);
  CHECK((!out[2] || out[2]->x != -137.0f));  // 30 - 137: off the image, the true shift is not searched
  // Beyond the searched range: a shift of 137 px is not found with at most 100 searched.
  vision::WorldShift narrow;
  vision::CrateTrackSettings n;
  n.maxShiftPx = 100;
  narrow.update({a.data(), kW, kH}, n, {});
  const auto far = narrow.update({b.data(), kW, kH}, n, {{600, 120}});
  CHECK((!far[0] || far[0]->x != -137.0f));
}

TEST_CASE("the crate track carries a crate seen on min_seen frames onto frames that miss it, for at most max_unseen frames") {
  vision::CrateTracker tracker;
  vision::CrateTrackSettings s;  // off by default; on: seen twice, then carried on at most 2 frames
  CHECK_FALSE(s.on());
  s.minSeen = 2;
  REQUIRE(s.on());
  REQUIRE(s.maxUnseen == 2);
  // The camera moves 30 px right per frame; the crate stands at world (700, 150).
  const auto screen = [](int frame) { return core::Point2f{700.0f - 30.0f * static_cast<float>(frame), 150.0f}; };
  for (int f = 0; f < 7; ++f) {
    const auto img = frameAt(30 * f, 0);
    std::vector<core::DetectedObject> objs;
    if (f < 2) objs.push_back(crateAt(screen(f).x, screen(f).y));  // found on frames 0 and 1 only
    const auto predicted = tracker.predict({img.data(), kW, kH}, 7 * f, objs, s);
    CAPTURE(f);
    if (f < 2) CHECK(predicted.empty());  // frame 0: no shift yet; frame 1: found
    if (f == 2 || f == 3) {  // carried, where the crate is
      REQUIRE(predicted.size() == 1);
      CHECK(std::abs(predicted[0].x - screen(f).x) <= 1.0f);
      CHECK(std::abs(predicted[0].y - screen(f).y) <= 1.0f);
    }
    if (f >= 4) CHECK(predicted.empty());  // unseen on 2 frames in a row: not carried again
    vision::appendTrackedCrates(objs, predicted);
    tracker.update(objs, s);
  }
  // Seen once only: not carried.
  vision::CrateTracker once;
  for (int f = 0; f < 3; ++f) {
    const auto img = frameAt(30 * f, 0);
    std::vector<core::DetectedObject> objs;
    if (f == 0) objs.push_back(crateAt(screen(f).x, screen(f).y));
    CHECK(once.predict({img.data(), kW, kH}, 7 * f, objs, s).empty());
    once.update(objs, s);
  }
  // A frame index that goes back restarts the track; off (min_seen 0) it predicts nothing.
  vision::CrateTracker restart;
  for (int f : {0, 1, 0, 2}) {
    const auto img = frameAt(30 * f, 0);
    std::vector<core::DetectedObject> objs;
    if (f < 2) objs.push_back(crateAt(screen(f).x, screen(f).y));
    const auto p = restart.predict({img.data(), kW, kH}, 7 * f, objs, s);
    CHECK(p.empty());  // the second frame 0 drops the track; on frame 2 it has been seen once since
    restart.update(objs, s);
  }
  // Off: nothing predicted.
  vision::CrateTracker offTracker;
  const vision::CrateTrackSettings off;
  for (int f = 0; f < 3; ++f) {
    const auto img = frameAt(30 * f, 0);
    std::vector<core::DetectedObject> objs;
    if (f < 2) objs.push_back(crateAt(screen(f).x, screen(f).y));
    CHECK(offTracker.predict({img.data(), kW, kH}, 7 * f, objs, off).empty());
    offTracker.update(objs, off);
  }
}

TEST_CASE("the crate localize step confirms a tracked crate, keeps one behind a girder and drops one found twice") {
  vision::MeanShiftSettings ms;  // 9 x 9 grid
  std::vector<core::DetectedObject> objs{crateAt(300, 110), crateAt(500, 110, true), crateAt(700, 110, true),
                                         crateAt(308, 112, true), crateAt(900, 110, true)};
  auto grid = vision::crateLocalizeSamples(objs, kW, kH, ms);
  REQUIRE(grid.size() == 5 * 81);
  const auto mark = [&](size_t obj, int n) {  // the first n points of the grid's middle row (x from -20 px, step 5)
    for (int i = 0; i < n; ++i) grid[obj * 81 + 36 + static_cast<size_t>(i)].cls = ObjectClass::NonLethal;
  };
  mark(0, 5), mark(1, 6), mark(2, 2), mark(3, 5), mark(4, 0);
  // A girder (darker than the runner's band) over the last one's place.
  std::vector<float> gray(static_cast<size_t>(kW) * kH, 0.5f);
  for (int y = 80; y < 140; ++y)
    for (int x = 880; x < 920; ++x) gray[static_cast<size_t>(y) * kW + static_cast<size_t>(x)] = 0.1f;
  auto out = objs;
  vision::applyCrateLocalize(out, grid, ms, 5, 20.0f, {gray.data(), kW, kH});
  REQUIRE(out.size() == 3);
  CHECK(out[0].x == doctest::Approx(290.0f));  // the untracked crate, moved as before; the tracked one at 308 is it again: gone
  CHECK_FALSE(out[0].tracked);
  CHECK(out[1].tracked);  // confirmed: 6 >= 5 grid points
  CHECK(out[1].support == 6);
  CHECK(out[1].x == doctest::Approx(492.5f));
  CHECK(out[1].clusterSize == 81);
  CHECK(out[2].x == 900.0f);  // behind the girder: kept unconfirmed, in place
  CHECK(out[2].support == 0);
  // Without the girder image the last one goes too; with confirm 2 the one at 700 stays.
  out = objs;
  vision::applyCrateLocalize(out, grid, ms, 2, 20.0f);
  CHECK(out.size() == 3);
  CHECK(std::none_of(out.begin(), out.end(), [](const auto& o) { return o.x == 900.0f; }));
}

TEST_CASE("the crate localize step's top-scoring mean and the entry recheck's targets") {
  vision::MeanShiftSettings ms;
  std::vector<core::DetectedObject> objs{crateAt(300, 110)};
  auto grid = vision::crateLocalizeSamples(objs, kW, kH, ms);
  for (size_t i = 0; i < 81; ++i) grid[i].cls = ObjectClass::NonLethal, grid[i].score = 0.6f;  // the whole grid...
  grid[80].score = 0.99f, grid[79].score = 0.98f;  // ... two of its points the crate's middle: x 315-320, y 130
  auto all = objs;
  vision::applyCrateLocalize(all, grid, ms);
  CHECK(all[0].x == doctest::Approx(300.0f));
  ms.crateLocalizeTop = 2;
  auto top = objs;
  vision::applyCrateLocalize(top, grid, ms);
  CHECK(top[0].x == doctest::Approx(317.5f));
  CHECK(top[0].y == doctest::Approx(130.0f));
  // The entry recheck: a two-point crate cluster near the right edge is a target, one in the middle not.
  std::vector<core::SamplePoint> s;
  for (float x : {1000.0f, 1002.0f, 500.0f, 502.0f}) s.push_back({x, 100.0f, ObjectClass::NonLethal, 0.9f});
  vision::MeanShiftSettings rs;
  REQUIRE(rs.crateRecheckEntryPx == 256);  // the default
  rs.crateRecheckEntryPx = 0;
  CHECK(vision::crateRecheckTargets(s, rs, kW).empty());
  rs.crateRecheckEntryPx = 256;
  const auto t = vision::crateRecheckTargets(s, rs, kW);
  REQUIRE(t.size() == 1);
  CHECK(t[0].x == doctest::Approx(1001.0f));
}
