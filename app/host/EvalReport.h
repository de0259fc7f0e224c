// The vision agent's fields of an eval JSON (beyond games/Evaluate.h's summary), computed the same
// way by `saccade eval` and by `saccade eval-merge` from the per-game figures, so a merged sweep
// reports exactly what one run over all its seeds would.
#pragma once

#include <string>
#include <vector>

#include "Evaluate.h"

namespace saccade::host {

// Press-duration histogram (thesis Fig. 24): 20 ms bins, the last one collects >= 380 ms.
constexpr int kPressBins = 20;
size_t pressBin(double pressMs);

// Adds press_ms_mean (over all presses: per-game press_ms_mean weighted by jumps), runner_rate_mean
// (over the games that ran the pipeline; absent under --vision off),
// press_histogram_20ms, backend and frame_ms to the summary JSON text.
std::string visionEvalJson(const games::EvalSummary& summary, const std::string& json,
                           const std::vector<int>& pressHistogram, const std::string& backend,
                           const std::string& frameMs);

}  // namespace saccade::host
