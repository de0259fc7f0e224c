// CPU tests of mean-shift localization: known clusters recovered, "other"-dominated clusters dropped.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "core/Rng.h"
#include "vision/MeanShift.h"

using namespace saccade;
using core::ObjectClass;

namespace {
void addCluster(std::vector<core::SamplePoint>& s, float x, float y, ObjectClass c, int n, core::Rng& rng, float sigma = 4) {
  for (int i = 0; i < n; ++i) {
    core::SamplePoint p;
    p.x = static_cast<float>(rng.normal(x, sigma));
    p.y = static_cast<float>(rng.normal(y, sigma));
    p.cls = c;
    s.push_back(p);
  }
}
}  // namespace

TEST_CASE("mean-shift recovers separate clusters per class with their centroids") {
  core::Rng rng(1);
  std::vector<core::SamplePoint> s;
  addCluster(s, 100, 150, ObjectClass::Runner, 50, rng);
  addCluster(s, 400, 160, ObjectClass::NonLethal, 40, rng);
  addCluster(s, 600, 160, ObjectClass::NonLethal, 40, rng);
  addCluster(s, 800, 120, ObjectClass::Lethal, 60, rng);
  const auto objs = vision::localizeObjects(s, vision::MeanShiftSettings{});
  REQUIRE(objs.size() == 4);
  auto find = [&](ObjectClass c, float x) {
    return std::find_if(objs.begin(), objs.end(), [&](const auto& o) { return o.cls == c && std::abs(o.x - x) < 5; });
  };
  auto runner = find(ObjectClass::Runner, 100);
  REQUIRE(runner != objs.end());
  CHECK(std::abs(runner->y - 150) < 3);
  CHECK(runner->support == 50);
  CHECK(find(ObjectClass::NonLethal, 400) != objs.end());
  CHECK(find(ObjectClass::NonLethal, 600) != objs.end());
  CHECK(find(ObjectClass::Lethal, 800) != objs.end());
}

TEST_CASE("a cluster drowned in other points is dropped, and stray points are noise") {
  core::Rng rng(2);
  std::vector<core::SamplePoint> s;
  addCluster(s, 300, 100, ObjectClass::NonLethal, 10, rng);
  addCluster(s, 300, 100, ObjectClass::Other, 40, rng);
  addCluster(s, 100, 100, ObjectClass::Runner, 30, rng);
  s.push_back({900, 30, ObjectClass::Lethal, 0.9f});  // a lone point: support 1 < min_support
  const auto objs = vision::localizeObjects(s, vision::MeanShiftSettings{});
  REQUIRE(objs.size() == 1);
  CHECK(objs[0].cls == ObjectClass::Runner);
}

TEST_CASE("mean-shift modes merge points within the bandwidth") {
  std::vector<core::Point2f> pts = {{0, 0}, {5, 0}, {0, 5}, {100, 100}, {104, 100}};
  const auto r = vision::meanShift(pts, 20.0f, 30);
  CHECK(r.modes.size() == 2);
  CHECK(r.label[0] == r.label[1]);
  CHECK(r.label[3] == r.label[4]);
  CHECK(r.label[0] != r.label[3]);
}

namespace {
// A light image with a dark stick figure: a head disk (radius 3) whose top row is `top`, centred at
// x = headX, a 6 px wide torso and legs below it down to top + 36 (about the runner in working px).
std::vector<float> figureImage(int W, int H, float headX, int top, int legSpread) {
  std::vector<float> img(static_cast<size_t>(W) * static_cast<size_t>(H), 0.7f);
  auto set = [&](int x, int y) {
    if (x >= 0 && y >= 0 && x < W && y < H) img[static_cast<size_t>(y * W + x)] = 0.14f;
  };
  const int hx = static_cast<int>(std::lround(headX));
  for (int dy = -3; dy <= 3; ++dy)
    for (int dx = -3; dx <= 3; ++dx)
      if (dx * dx + dy * dy <= 9) set(hx + dx, top + 3 + dy);
  for (int y = top + 9; y < top + 22; ++y)  // torso, after a 2 px neck gap
    for (int x = hx - 6; x < hx; ++x) set(x, y);
  for (int y = top + 22; y <= top + 36; ++y) {  // legs spread apart
    const int d = (y - top - 22) * legSpread / 14;
    for (int w = 0; w < 3; ++w) set(hx - 6 - d + w, y), set(hx - 3 + d + w, y);
  }
  return img;
}
}  // namespace

