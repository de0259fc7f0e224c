// JumpPhysics: the learned jump constants of one game (thesis 3.4.2), loaded from
// assets/<game>/physics.toml (written by `saccade fit-jumps`) and read by the JumpPlanner.
// Units: working px (1024x256 image; heights are px above the take-off point, up positive), s.
#pragma once

#include <string>

#include "core/Result.h"

namespace saccade::agent::sdk {

struct JumpPhysics {
  // Curvature of the parabola y(t) = a t^2 + b t fitted to a jump made at speed v (working px/s):
  // a(v) = a1 v^2 + a2 v + a3 (working px/s^2, negative). Thesis eq. (3).
  double a1 = 0.0;
  double a2 = 0.18;
  double a3 = -950.0;
  // Apex height (working px) from the effective press time p (s): h = heightPerPress * p + heightAtZeroPress.
  double heightPerPress = 464.0;
  double heightAtZeroPress = 38.3;
  // The press stops acting after min(maxPressS, pressPerSpeed * v): faster runners jump higher
  // (the thesis's speed <-> max height correlation). pressPerSpeed in s per (working px/s).
  double pressPerSpeed = 2.34375e-4;
  double maxPressS = 0.35;          // thesis: pressing longer than 350 ms has no effect
  double minPressS = 0.1;           // shorter presses do not follow the height line (rooftop: 6 frames)
  // The descent never gets faster than this (working px/s; a terminal speed): past it the path falls
  // on a line, above the parabola. fit-jumps: the median descent rate late in long jumps.
  double maxFallPxPerS = 480.0;
  // Fit provenance (0 / empty for the built-in defaults).
  int fittedJumps = 0;
  double corrPressHeight = 0.0;     // Pearson r, effective press vs apex height
  double corrSpeedHeight = 0.0;     // Pearson r, speed vs apex height of the saturated (longest) presses
  std::string source = "defaults";  // file it came from

  double curvature(double speedPxPerS) const { return (a1 * speedPxPerS + a2) * speedPxPerS + a3; }
  double maxPress(double speedPxPerS) const;                    // s, the longest press that still acts
  double effectivePress(double pressS, double speedPxPerS) const;
  double heightForPress(double pressS, double speedPxPerS) const;  // apex, working px
  double maxHeight(double speedPxPerS) const { return heightForPress(maxPressS, speedPxPerS); }
  double pressForHeight(double heightPx) const;                 // s (unclamped inverse)
  // Height at t s after take-off of the path y = a t^2 + b t with its descent capped at maxFallPxPerS.
  double heightAt(double a, double b, double t) const;
};

// The rooftop defaults, derived from shared/spec/rooftop.md (gravity 1200 logical px/s^2, rise
// 0.65*300 px/s for 0.08 s then 300 px/s, hold limit min(0.35, vx/2000)), converted to working px
// (x 2.1333, y 1.6 working px per logical px); see agent/README.md for the derivation.
JumpPhysics defaultRooftopPhysics();

// TOML in/out ([jump] table). Errors name the file (and line for parse errors); BadInput.
core::Result<JumpPhysics> loadJumpPhysics(const std::string& path);
core::Result<JumpPhysics> parseJumpPhysics(const std::string& text, const std::string& sourceName);
std::string toToml(const JumpPhysics& physics);
core::Status saveJumpPhysics(const JumpPhysics& physics, const std::string& path);

}  // namespace saccade::agent::sdk
