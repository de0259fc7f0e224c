// CPU tests of mean-shift localization: known clusters recovered, "other"-dominated clusters dropped.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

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
  addCluster(s, 800, 120, ObjectClass::Lethal, 30, rng);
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
  addCluster(s, 700, 100, ObjectClass::Runner, 30, rng);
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