TEST_CASE("the runner's localize step moves the centroid onto the silhouette's head anchor") {
  const int W = 200, H = 100;
  const auto img = figureImage(W, H, 100.0f, 30, 8);
  const vision::GrayView gray{img.data(), W, H};
  vision::MeanShiftSettings s;
  // Runner samples biased up and right of the figure, as the salient points put them.
  core::Rng rng(5);
  std::vector<core::SamplePoint> samples;
  addCluster(samples, 104, 42, ObjectClass::Runner, 40, rng, 3);
  const auto plain = vision::localizeObjects(samples, s);  // no image: the centroid stays
  REQUIRE(plain.size() == 1);
  CHECK(std::abs(plain[0].x - 104) < 2);
  const auto objs = vision::localizeObjects(samples, s, gray);
  REQUIRE(objs.size() == 1);
  // Head centre x = 100, silhouette top = 30: middle = (100 + dx, 30 + dy).
  CHECK(std::abs(objs[0].x - (100.0f + s.runnerHeadDxPx)) < 0.01f);
  CHECK(std::abs(objs[0].y - (30.0f + s.runnerHeadDyPx)) < 0.01f);
  CHECK(objs[0].support == 40);

  // A cluster on the legs: its window (y 52..116) cuts the figure, so it is searched again around
  // the cut part's box first (else the legs' top would be taken for the head).
  std::vector<core::SamplePoint> feet;
  addCluster(feet, 97, 84, ObjectClass::Runner, 40, rng, 2);
  const auto fromFeet = vision::localizeObjects(feet, s, gray);
  REQUIRE(fromFeet.size() == 1);
  CHECK(std::abs(fromFeet[0].x - (100.0f + s.runnerHeadDxPx)) < 0.01f);
  CHECK(std::abs(fromFeet[0].y - (30.0f + s.runnerHeadDyPx)) < 0.01f);

  // A girder (darker than the runner) in front of the head's right side: the head centre is its
  // visible left edge + the half width (the test head is 7 px wide), not the visible part's mean.
  // (From x 102 on: a one-pixel sliver of the figure between the girder and the sky, here the
  // head's top pixel at x 100, would be taken for the girder's edge by the fringe rule below.)
  auto hidden = img;
  for (int y = 20; y < 80; ++y)
    for (int x = 102; x < 112; ++x) hidden[static_cast<size_t>(y * W + x)] = 0.11f;
  vision::MeanShiftSettings headHalf3 = s;
  headHalf3.runnerHeadHalfWidthPx = 3.0f;
  const auto behind = vision::localizeObjects(samples, headHalf3, {hidden.data(), W, H});
  REQUIRE(behind.size() == 1);
  CHECK(std::abs(behind[0].x - (100.0f + s.runnerHeadDxPx)) < 0.01f);
  CHECK(std::abs(behind[0].y - (30.0f + s.runnerHeadDyPx)) < 0.01f);

  // A girder column left of the figure (x 78..84) whose resampled edge is a one-pixel line in the
  // dark band (x 85, between the girder and the light sky) that the figure's left leg touches:
  // without the fringe rule the line joins the figure into a component as tall as the image (no
  // silhouette, the centroid stays); with it, the figure's head anchor.
  auto besideGirder = img;
  for (int y = 0; y < H; ++y) {
    for (int x = 78; x <= 84; ++x) besideGirder[static_cast<size_t>(y * W + x)] = 0.11f;
    besideGirder[static_cast<size_t>(y * W + 85)] = 0.14f;
  }
  const auto fringed = vision::localizeObjects(samples, s, {besideGirder.data(), W, H});
  REQUIRE(fringed.size() == 1);
  CHECK(std::abs(fringed[0].x - (100.0f + s.runnerHeadDxPx)) < 0.01f);
  CHECK(std::abs(fringed[0].y - (30.0f + s.runnerHeadDyPx)) < 0.01f);
  vision::MeanShiftSettings keepFringe = s;
  keepFringe.runnerDropFringe = false;
  const auto joined = vision::localizeObjects(samples, keepFringe, {besideGirder.data(), W, H});
  REQUIRE(joined.size() == 1);
  CHECK(std::abs(joined[0].x - plain[0].x) < 1e-4f);

  // A girder's crossbar over the lower head and the neck (rows 35..39): the head's visible part
  // (rows 30..34, fewer than runnerMinPixels) is joined to the body across the 5 occluder rows,
  // so the silhouette's top is still the head's; without the bridge it would be the torso's.
  auto crossbar = img;
  for (int y = 35; y <= 39; ++y)
    for (int x = 0; x < W; ++x) crossbar[static_cast<size_t>(y * W + x)] = 0.11f;
  const auto bridged = vision::localizeObjects(samples, s, {crossbar.data(), W, H});
  REQUIRE(bridged.size() == 1);
  CHECK(std::abs(bridged[0].x - (100.0f + s.runnerHeadDxPx)) < 0.01f);
  CHECK(std::abs(bridged[0].y - (30.0f + s.runnerHeadDyPx)) < 0.01f);
  vision::MeanShiftSettings noBridge = s;
  noBridge.runnerBridgePx = 4;
  const auto split = vision::localizeObjects(samples, noBridge, {crossbar.data(), W, H});
  REQUIRE(split.size() == 1);
  CHECK(split[0].y > 30.0f + s.runnerHeadDyPx + 5.0f);

  // The figure 5 px above the image's top edge (its head cut off): the middle's height comes from
  // the feet (the bottom row, 31) instead of the visible top. Its top rows (0..5: the head's
  // bottom, x 98..102 and 100, and the torso, x 94..99, twice) are centred at 1758 / 18 = 97.67.
  // Legs spread 12 px: the silhouette reaches 15.7 px left of that centre (x 82), not the jump pose.
  const auto atTop = figureImage(W, H, 100.0f, -5, 12);
  std::vector<core::SamplePoint> high;
  addCluster(high, 103, 14, ObjectClass::Runner, 40, rng, 2);
  const auto topObjs = vision::localizeObjects(high, s, {atTop.data(), W, H});
  REQUIRE(topObjs.size() == 1);
  CHECK(topObjs[0].x == doctest::Approx(1758.0f / 18.0f + s.runnerHeadDxPx));
  CHECK(std::abs(topObjs[0].y - (32.0f - s.runnerFeetDyPx)) < 0.01f);
  // Legs together (x 94..99): a trail of 3.7 px, less than runnerRiseTrailPx: the jump pose's offsets.
  const auto tucked = figureImage(W, H, 100.0f, -5, 0);
  const auto riseObjs = vision::localizeObjects(high, s, {tucked.data(), W, H});
  REQUIRE(riseObjs.size() == 1);
  CHECK(riseObjs[0].x == doctest::Approx(1758.0f / 18.0f + s.runnerRiseDxPx));
  CHECK(riseObjs[0].y == doctest::Approx(32.0f - s.runnerRiseFeetDyPx));

  // Turned off by the parameter: the centroid again.
  s.runnerSilhouette = false;
  CHECK(std::abs(vision::localizeObjects(samples, s, gray)[0].x - plain[0].x) < 1e-4f);
}

