// The CNN's labelling rule from rooftop ground truth (app/host/PatchLabels.h), shared by
// `collect-patches` (training labels) and `accuracy` (the confusion matrix on the pipeline's samples).
#include <doctest/doctest.h>

#include <vector>

#include "host/PatchLabels.h"

using namespace saccade;
using namespace saccade::host;

TEST_SUITE("cnn labels") {

// A runner sprite at logical (100, 50) 24x24 and a 16x16 crate at (200, 60): in working px at
// 1024x256 (x 1024/480, y 256/160) the sprite is x [213.3, 264.5), y [80, 118.4).
TEST_CASE("runner centres lie inside the figure's columns, the sprite's sides and the ring get no label") {
  games::rooftop::RooftopTruth truth;
  truth.runnerSprite = {100, 50, 24, 24};
  truth.objects.push_back({games::rooftop::ObjectClass::Crate, 0, false, {200, 60, 16, 16}});
  const FrameObjects objects(truth, 1024, 256);
  const PatchLabelRule rule;  // inset 3, margin 12, runnerInsetX 16
  CHECK(objects.runner.x0 == doctest::Approx(213.333f));
  CHECK(objects.label(238.9f, 99.2f, rule) == 0);   // the sprite's middle
  CHECK(objects.label(230.0f, 99.2f, rule) == 0);   // 16.7 px inside its left edge
  CHECK(objects.label(226.0f, 99.2f, rule) == -1);  // 12.7 px inside: the sprite's side, beside the figure
  CHECK(objects.label(262.0f, 99.2f, rule) == -1);  // 2.5 px inside its right edge
  CHECK(objects.label(238.9f, 81.0f, rule) == -1);  // 1 px below its top: the ring
  CHECK(objects.label(275.0f, 99.2f, rule) == -1);  // 10.5 px outside: the ring
  CHECK(objects.label(280.0f, 99.2f, rule) == 3);   // 15.5 px outside: other
  CHECK(objects.label(443.7f, 108.8f, rule) == 1);  // the crate's middle
  PatchLabelRule old = rule;
  old.runnerInsetX = 3;  // the rule before: every centre 3 px inside the sprite box is runner
  CHECK(objects.label(226.0f, 99.2f, old) == 0);
  CHECK(objects.label(262.0f, 99.2f, old) == -1);
}

// An occluder over frame px x [400, 440): a second render without it differs there (one channel).
// Working px 1024x256 -> frame px x 0.9375, y 1.25.
TEST_CASE("the occlusion mask gives the hidden fraction of a centre's 11x11 working-px neighbourhood") {
  const int w = 960, h = 320;
  std::vector<uint8_t> drawn(static_cast<size_t>(w) * h * 4, 50), clear = drawn;
  for (int y = 0; y < h; ++y)
    for (int x = 400; x < 440; ++x) drawn[(static_cast<size_t>(y) * w + static_cast<size_t>(x)) * 4 + 1] = 29;
  const OcclusionMask mask(drawn, clear, w, h);
  CHECK(mask.hiddenFraction(448.0f, 100.0f, 1024, 256) == 1.0);  // frame x 415..425: all hidden
  CHECK(mask.hiddenFraction(300.0f, 100.0f, 1024, 256) == 0.0);
  CHECK(mask.hiddenFraction(427.0f, 100.0f, 1024, 256) == doctest::Approx(0.5));  // frame x 395..404: 5 of 10 columns
  CHECK(mask.hiddenFraction(448.0f, 0.0f, 1024, 256) == 1.0);     // clipped at the top edge
  CHECK(OcclusionMask().hiddenFraction(448.0f, 100.0f, 1024, 256) == 0.0);
}

}  // TEST_SUITE
