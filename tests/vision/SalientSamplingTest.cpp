// CPU tests of salient-point thinning and sample drawing.
#include <doctest/doctest.h>

#include <cmath>

#include "vision/SalientPoints.h"

using namespace saccade;

TEST_CASE("greedy inhibition caps the count and suppresses a 20x20 box") {
  std::vector<vision::SalientCandidate> c;
  for (uint32_t y = 0; y < 200; y += 5)
    for (uint32_t x = 0; x < 1000; x += 5) c.push_back({x, y, static_cast<float>((x * 7 + y * 13) % 101) / 100.0f});
  vision::SalientSettings s;
  const auto pts = vision::selectSalientPoints(c, 1.0f, s);
  CHECK(pts.size() == 100);
  for (size_t i = 0; i < pts.size(); ++i)
    for (size_t j = i + 1; j < pts.size(); ++j)
      CHECK_FALSE((std::abs(pts[i].x - pts[j].x) < 10 && std::abs(pts[i].y - pts[j].y) < 10));
  for (size_t i = 1; i < pts.size(); ++i) CHECK(pts[i - 1].saliency >= pts[i].saliency);
}

TEST_CASE("samples are normal around each point, clamped, and the same for the same seed") {
  vision::SalientSettings s;
  s.sampleSigmaPx = 6.0f;
  const std::vector<core::SalientPoint> pts = {{500, 128, 1.0f}, {2, 2, 0.9f}};
  core::Rng a(3), b(3);
  const auto sa = vision::drawSamples(pts, 1024, 256, s, a);
  const auto sb = vision::drawSamples(pts, 1024, 256, s, b);
  REQUIRE(sa.size() == 100);
  double mx = 0, my = 0, vx = 0;
  for (size_t i = 0; i < sa.size(); ++i) {
    CHECK(sa[i].x == sb[i].x);
    CHECK(sa[i].y == sb[i].y);
    CHECK(sa[i].x >= 0);
    CHECK(sa[i].y >= 0);
  }
  for (size_t i = 0; i < 50; ++i) {
    mx += sa[i].x / 50.0;
    my += sa[i].y / 50.0;
  }
  for (size_t i = 0; i < 50; ++i) vx += (sa[i].x - mx) * (sa[i].x - mx) / 49.0;
  CHECK(std::abs(mx - 500) < 3.0);
  CHECK(std::abs(my - 128) < 3.0);
  CHECK(std::sqrt(vx) == doctest::Approx(6.0).epsilon(0.4));
}

TEST_CASE("roof samples: one every roof_step_px along each horizontal segment, roof_dy_px above it") {
  vision::SalientSettings s;  // step 10, 12 px above
  s.roofExtendPx = 0;         // the segment only
  s.roofBottomPx = 0;         // no roof along the bottom rows (below)
  std::vector<core::LineSegment> lines(4);
  lines[0] = {100, 200, 130, 200, true};  // a building top: x 100, 110, 120, 130 at y 188
  lines[1] = {0, 100, 20, 110, true};     // sloped: y follows the segment
  lines[2] = {500, 100, 500, 250, false};  // a wall: none
  lines[3] = {300, 5, 320, 5, true};      // 12 px above it is off the image: none
  const auto r = vision::roofSamples(lines, 1024, 256, s);
  REQUIRE(r.size() == 7);
  for (int i = 0; i < 4; ++i) {
    CHECK(r[static_cast<size_t>(i)].x == 100.0f + 10.0f * static_cast<float>(i));
    CHECK(r[static_cast<size_t>(i)].y == 188.0f);
  }
  CHECK(r[4].x == 0.0f);
  CHECK(r[4].y == 88.0f);
  CHECK(r[5].y == 93.0f);
  CHECK(r[6].x == 20.0f);
  CHECK(r[6].y == 98.0f);
  // The roof along the bottom rows (the default, 4 px above the bottom edge): the whole width,
  // after the segments' samples, at 256 - 4 - 12.
  s.roofBottomPx = 4;
  const auto b = vision::roofSamples(lines, 1024, 256, s);
  REQUIRE(b.size() == 7 + 103);
  CHECK(b[7].x == 0.0f);
  CHECK(b[7].y == 240.0f);
  CHECK(b.back().x == 1020.0f);
  CHECK(b.back().y == 240.0f);
  s.roofStepPx = 0;  // off
  CHECK(vision::roofSamples(lines, 1024, 256, s).empty());
}

TEST_CASE("roof samples continue roof_extend_px past both ends of a horizontal segment, on its line, inside the image") {
  vision::SalientSettings s;  // step 10, 12 px above
  s.roofExtendPx = 20;
  s.roofBottomPx = 0;
  std::vector<core::LineSegment> lines(3);
  lines[0] = {100, 200, 130, 200, true};    // x 80 .. 150 at y 188
  lines[1] = {5, 100, 25, 110, true};       // sloped: extended on its line (y -5 px per 10 px left); x < 0 skipped
  lines[2] = {1000, 50, 1015, 50, true};    // x 980 .. 1020 (1030 is beyond 1023)
  const auto r = vision::roofSamples(lines, 1024, 256, s);
  REQUIRE(r.size() == 8 + 5 + 5);
  for (int i = 0; i < 8; ++i) {
    CHECK(r[static_cast<size_t>(i)].x == 80.0f + 10.0f * static_cast<float>(i));
    CHECK(r[static_cast<size_t>(i)].y == 188.0f);
  }
  CHECK(r[8].x == 5.0f);  // x -15 and -5 are off the image
  CHECK(r[8].y == 88.0f);
  CHECK(r[12].x == 45.0f);
  CHECK(r[12].y == 108.0f);  // 20 px past the right end: y 100 + 40 / 20 * 10 - 12
  CHECK(r[13].x == 980.0f);
  CHECK(r[17].x == 1020.0f);
  CHECK(r[17].y == 38.0f);
}