TEST_CASE("the localize step keeps the centroid when the dark region is background or girder-dark, and knows the stumble pose") {
  const int W = 200, H = 100;
  vision::MeanShiftSettings s;
  core::Rng rng(6);
  std::vector<core::SamplePoint> samples;
  addCluster(samples, 100, 50, ObjectClass::Runner, 30, rng, 3);
  const auto centroid = vision::localizeObjects(samples, s)[0];
  auto fillBox = [&](std::vector<float>& img, int x0, int y0, int x1, int y1, float v) {  // inclusive bounds
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) img[static_cast<size_t>(y * W + x)] = v;
  };
  auto blobImage = [&](int x0, int y0, int x1, int y1, float v) {
    std::vector<float> img(static_cast<size_t>(W) * H, 0.7f);
    fillBox(img, x0, y0, x1, y1, v);
    return img;
  };
  auto localized = [&](const std::vector<float>& img) {
    const auto objs = vision::localizeObjects(samples, s, {img.data(), W, H});
    REQUIRE(objs.size() == 1);
    return core::Point2f{objs[0].x, objs[0].y};
  };
  // A dark region wider than any runner: background, not a silhouette.
  const auto wide = localized(blobImage(70, 0, 129, H - 1, 0.14f));
  CHECK(wide.x == doctest::Approx(centroid.x));
  CHECK(wide.y == doctest::Approx(centroid.y));
  // A runner-sized region darker than the runner (the rooftop girders, 0.116): not a silhouette either.
  const auto girder = localized(blobImage(90, 35, 109, 70, 0.11f));
  CHECK(girder.x == doctest::Approx(centroid.x));
  CHECK(girder.y == doctest::Approx(centroid.y));
  // A part shorter than a whole figure beside a girder: an 8 x 18 blob (x 90..97, y 50..67) whose
  // right side touches a girder column (x 98..110, darker than the band) is placed from its bottom
  // (68 - feet offset) and its top rows' centre (the visible left edge 90 + the head half width,
  // as the girder borders it on the right) + runnerFragmentDxPx.
  auto part = blobImage(90, 50, 97, 67, 0.14f);
  for (int y = 0; y < H; ++y)
    for (int x = 98; x <= 110; ++x) part[static_cast<size_t>(y * W + x)] = 0.11f;
  const auto legs = localized(part);
  CHECK(legs.x == doctest::Approx(90.0f + s.runnerHeadHalfWidthPx + s.runnerFragmentDxPx));
  CHECK(legs.y == doctest::Approx(68.0f - s.runnerFeetDyPx));
  s.runnerFragmentMinHeightPx = 0;  // off: the head anchor on the part's top
  const auto asHead = localized(part);
  CHECK(asHead.x == doctest::Approx(90.0f + s.runnerHeadHalfWidthPx + s.runnerHeadDxPx));
  CHECK(asHead.y == doctest::Approx(50.0f + s.runnerHeadDyPx));
  s.runnerFragmentMinHeightPx = 17;
  // The stumble pose: a body bar 40 x 10 (x 76..115, y 48..57) trailing left of a head block
  // 9 x 8 (x 110..118, y 40..47): the head centre (114) lies 38 px right of the silhouette's left
  // edge, more than runnerStumbleTrailPx: the head plus the stumble pose's offsets.
  auto stumbling = blobImage(76, 48, 115, 57, 0.14f);
  fillBox(stumbling, 110, 40, 118, 47, 0.14f);
  const auto lying = localized(stumbling);
  CHECK(lying.x == doctest::Approx(114.0f + s.runnerStumbleDxPx));
  CHECK(lying.y == doctest::Approx(40.0f + s.runnerStumbleDyPx));
  // The same with a body 20 rows tall (y 48..67: 28 px in all, no fragment) and a girder bordering
  // the head block on the left (x 108..109, rows 40..47): the head rows' far edge (118) -
  // runnerHeadHalfWidthPx would be 113.2, but the stumble pose takes the rows' mean (114).
  auto girderLeft = blobImage(76, 48, 115, 67, 0.14f);
  fillBox(girderLeft, 108, 40, 109, 47, 0.11f);
  fillBox(girderLeft, 110, 40, 118, 47, 0.14f);
  const auto besideGirder = localized(girderLeft);
  CHECK(besideGirder.x == doctest::Approx(114.0f + s.runnerStumbleDxPx));
  CHECK(besideGirder.y == doctest::Approx(40.0f + s.runnerStumbleDyPx));
  // A blob as wide and 34 px tall (48 x 34 at x 76..123, y 36..69) whose top is centred on it
  // (head centre 99.5, 23.5 px from its left edge): taller than runnerStumbleMaxHeightPx, not the
  // stumble pose: the head anchor.
  const auto upright = localized(blobImage(76, 36, 123, 69, 0.14f));
  CHECK(upright.x == doctest::Approx(99.5f + s.runnerHeadDxPx));
  CHECK(upright.y == doctest::Approx(36.0f + s.runnerHeadDyPx));
  // The stumble pose with its trail cut short by a girder: a head block (x 110..118, y 36..41) on a
  // body reaching left to x 90 (y 42..65), 30 px tall: the head centre (114) 24 px right of the
  // left edge (less than runnerStumbleTrailPx, at least runnerStumbleNarrowTrailPx): the stumble pose.
  auto narrowed = blobImage(90, 42, 118, 65, 0.14f);
  fillBox(narrowed, 110, 36, 118, 41, 0.14f);
  const auto cutShort = localized(narrowed);
  CHECK(cutShort.x == doctest::Approx(114.0f + s.runnerStumbleDxPx));
  CHECK(cutShort.y == doctest::Approx(36.0f + s.runnerStumbleDyPx));
  // A girder right of the head rows (x 119..121, y 36..41): a running figure whose front the
  // girder cuts, not the stumble pose: the head anchor from the visible left edge (110 + half width).
  fillBox(narrowed, 119, 36, 121, 41, 0.11f);
  const auto frontCut = localized(narrowed);
  CHECK(frontCut.x == doctest::Approx(110.0f + s.runnerHeadHalfWidthPx + s.runnerHeadDxPx));
  CHECK(frontCut.y == doctest::Approx(36.0f + s.runnerHeadDyPx));
}

