// JumpPhysics implementation: derived quantities and the physics.toml reader/writer (toml++; its
// parse errors are caught here so nothing throws out of the SDK).
#include "sdk/JumpPhysics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

namespace saccade::agent::sdk {

double JumpPhysics::maxPress(double speedPxPerS) const {
  const double bySpeed = pressPerSpeed > 0 ? pressPerSpeed * std::max(0.0, speedPxPerS) : maxPressS;
  return std::clamp(bySpeed, minPressS, maxPressS);
}

double JumpPhysics::effectivePress(double pressS, double speedPxPerS) const {
  return std::clamp(pressS, minPressS, maxPress(speedPxPerS));
}

double JumpPhysics::heightForPress(double pressS, double speedPxPerS) const {
  return heightPerPress * effectivePress(pressS, speedPxPerS) + heightAtZeroPress;
}

double JumpPhysics::pressForHeight(double heightPx) const {
  return heightPerPress > 0 ? (heightPx - heightAtZeroPress) / heightPerPress : maxPressS;
}

double JumpPhysics::heightAt(double a, double b, double t) const {
  const double tCap = a < 0 && maxFallPxPerS > 0 ? (b + maxFallPxPerS) / (-2.0 * a) : t;  // y' = 2 a t + b = -maxFall
  if (t <= tCap) return a * t * t + b * t;
  return a * tCap * tCap + b * tCap - maxFallPxPerS * (t - tCap);
}

JumpPhysics defaultRooftopPhysics() {
  // Spec, logical px: a press rises at 0.65*300 px/s for 0.08 s, then at 300 px/s, then decelerates
  // from 300 px/s at 1200 px/s^2 (+37.5 px): h = 300 p + 29.1 logical = 480 p + 46.6 working (x1.6).
  // The 60 Hz simulation quantizes presses to frames; jumps simulated in RooftopWorld (6..21 frames
  // held) give h = 464 p + 38.3 working px, used here. Presses under 0.1 s rise at the slow speed
  // only and fall below the line, so min_press_s is 0.1 (6 frames).
  // Hold limit vx/2000 s with vx in logical px/s = v/(2.1333*2000) with v in working px/s.
  // Curvature: gravity 1200 logical = 1920 working px/s^2 would give a = -960 for a pure parabola;
  // the constant-speed rise and the capped fall make a least-squares parabola flatter, more so for
  // long (fast-runner) jumps: -929 for a tap, -820 for 0.2 s, -679 for 0.35 s; a(v) interpolates the
  // longest press at each speed (simulated: v = 213 -> -912, 853 -> -804, 1493 -> -679 working px/s).
  JumpPhysics p;
  p.a1 = 0.0;
  p.a2 = 0.18;
  p.a3 = -950.0;
  p.heightPerPress = 464.0;
  p.heightAtZeroPress = 38.3;
  p.pressPerSpeed = 1.0 / (2000.0 * 2.0 * 1024.0 / 960.0);
  p.maxPressS = 0.35;
  p.minPressS = 0.1;
  p.maxFallPxPerS = 300.0 * 1.6;  // vertical speed cap 300 logical px/s
  return p;
}

core::Result<JumpPhysics> parseJumpPhysics(const std::string& text, const std::string& sourceName) {
  toml::table root;
  try {
    root = toml::parse(text, sourceName);
  } catch (const toml::parse_error& err) {
    return core::makeError(core::ErrorCode::BadInput, sourceName + ":" + std::to_string(err.source().begin.line) +
                                                          ": " + std::string(err.description()));
  }
  const toml::table* jump = root["jump"].as_table();
  if (!jump) return core::makeError(core::ErrorCode::BadInput, sourceName + ": no [jump] table");
  JumpPhysics p = defaultRooftopPhysics();
  p.source = sourceName;
  std::string bad;
  auto num = [&](const char* key, double& out) {
    const toml::node* n = jump->get(key);
    if (!n) return;
    if (auto v = n->value<double>()) {
      if (std::isfinite(*v)) { out = *v; return; }
    }
    if (bad.empty()) bad = key;
  };
  num("a1", p.a1);
  num("a2", p.a2);
  num("a3", p.a3);
  num("height_per_press", p.heightPerPress);
  num("height_at_zero_press", p.heightAtZeroPress);
  num("press_per_speed", p.pressPerSpeed);
  num("max_press_s", p.maxPressS);
  num("min_press_s", p.minPressS);
  num("max_fall_px_s", p.maxFallPxPerS);
  num("corr_press_height", p.corrPressHeight);
  num("corr_speed_height", p.corrSpeedHeight);
  double jumps = 0;
  num("fitted_jumps", jumps);
  p.fittedJumps = static_cast<int>(jumps);
  if (!bad.empty()) return core::makeError(core::ErrorCode::BadInput, sourceName + ": jump." + bad + " is not a number");
  if (!(p.maxPressS > 0) || !(p.minPressS > 0) || p.minPressS > p.maxPressS)
    return core::makeError(core::ErrorCode::BadInput, sourceName + ": need 0 < min_press_s <= max_press_s");
  if (!(p.maxFallPxPerS > 0)) return core::makeError(core::ErrorCode::BadInput, sourceName + ": max_fall_px_s must be > 0");
  if (!(p.heightPerPress > 0)) return core::makeError(core::ErrorCode::BadInput, sourceName + ": height_per_press must be > 0");
  return p;
}

core::Result<JumpPhysics> loadJumpPhysics(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::makeError(core::ErrorCode::BadInput, path + ": cannot open physics file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseJumpPhysics(ss.str(), path);
}

std::string toToml(const JumpPhysics& p) {
  auto f = [](double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    std::string s(buf);
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
    return s;
  };
  std::ostringstream o;
  o << "# Jump physics (agent/sdk/JumpPhysics.h). Working px (1024x256), heights above take-off, s.\n"
    << "# Written by `saccade fit-jumps`; the JumpPlanner reads it.\n"
    << "[jump]\n"
    << "a1 = " << f(p.a1) << "  # a(v) = a1 v^2 + a2 v + a3, px/s^2, v in px/s\n"
    << "a2 = " << f(p.a2) << "\n"
    << "a3 = " << f(p.a3) << "\n"
    << "height_per_press = " << f(p.heightPerPress) << "  # apex px per s of effective press\n"
    << "height_at_zero_press = " << f(p.heightAtZeroPress) << "  # px\n"
    << "press_per_speed = " << f(p.pressPerSpeed) << "  # press limit = min(max_press_s, this * v), s per px/s\n"
    << "max_press_s = " << f(p.maxPressS) << "\n"
    << "min_press_s = " << f(p.minPressS) << "\n"
    << "max_fall_px_s = " << f(p.maxFallPxPerS) << "  # the descent's speed cap, px/s\n"
    << "fitted_jumps = " << p.fittedJumps << "\n"
    << "corr_press_height = " << f(p.corrPressHeight) << "\n"
    << "corr_speed_height = " << f(p.corrSpeedHeight) << "\n";
  return o.str();
}

core::Status saveJumpPhysics(const JumpPhysics& physics, const std::string& path) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return core::makeError(core::ErrorCode::BadInput, path + ": cannot write physics file");
    out << toToml(physics);
    out.flush();
    if (!out) return core::makeError(core::ErrorCode::Runtime, path + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    return core::makeError(core::ErrorCode::BadInput, path + ": cannot write physics file");
  return {};
}

}  // namespace saccade::agent::sdk
