// fit-jumps (JumpFit) on a perception log generated from the headless game through the SDK's
// PerceptionLogWriter: the fit recovers the game's jump physics, and the planner using the fitted
// file reproduces the game's jumps. Also the log reader's errors and the physics.toml round trip.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "JumpLogSim.h"
#include "PlannerPlay.h"
#include "sdk/JumpFit.h"
#include "sdk/JumpPlanner.h"

using namespace saccade::agent::sdk;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const char* name) {
  const fs::path d = fs::path(SACCADE_BINARY_DIR) / "tests" / "scratch";
  fs::create_directories(d);
  return d / name;
}
}  // namespace

TEST_CASE("fit-jumps recovers the rooftop jump physics from a simulated perception log") {
  const fs::path log = scratch("fit_jumps_unit.log");
  const int presses = saccade::tests::writeJumpLog(log.string(), saccade::tests::JumpLogSimOptions{});
  REQUIRE(presses == 72);
  auto records = readPerceptionLog(log.string());
  REQUIRE_MESSAGE(records.ok(), (records.ok() ? "" : records.error().message));
  auto fit = fitJumps(records.value(), JumpFitParams{});
  REQUIRE_MESSAGE(fit.ok(), (fit.ok() ? "" : fit.error().message));
  const JumpFitResult& r = fit.value();
  const JumpPhysics& p = r.physics;
  MESSAGE("jumps " << r.jumps.size() << " (discarded " << r.discarded << "); a(v) = " << p.a1 << " v^2 + " << p.a2 << " v + "
                   << p.a3 << "; apex = " << p.heightPerPress << " p + " << p.heightAtZeroPress << "; limit = "
                   << p.pressPerSpeed << " v; r(press,height) = " << p.corrPressHeight
                   << ", r(speed,height) = " << p.corrSpeedHeight << ", r(speed,a) = " << r.corrSpeedCurvature);
  CHECK(r.jumps.size() >= 60);
  // The game (simulated in RooftopWorld): h = 464 p + 38 working px; limit vx/2000 s = 2.34e-4 v.
  CHECK(p.heightPerPress == doctest::Approx(464).epsilon(0.10));
  CHECK(p.heightAtZeroPress == doctest::Approx(38).epsilon(0.35));
  CHECK(p.pressPerSpeed == doctest::Approx(2.34375e-4).epsilon(0.12));
  CHECK(p.corrPressHeight > 0.95);
  CHECK(p.corrSpeedHeight > 0.9);
  // Curvature: negative and flatter for faster (longer) jumps, between the tap and full-jump values.
  for (double v : {400.0, 900.0, 1500.0}) {
    CHECK(p.curvature(v) < -600);
    CHECK(p.curvature(v) > -1000);
  }
  CHECK(p.curvature(1500) > p.curvature(400));
  // The descent's speed cap (spec: 300 logical = 480 working px/s), from the long falls of big jumps.
  MESSAGE("descent cap " << p.maxFallPxPerS << " px/s from " << r.fallJumps << " falls");
  CHECK(r.fallJumps >= 3);
  CHECK(p.maxFallPxPerS == doctest::Approx(480).epsilon(0.10));
  // --curvature-order 1: a line through the same jumps (no v^2 term), in the same range.
  JumpFitParams linear;
  linear.curvatureOrder = 1;
  auto lin = fitJumps(records.value(), linear);
  REQUIRE(lin.ok());
  CHECK(lin->physics.a1 == 0.0);
  CHECK(lin->physics.a2 != 0.0);
  for (double v : {400.0, 900.0, 1500.0}) {
    CHECK(lin->physics.curvature(v) < -600);
    CHECK(lin->physics.curvature(v) > -1000);
  }

  // Round trip through physics.toml, then the planner with the fitted file reproduces apexes.
  const fs::path toml = scratch("physics_fit.toml");
  REQUIRE(saveJumpPhysics(p, toml.string()).ok());
  auto loaded = loadJumpPhysics(toml.string());
  REQUIRE(loaded.ok());
  CHECK(loaded->heightPerPress == doctest::Approx(p.heightPerPress));
  CHECK(loaded->fittedJumps == p.fittedJumps);
  CHECK(loaded->maxFallPxPerS == doctest::Approx(p.maxFallPxPerS));
  const JumpPlanner planner(loaded.value());
  for (double vLogical : {300.0, 500.0, 750.0}) {
    const double v = vLogical * kWorkPerLogicalX;
    for (double needed : {100.0, 140.0, 180.0}) {
      if (needed > planner.physics().maxHeight(v)) continue;
      const int frames = static_cast<int>(std::lround(planner.physics().pressForHeight(needed) * 60));
      CHECK(saccade::tests::apexOfHold(vLogical, frames) == doctest::Approx(needed).epsilon(0.12));
    }
  }
  // And it plays real levels of the game it was fitted to as well as with the defaults.
  const saccade::tests::JumpOutcome o = saccade::tests::playWithPlanner(planner, 12, 60 * 120);
  MESSAGE("with the fitted physics: " << o.landed << " of " << o.scored << " scored gap jumps landed on target");
  CHECK(o.scored >= 60);
  CHECK(o.landed >= 0.9 * o.scored);
}