TEST_CASE("per-class bandwidths: a crate cluster beside clutter splits only with the smaller crate bandwidth") {
  core::Rng rng(7);
  std::vector<core::SamplePoint> s;
  addCluster(s, 300, 100, ObjectClass::NonLethal, 30, rng, 2);
  addCluster(s, 318, 100, ObjectClass::NonLethal, 30, rng, 2);
  vision::MeanShiftSettings wide;
  wide.runnerSilhouette = false;
  CHECK(vision::localizeObjects(s, wide).size() == 1);
  vision::MeanShiftSettings narrow = wide;
  narrow.crateBandwidthPx = 8;
  CHECK(vision::localizeObjects(s, narrow).size() == 2);
}

TEST_CASE("lethal clusters need bomb_min_support points, the other classes min_support") {
  core::Rng rng(9);
  std::vector<core::SamplePoint> s;
  addCluster(s, 100, 100, ObjectClass::Lethal, 12, rng, 3);  // lethal clutter: too few for a bomb
  addCluster(s, 300, 100, ObjectClass::Lethal, 30, rng, 3);
  addCluster(s, 500, 100, ObjectClass::NonLethal, 30, rng, 3);
  vision::MeanShiftSettings ms;
  REQUIRE(ms.bombMinSupport == 20);
  const auto objs = vision::localizeObjects(s, ms);
  REQUIRE(objs.size() == 2);
  CHECK(std::count_if(objs.begin(), objs.end(), [](const auto& o) { return o.cls == ObjectClass::Lethal && o.x > 290 && o.x < 310; }) == 1);
  CHECK(std::count_if(objs.begin(), objs.end(), [](const auto& o) { return o.cls == ObjectClass::NonLethal; }) == 1);
  ms.bombMinSupport = ms.minSupport;
  CHECK(vision::localizeObjects(s, ms).size() == 3);
}

