// The shipped parameter presets (assets/presets/*.toml): each loads into the vision registry,
// "default" is exactly the declared defaults, and "eval" changes only what it says it changes.
#include <doctest/doctest.h>

#include <string>

#include "core/Params.h"
#include "vision/SalientPoints.h"
#include "vision/VisionParams.h"

using namespace saccade;

namespace {
std::string presetFile(const char* name) { return std::string(SACCADE_SOURCE_DIR) + "/assets/presets/" + name + ".toml"; }
}  // namespace

TEST_CASE("the default preset is exactly the registry's defaults") {
  core::ParamRegistry declared, loaded;
  REQUIRE(vision::declareVisionParams(declared).ok());
  REQUIRE(vision::declareVisionParams(loaded).ok());
  // Move every parameter off its default first, so one the file leaves out shows as a difference.
  for (const core::Param& p : declared.params()) {
    const core::ParamSpec& spec = p.spec;
    double other = spec.defaultValue;
    switch (spec.type) {
      case core::ParamType::Bool: other = 1.0 - spec.defaultValue; break;
      case core::ParamType::Choice: other = spec.defaultValue == 0.0 ? 1.0 : 0.0; break;
      default: other = spec.defaultValue == spec.minValue ? spec.maxValue : spec.minValue; break;
    }
    if (spec.type == core::ParamType::Choice && spec.choices.size() < 2) continue;
    if (other == spec.defaultValue) continue;
    REQUIRE(loaded.setNumber(spec.name, other).ok());
  }
  const auto st = loaded.loadTomlFile(presetFile("default"));
  REQUIRE_MESSAGE(st.ok(), st.error().message);
  CHECK(loaded.toToml() == declared.toToml());
}

TEST_CASE("the eval preset loads, thins the CNN sampling and lowers the clusters' support with it") {
  core::ParamRegistry declared, loaded;
  REQUIRE(vision::declareVisionParams(declared).ok());
  REQUIRE(vision::declareVisionParams(loaded).ok());
  const auto st = loaded.loadTomlFile(presetFile("eval"));
  REQUIRE_MESSAGE(st.ok(), st.error().message);
  const auto d = vision::SalientSettings::from(declared), e = vision::SalientSettings::from(loaded);
  CHECK(e.maxPoints * e.samplesPerPoint < d.maxPoints * d.samplesPerPoint);
  CHECK(loaded.integer("meanshift.bomb_min_support") < declared.integer("meanshift.bomb_min_support"));
  CHECK(loaded.integer("meanshift.min_support") < declared.integer("meanshift.min_support"));
  // Everything else stays at its default.
  REQUIRE(loaded.applyOverride("salient.samples_per_point=" + std::to_string(d.samplesPerPoint)).ok());
  REQUIRE(loaded.applyOverride("meanshift.bomb_min_support=" + std::to_string(declared.integer("meanshift.bomb_min_support"))).ok());
  REQUIRE(loaded.applyOverride("meanshift.min_support=" + std::to_string(declared.integer("meanshift.min_support"))).ok());
  CHECK(loaded.toToml() == declared.toToml());
}
