// Tests of the parameter registry: declaration rules, --set, TOML round trip and error lines.
#include <doctest/doctest.h>

#include <cstdio>
#include <fstream>

#include "core/Params.h"

using namespace saccade::core;

namespace {

ParamRegistry sample() {
  ParamRegistry r;
  CHECK(r.declareFloat("fovea.radius_px", 37.5, 1.0, 400.0, "px", "Fovea radius.").ok());
  CHECK(r.declareInt("hough.max_segments", 10, 1, 64, "", "Most segments kept.").ok());
  CHECK(r.declareBool("aim.blur", true, "Blur the saliency map.").ok());
  CHECK(r.declareChoice("aim.scaling", {"global", "per_feature"}, "global", "Min/max scaling.").ok());
  CHECK(r.declareFloat("top_level", 0.5, 0.0, 1.0, "", "A key outside any table.").ok());
  return r;
}

}  // namespace

TEST_CASE("declare validates names, ranges and duplicates") {
  ParamRegistry r;
  CHECK_FALSE(r.declareFloat("Bad Name", 1, 0, 2, "", "").ok());
  CHECK_FALSE(r.declareFloat("a.b", 5, 0, 2, "", "").ok());       // default outside range
  CHECK_FALSE(r.declareInt("a.i", 1, 2, 3, "", "").ok());
  CHECK_FALSE(r.declareChoice("a.c", {"x"}, "y", "").ok());
  CHECK(r.declareFloat("a.f", 1, 0, 2, "", "").ok());
  CHECK(r.declareFloat("a.f", 1, 0, 2, "", "").ok());             // identical redeclaration is fine
  CHECK_FALSE(r.declareFloat("a.f", 1, 0, 3, "", "").ok());       // conflicting one is not
  CHECK(r.params().size() == 1);
}

TEST_CASE("--set overrides with type and range checks") {
  ParamRegistry r = sample();
  const uint64_t rev = r.revision();
  CHECK(r.applyOverride("fovea.radius_px=50").ok());
  CHECK(r.number("fovea.radius_px") == 50.0);
  CHECK(r.revision() > rev);
  CHECK(r.applyOverride("hough.max_segments=12").ok());
  CHECK(r.integer("hough.max_segments") == 12);
  CHECK(r.applyOverride("aim.blur=false").ok());
  CHECK_FALSE(r.flag("aim.blur"));
  CHECK(r.applyOverride("aim.scaling=per_feature").ok());
  CHECK(r.choice("aim.scaling") == "per_feature");

  auto e1 = r.applyOverride("fovea.radius_px=1000");
  REQUIRE_FALSE(e1.ok());
  CHECK(e1.error().message.find("outside [1.0, 400.0]") != std::string::npos);
  CHECK(exitCode(e1.error()) == 2);
  CHECK_FALSE(r.applyOverride("hough.max_segments=1.5").ok());
  CHECK_FALSE(r.applyOverride("hough.max_segments=abc").ok());
  CHECK_FALSE(r.applyOverride("aim.scaling=none").ok());
  auto e2 = r.applyOverride("nope.x=1");
  REQUIRE_FALSE(e2.ok());
  CHECK(e2.error().message == "--set: unknown parameter 'nope.x'");
  CHECK_FALSE(r.applyOverride("no_equals_sign").ok());
  CHECK(r.number("fovea.radius_px") == 50.0);  // failed sets change nothing
}

TEST_CASE("TOML round trip preserves every value") {
  ParamRegistry a = sample();
  REQUIRE(a.applyOverride("fovea.radius_px=12.25").ok());
  REQUIRE(a.applyOverride("hough.max_segments=3").ok());
  REQUIRE(a.applyOverride("aim.blur=false").ok());
  REQUIRE(a.applyOverride("aim.scaling=per_feature").ok());
  REQUIRE(a.applyOverride("top_level=0.1").ok());
  const std::string text = a.toToml();

  ParamRegistry b = sample();
  auto st = b.loadTomlText(text, "roundtrip.toml");
  INFO(text);
  REQUIRE(st.ok());
  for (const auto& p : a.params()) CHECK(b.find(p.spec.name)->value == p.value);
  CHECK(b.toToml() == text);

  // And through a real file.
  const std::string path = "params_roundtrip_test.toml";
  REQUIRE(a.saveTomlFile(path).ok());
  ParamRegistry c = sample();
  REQUIRE(c.loadTomlFile(path).ok());
  CHECK(c.number("fovea.radius_px") == 12.25);
  std::remove(path.c_str());
}

TEST_CASE("bad TOML names the file and line and changes nothing") {
  ParamRegistry r = sample();
  auto unknown = r.loadTomlText("[fovea]\nradius_px = 40.0\n\n[hough]\nmax_segmentz = 4\n", "p.toml");
  REQUIRE_FALSE(unknown.ok());
  CHECK(unknown.error().message == "p.toml:5: unknown parameter 'hough.max_segmentz'");
  CHECK(r.number("fovea.radius_px") == 37.5);  // the preset applies whole or not at all

  auto type = r.loadTomlText("[aim]\nblur = 1\n", "t.toml");
  REQUIRE_FALSE(type.ok());
  CHECK(type.error().message == "t.toml:2: 'aim.blur' must be a boolean");

  auto range = r.loadTomlText("[hough]\n\nmax_segments = 100\n", "r.toml");
  REQUIRE_FALSE(range.ok());
  CHECK(range.error().message == "r.toml:3: 'hough.max_segments' = 100.0 is outside [1, 64]");

  auto syntax = r.loadTomlText("[fovea\nradius_px = 1\n", "s.toml");
  REQUIRE_FALSE(syntax.ok());
  CHECK(syntax.error().message.rfind("s.toml:1:", 0) == 0);

  auto missing = r.loadTomlFile("/nonexistent/preset.toml");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message == "/nonexistent/preset.toml: cannot open preset file");

  // An integer is accepted for a float parameter.
  CHECK(r.loadTomlText("[fovea]\nradius_px = 40\n", "i.toml").ok());
  CHECK(r.number("fovea.radius_px") == 40.0);
}

TEST_CASE("reset restores defaults and rebuild revisions count only rebuild params") {
  ParamRegistry r;
  REQUIRE(r.declareInt("aim.features", 25, 1, 64, "", "", ParamApply::Rebuild).ok());
  REQUIRE(r.declareFloat("aim.thr", 0.5, 0, 1, "", "").ok());
  const auto rb = r.rebuildRevision();
  REQUIRE(r.applyOverride("aim.thr=0.7").ok());
  CHECK(r.rebuildRevision() == rb);
  REQUIRE(r.applyOverride("aim.features=8").ok());
  CHECK(r.rebuildRevision() == rb + 1);
  r.resetAll();
  CHECK(r.integer("aim.features") == 25);
  CHECK(r.number("aim.thr") == 0.5);
  CHECK(r.find("aim.thr")->isDefault());
}