TEST_CASE("the runner prime drops runner clusters right of it and finds the silhouette the CNN missed inside it") {
  const int W = 600, H = 100;
  auto img = figureImage(W, H, 60.0f, 30, 8);
  for (int y = 46; y <= 53; ++y)  // a small dark blob (64 px, a girder's fringe) at (200, 50)
    for (int x = 196; x <= 203; ++x) img[static_cast<size_t>(y * W + x)] = 0.14f;
  const vision::GrayView gray{img.data(), W, H};
  vision::MeanShiftSettings s;
  REQUIRE(s.runnerPrimeXPx == doctest::Approx(256.0f));
  core::Rng rng(8);
  // The CNN calls the figure's samples crates and puts a runner cluster far right (x 400).
  std::vector<core::SamplePoint> samples;
  addCluster(samples, 62, 50, ObjectClass::NonLethal, 2, rng, 3);
  addCluster(samples, 400, 50, ObjectClass::Runner, 30, rng, 3);
  // Salient points, most salient first: one right of the prime, one on the small blob inside the
  // prime, one on the figure's feet (its window, +-32 px, cuts off the head 40 px above).
  const std::vector<core::SalientPoint> salient = {{400, 50, 1.0f}, {200, 50, 0.8f}, {58, 70, 0.7f}};
  const auto objs = vision::localizeObjects(samples, s, gray, salient);
  auto runners = std::count_if(objs.begin(), objs.end(), [](const auto& o) { return o.cls == ObjectClass::Runner; });
  REQUIRE(runners == 1);
  const auto runner = *std::find_if(objs.begin(), objs.end(), [](const auto& o) { return o.cls == ObjectClass::Runner; });
  // The largest silhouette wins over the blob; the figure's, cut by the first window, is searched
  // again: the whole figure, head centre x 60, top 30.
  CHECK(runner.x == doctest::Approx(60.0f + s.runnerHeadDxPx));
  CHECK(runner.y == doctest::Approx(30.0f + s.runnerHeadDyPx));
  CHECK(runner.support == 2);  // the samples within the runner bandwidth, any class

  // Without the image there is nothing to search: no runner at all (the far cluster stays dropped).
  const auto blind = vision::localizeObjects(samples, s, {}, salient);
  CHECK(std::none_of(blind.begin(), blind.end(), [](const auto& o) { return o.cls == ObjectClass::Runner; }));
  // The prime off (0): the far cluster is the runner again and nothing is searched.
  s.runnerPrimeXPx = 0;
  const auto off = vision::localizeObjects(samples, s, gray, salient);
  REQUIRE(std::count_if(off.begin(), off.end(), [](const auto& o) { return o.cls == ObjectClass::Runner; }) == 1);
  CHECK(std::find_if(off.begin(), off.end(), [](const auto& o) { return o.cls == ObjectClass::Runner; })->x > 380.0f);
  // A prime left of the figure: the silhouette's middle lies outside it, no runner.
  s.runnerPrimeXPx = 40;
  const auto left = vision::localizeObjects(samples, s, gray, salient);
  CHECK(std::none_of(left.begin(), left.end(), [](const auto& o) { return o.cls == ObjectClass::Runner; }));
}

