// HeadlessAgent: plays a reference game with the vision agent under the headless timing model of
// the design (virtual clock): the game steps at exactly 60 Hz; each agent frame costs a modelled
// processing time (--frame-ms, default 12 ms = the thesis's 84 fps, or the measured pipeline
// time); the agent sees the last frame rendered before its capture time; key events take effect
// at their timestamps (a HOLD is released exactly duration later, between game ticks if need be).
// The evaluator side: it reads ground truth for the score and the perception figures only.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "Evaluate.h"
#include "core/Blackboard.h"
#include "core/Params.h"
#include "host/AgentPlugin.h"
#include "host/PerceptBuilder.h"
#include "saccade/agent.h"
#include "vision/VisionPipeline.h"

namespace saccade::host {

struct HeadlessOptions {
  double frameMs = 12.0;     // modelled processing time per agent frame; <= 0: the measured time
  double capM = 50000;       // a game reaching this distance ends, counted as capped
  double maxGameS = 3600;    // guard: a game longer than this ends as capped
  std::string tracePath;     // if set: one JSON line per agent frame (truth vs perception, notes)
  bool runPipeline = true;   // false (eval --vision off): the agent gets the frame and an empty
                             // Blackboard; for agents deciding on frame pixels only (fast sweeps)
  // If set: called with (distance m, game time s) every progressEveryS of game time while a game
  // runs (a long game under the full pipeline takes minutes of wall time).
  std::function<void(double, double)> onProgress;
  double progressEveryS = 30;
};

class HeadlessAgent {
 public:
  HeadlessAgent(std::unique_ptr<vision::VisionPipeline> pipeline, std::unique_ptr<AgentPlugin> plugin,
                core::ParamRegistry& params, HeadlessOptions options);
  // One whole game from `seed`: distance and cause from ground truth, plus metrics (jumps, mean
  // press ms, runner detection rate, frames, agent fps in game time, game-over seen by the agent).
  core::Result<games::GameResult> play(uint64_t seed);
  // Every press duration (ms) of the games played so far.
  const std::vector<double>& pressMs() const { return m_pressMs; }
  // The agent's share of the games played so far: frames, and the calling thread's CPU time spent
  // on the percept build and the plugin's tick (what the live loop adds after the pipeline). A
  // timing, so not in the per-game metrics (those are the same on every run).
  int64_t agentFrames() const { return m_agentFrames; }
  int64_t agentCpuNs() const { return m_agentCpuNs; }

 private:
  std::unique_ptr<vision::VisionPipeline> m_pipeline;
  std::unique_ptr<AgentPlugin> m_plugin;
  core::ParamRegistry& m_params;
  HeadlessOptions m_options;
  PerceptBuilder m_percept;
  std::vector<double> m_pressMs;
  int64_t m_agentFrames = 0, m_agentCpuNs = 0;
};

}  // namespace saccade::host
