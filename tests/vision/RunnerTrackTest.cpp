// CPU tests of the runner track (vision/RunnerTrack.h): carried through an occlusion by its
// constant-velocity prediction, dropped after track.max_unseen_frames frames unseen, following the
// runner object nearest its prediction, restarted by a frame index that goes back.
#include <doctest/doctest.h>

#include "vision/RunnerTrack.h"

using namespace saccade;
using core::ObjectClass;

namespace {
constexpr int kW = 1024, kH = 256;

std::vector<core::DetectedObject> runnerAt(float x, float y, int support = 30) {
  core::DetectedObject o;
  o.cls = ObjectClass::Runner;
  o.x = x, o.y = y, o.support = support, o.clusterSize = support;
  return {o};
}
}  // namespace

TEST_CASE("the runner track carries the runner through an occlusion on its velocity") {
  vision::RunnerTracker tracker;
  const vision::RunnerTrackSettings s;  // 3 frames unseen at most, gate 24 px
  // Seen on frames 0, 7, 14, 21 (every 7 ticks, as `saccade accuracy` scores), moving 1 px right
  // and 2 px up per tick; then two frames behind a girder; then seen again.
  for (int64_t i = 0; i <= 21; i += 7) {
    const float fi = static_cast<float>(i);
    const auto& t = tracker.update(runnerAt(100.0f + fi, 150.0f - 2.0f * fi), i, kW, kH, s);
    CHECK(t.valid);
    CHECK_FALSE(t.predicted);
    CHECK(t.lastSeenFrame == i);
    CHECK(t.support == 30);
  }
  CHECK(tracker.track().vx == doctest::Approx(1.0f));
  CHECK(tracker.track().vy == doctest::Approx(-2.0f));
  core::DetectedObject crate;  // other classes do not feed the track
  crate.cls = ObjectClass::NonLethal, crate.x = 300, crate.y = 100, crate.support = 50;
  for (int64_t i = 28; i <= 35; i += 7) {
    const auto& t = tracker.update({crate}, i, kW, kH, s);
    CHECK(t.valid);
    CHECK(t.predicted);
    CHECK(t.support == 0);
    CHECK(t.lastSeenFrame == 21);
    CHECK(t.unseenFrames == (i - 21) / 7);
    CHECK(t.x == doctest::Approx(100.0f + static_cast<float>(i)));
    CHECK(t.y == doctest::Approx(150.0f - 2.0f * static_cast<float>(i)));
  }
  // Seen again on its path: the track continues (velocity over the gap since frame 21).
  const auto& t = tracker.update(runnerAt(142.0f, 66.0f), 42, kW, kH, s);
  CHECK(t.valid);
  CHECK_FALSE(t.predicted);
  CHECK(t.unseenFrames == 0);
  CHECK(t.x == 142.0f);
  CHECK(t.vx == doctest::Approx(1.0f));
  CHECK(t.vy == doctest::Approx(-2.0f));
}

TEST_CASE("the runner track is dropped after max_unseen_frames frames unseen") {
  for (int n : {0, 1, 3, 5}) {
    CAPTURE(n);
    vision::RunnerTracker tracker;
    vision::RunnerTrackSettings s;
    s.maxUnseenFrames = n;
    tracker.update(runnerAt(100, 150), 0, kW, kH, s);
    tracker.update(runnerAt(100, 150), 1, kW, kH, s);
    for (int k = 1; k <= n; ++k) {
      const auto& t = tracker.update({}, 1 + k, kW, kH, s);
      CHECK(t.valid);
      CHECK(t.predicted);
      CHECK(t.x == doctest::Approx(100.0f));
    }
    CHECK_FALSE(tracker.update({}, 2 + n, kW, kH, s).valid);
    CHECK_FALSE(tracker.update({}, 3 + n, kW, kH, s).valid);  // stays dropped
    // A runner object starts a new track at rest.
    const auto& t = tracker.update(runnerAt(400, 100), 4 + n, kW, kH, s);
    CHECK(t.valid);
    CHECK_FALSE(t.predicted);
    CHECK(t.vx == 0.0f);
    CHECK(t.vy == 0.0f);
  }
}

TEST_CASE("the runner track follows the runner object nearest its prediction; a far one restarts it at rest") {
  vision::RunnerTracker tracker;
  const vision::RunnerTrackSettings s;
  // Without a track the largest support wins.
  auto two = runnerAt(100, 150, 10);
  two.push_back(runnerAt(500, 80, 40)[0]);
  CHECK(tracker.update(two, 0, kW, kH, s).x == 500.0f);
  tracker.update(runnerAt(504, 80), 2, kW, kH, s);  // 2 px per tick to the right
  // The prediction (508, 80) is nearest to the small cluster at (509, 81), not the large one.
  auto near = runnerAt(509, 81, 5);
  near.push_back(runnerAt(300, 150, 60)[0]);
  const auto& t = tracker.update(near, 4, kW, kH, s);
  CHECK(t.x == 509.0f);
  CHECK(t.vx == doctest::Approx(2.5f));
  // A runner object beyond the gate from the prediction starts a new track at rest there.
  const auto& far = tracker.update(runnerAt(300, 150), 5, kW, kH, s);
  CHECK(far.valid);
  CHECK(far.x == 300.0f);
  CHECK(far.vx == 0.0f);
  CHECK(far.vy == 0.0f);
}

TEST_CASE("the runner track restarts on a frame index that goes back and drops a prediction off the image") {
  vision::RunnerTracker tracker;
  const vision::RunnerTrackSettings s;
  tracker.update(runnerAt(100, 150), 10, kW, kH, s);
  CHECK(tracker.update({}, 11, kW, kH, s).predicted);
  CHECK_FALSE(tracker.update({}, 11, kW, kH, s).valid);  // the same frame again (a rerun, a seek)
  tracker.update(runnerAt(100, 150), 20, kW, kH, s);
  CHECK_FALSE(tracker.update({}, 5, kW, kH, s).valid);
  // Moving 20 px up per frame from y = 30: the prediction at y = 10 stays, the one at -10 leaves the image.
  tracker.update(runnerAt(100, 50), 30, kW, kH, s);
  tracker.update(runnerAt(100, 30), 31, kW, kH, s);
  CHECK(tracker.update({}, 32, kW, kH, s).valid);
  CHECK_FALSE(tracker.update({}, 33, kW, kH, s).valid);
  tracker.reset();
  CHECK_FALSE(tracker.track().valid);
}