TEST_CASE("the runner prime's search scans the prime where no salient point finds the figure, and a whole figure replaces a runner cluster without a silhouette") {
  const int W = 600, H = 100;
  const auto img = figureImage(W, H, 60.0f, 30, 8);  // a whole figure (~200 px): head centre x 60, top 30
  vision::MeanShiftSettings s;
  core::Rng rng(9);
  // The CNN's runner cluster on plain background at (150, 20), inside the prime: no silhouette
  // there. The one salient point lies on it; its windows (+-32 px) do not reach the figure.
  std::vector<core::SamplePoint> samples;
  addCluster(samples, 150, 20, ObjectClass::Runner, 30, rng, 3);
  const std::vector<core::SalientPoint> salient = {{150, 20, 1.0f}};
  auto runnersOf = [](const std::vector<core::DetectedObject>& objs) {
    std::vector<core::DetectedObject> r;
    std::copy_if(objs.begin(), objs.end(), std::back_inserter(r), [](const auto& o) { return o.cls == ObjectClass::Runner; });
    return r;
  };
  // The grid over the prime finds the figure, which replaces the cluster.
  const auto found = runnersOf(vision::localizeObjects(samples, s, {img.data(), W, H}, salient));
  REQUIRE(found.size() == 1);
  CHECK(found[0].x == doctest::Approx(60.0f + s.runnerHeadDxPx));
  CHECK(found[0].y == doctest::Approx(30.0f + s.runnerHeadDyPx));
  // Only a small dark blob (64 px, fewer than runnerPrimeWholePixels) in the prime: the cluster stays.
  std::vector<float> blobImg(static_cast<size_t>(W) * H, 0.7f);
  for (int y = 46; y <= 53; ++y)
    for (int x = 56; x <= 63; ++x) blobImg[static_cast<size_t>(y * W + x)] = 0.14f;
  const auto kept = runnersOf(vision::localizeObjects(samples, s, {blobImg.data(), W, H}, salient));
  REQUIRE(kept.size() == 1);
  CHECK(std::abs(kept[0].x - 150.0f) < 3.0f);
  CHECK(std::abs(kept[0].y - 20.0f) < 3.0f);
  // Without the cluster the blob is the largest silhouette found: the runner.
  const auto fringe = runnersOf(vision::localizeObjects({}, s, {blobImg.data(), W, H}, salient));
  REQUIRE(fringe.size() == 1);
  CHECK(fringe[0].x < 70.0f);
}