TEST_CASE("a log without jumps, a malformed log and a missing log are errors with one line") {
  const fs::path empty = scratch("fit_jumps_nojumps.log");
  saccade::tests::JumpLogSimOptions o;
  o.arenas = 1;
  o.jumpsPerArena = 0;
  REQUIRE(saccade::tests::writeJumpLog(empty.string(), o) == 0);
  auto records = readPerceptionLog(empty.string());
  REQUIRE(records.ok());
  auto fit = fitJumps(records.value(), JumpFitParams{});
  REQUIRE_FALSE(fit.ok());
  CHECK(fit.error().message.find("only 0 usable jumps") != std::string::npos);

  auto missing = readPerceptionLog("/nonexistent/run.log");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message == "/nonexistent/run.log: cannot open perception log");
  auto notLog = parsePerceptionLog("hello\n", "x.log");
  REQUIRE_FALSE(notLog.ok());
  CHECK(notLog.error().message.rfind("x.log:1: not a saccade perception log", 0) == 0);
  const std::string head = std::string(kPerceptionLogMagic) + "\n" + kPerceptionLogColumns + "\n";
  auto shortRow = parsePerceptionLog(head + "1,1,2,3\n", "y.log");
  REQUIRE_FALSE(shortRow.ok());
  CHECK(shortRow.error().message == "y.log:3: expected 8 fields, got 4");
  auto badNum = parsePerceptionLog(head + "1,1,2,abc,0,0,0,0\n", "z.log");
  REQUIRE_FALSE(badNum.ok());
  CHECK(badNum.error().message == "z.log:3: malformed field");
  auto back = parsePerceptionLog(head + "5,1,2,3,0,0,0,0\n4,1,2,3,0,0,0,0\n", "w.log");
  REQUIRE_FALSE(back.ok());
  CHECK(back.error().message == "w.log:4: timestamps go backwards");
  PerceptionRecord r;
  r.tNs = 123;
  r.runnerFound = true;
  r.runnerX = 1.5;
  r.jumpHeld = true;
  r.pressNs = 7;
  auto one = parsePerceptionLog(head + PerceptionLogWriter::formatLine(r) + "\n", "v.log");
  REQUIRE(one.ok());
  REQUIRE(one->size() == 1);
  CHECK(one->at(0).tNs == 123);
  CHECK(one->at(0).runnerX == 1.5);
  CHECK(one->at(0).jumpHeld);
  CHECK(one->at(0).pressNs == 7);
}

TEST_CASE("physics.toml: defaults without a file, parse errors name file and line") {
  auto bad = parseJumpPhysics("[jump]\na1 = = 3\n", "p.toml");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.rfind("p.toml:2: ", 0) == 0);
  auto notNum = parseJumpPhysics("[jump]\na1 = \"x\"\n", "q.toml");
  REQUIRE_FALSE(notNum.ok());
  CHECK(notNum.error().message == "q.toml: jump.a1 is not a number");
  auto noTable = parseJumpPhysics("x = 1\n", "r.toml");
  REQUIRE_FALSE(noTable.ok());
  auto partial = parseJumpPhysics("[jump]\na3 = -800.0\n", "s.toml");
  REQUIRE(partial.ok());
  CHECK(partial->a3 == -800.0);
  CHECK(partial->heightPerPress == defaultRooftopPhysics().heightPerPress);
  CHECK_FALSE(loadJumpPhysics("/nonexistent/physics.toml").ok());
  auto intValue = parseJumpPhysics("[jump]\nmax_press_s = 1\n", "t.toml");
  REQUIRE(intValue.ok());
  CHECK(intValue->maxPressS == 1.0);
}

TEST_CASE("the shipped assets/rooftop/physics.toml loads") {
  auto p = loadJumpPhysics(std::string(SACCADE_SOURCE_DIR) + "/assets/rooftop/physics.toml");
  REQUIRE_MESSAGE(p.ok(), (p.ok() ? "" : p.error().message));
  CHECK(p->maxPressS == doctest::Approx(0.35));
  CHECK(p->curvature(800) < 0);
}