TEST_CASE("the crate recheck: a dropped crate cluster is a target, a confirming second look keeps it, a refuting one is discarded") {
  core::Rng rng(7);
  // The first pass: the salient point sat on the crate's top edge, so the crate's 12 samples lie
  // below it and the 30 "other" samples above, within the bandwidth: the cluster is dropped.
  std::vector<core::SamplePoint> s;
  addCluster(s, 300, 110, ObjectClass::NonLethal, 12, rng, 3);
  addCluster(s, 300, 96, ObjectClass::Other, 30, rng, 3);
  addCluster(s, 600, 110, ObjectClass::NonLethal, 6, rng, 3);  // clutter the CNN half-calls a crate
  addCluster(s, 600, 110, ObjectClass::Other, 30, rng, 3);
  vision::MeanShiftSettings ms;
  REQUIRE(vision::localizeObjects(s, ms).empty());
  const auto targets = vision::crateRecheckTargets(s, ms);
  REQUIRE(targets.size() == 2);
  const auto crate = std::find_if(targets.begin(), targets.end(), [](auto t) { return std::abs(t.x - 300) < 5; });
  REQUIRE(crate != targets.end());
  CHECK(std::abs(crate->y - 110) < 3);  // the centroid of the crate's samples: inside the crate
  // The second look, 50 samples per target in target order: around the crate 40 of 50 non-lethal
  // (>= 0.6), around the clutter 20 of 50 (< 0.6).
  ms.crateRecheckSamples = 50;
  const size_t first = s.size();
  for (const auto& t : targets) {
    const bool isCrate = std::abs(t.x - 300) < 5;
    addCluster(s, t.x, t.y, ObjectClass::NonLethal, isCrate ? 40 : 20, rng, 3);
    addCluster(s, t.x, t.y, ObjectClass::Other, isCrate ? 10 : 30, rng, 3);
  }
  vision::keepConfirmedRechecks(s, first, ms.crateRecheckSamples, ms);
  CHECK(s.size() == first + 50);  // the clutter's 50 are gone
  const auto objs = vision::localizeObjects(s, ms);
  REQUIRE(objs.size() == 1);
  CHECK(objs[0].cls == ObjectClass::NonLethal);
  CHECK(std::abs(objs[0].x - 300) < 4);
  CHECK(std::abs(objs[0].y - 108) < 5);
  // Off: no targets.
  ms.crateRecheckSamples = 0;
  CHECK(vision::crateRecheckTargets(s, ms).empty());
}

TEST_CASE("the crate recheck takes clusters below min_support too where crates scroll in at the right edge") {
  core::Rng rng(11);
  // Two crate clusters of 2 samples (min_support 3): one in the right 256 px, where a crate that
  // just scrolled in gets few samples, one in the middle; and a full cluster the rules keep.
  std::vector<core::SamplePoint> s;
  addCluster(s, 900, 120, ObjectClass::NonLethal, 2, rng, 2);
  addCluster(s, 500, 120, ObjectClass::NonLethal, 2, rng, 2);
  addCluster(s, 300, 120, ObjectClass::NonLethal, 12, rng, 3);
  vision::MeanShiftSettings ms;  // crateRecheckEntryPx 256
  REQUIRE(ms.minSupport == 3);
  const auto targets = vision::crateRecheckTargets(s, ms, 1024);
  REQUIRE(targets.size() == 1);  // the entering one only: the kept cluster and the middle one are no targets
  CHECK(std::abs(targets[0].x - 900) < 4);
  CHECK(std::abs(targets[0].y - 120) < 4);
  CHECK(vision::crateRecheckTargets(s, ms).empty());  // no width given: the dropped clusters only (none here)
  ms.crateRecheckEntryPx = 0;  // off
  CHECK(vision::crateRecheckTargets(s, ms, 1024).empty());
  ms.crateRecheckEntryPx = 600;  // wider: the middle one too
  CHECK(vision::crateRecheckTargets(s, ms, 1024).size() == 2);
}

TEST_CASE("the crate localize step: a grid around each crate object, which moves to the mean of the grid points called non-lethal") {
  vision::MeanShiftSettings ms;  // radius 20, step 5: a 9 x 9 grid
  REQUIRE(vision::crateLocalizeGridSize(ms) == 81);
  std::vector<core::DetectedObject> objs(4);
  objs[0] = {ObjectClass::NonLethal, 300, 110, 40, 90};  // its cluster mean lies left of and above the crate below
  objs[1] = {ObjectClass::Runner, 100, 100, 50, 60};     // not a crate: no grid
  objs[2] = {ObjectClass::NonLethal, 600, 120, 20, 40};  // clutter: two grid points called non-lethal
  objs[3] = {ObjectClass::NonLethal, 3, 250, 10, 20};    // at the image corner: its grid is clamped
  const int W = 1024, H = 256;
  auto grid = vision::crateLocalizeSamples(objs, W, H, ms);
  REQUIRE(grid.size() == 3 * 81);
  CHECK(grid[0].x == 280.0f);  // row-major from the top-left corner
  CHECK(grid[0].y == 90.0f);
  CHECK(grid[80].x == 320.0f);
  CHECK(grid[80].y == 130.0f);
  CHECK(std::all_of(grid.begin() + 162, grid.end(), [&](const auto& p) { return p.x >= 0 && p.x <= W - 1 && p.y >= 0 && p.y <= H - 1; }));
  // The second look: the crate occupies x 305..330, y 105..125 (the grid reaches x 320).
  for (size_t i = 0; i < 81; ++i)
    if (grid[i].x >= 305 && grid[i].x <= 330 && grid[i].y >= 105 && grid[i].y <= 125) grid[i].cls = ObjectClass::NonLethal;
  grid[81].cls = grid[82].cls = ObjectClass::NonLethal;  // fewer than min_support (3)
  for (size_t i = 162; i < grid.size(); ++i) grid[i].cls = ObjectClass::Lethal;
  auto moved = objs;
  vision::applyCrateLocalize(moved, grid, ms);
  CHECK(moved[0].x == doctest::Approx(312.5f));  // the mean of the grid points inside it: x 305..320, y 105..125
  CHECK(moved[0].y == doctest::Approx(115.0f));
  CHECK(moved[1].x == 100.0f);  // the runner and the clutter stay
  CHECK(moved[2].x == 600.0f);
  CHECK(moved[2].y == 120.0f);
  CHECK(moved[3].x == 3.0f);  // no grid point called non-lethal
  CHECK(moved[0].support == 40);
  // Off: no grid, nothing moves.
  ms.crateLocalizeRadiusPx = 0;
  CHECK(vision::crateLocalizeSamples(objs, W, H, ms).empty());
  auto same = objs;
  vision::applyCrateLocalize(same, grid, ms);
  CHECK(same[0].x == 300.0f);
}
