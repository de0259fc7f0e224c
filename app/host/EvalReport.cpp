// Vision fields of the eval JSON: see EvalReport.h.
#include "host/EvalReport.h"

#include <algorithm>

#include <nlohmann/json.hpp>

namespace saccade::host {

namespace {
const double* findMetric(const games::GameResult& g, const std::string& name) {
  for (const auto& [k, v] : g.metrics)
    if (k == name) return &v;
  return nullptr;
}
double metric(const games::GameResult& g, const std::string& name) {
  const double* v = findMetric(g, name);
  return v ? *v : 0.0;
}
}  // namespace

size_t pressBin(double pressMs) { return static_cast<size_t>(std::clamp(pressMs / 20.0, 0.0, kPressBins - 1.0)); }

std::string visionEvalJson(const games::EvalSummary& s, const std::string& json, const std::vector<int>& hist,
                           const std::string& backend, const std::string& frameMs) {
  auto j = nlohmann::json::parse(json);
  double presses = 0, pressSum = 0, rate = 0, rated = 0;
  for (const auto& g : s.perGame) {
    presses += metric(g, "jumps");
    pressSum += metric(g, "jumps") * metric(g, "press_ms_mean");
    if (const double* r = findMetric(g, "runner_rate")) {
      rate += *r;
      ++rated;
    }
  }
  j["press_ms_mean"] = presses > 0 ? pressSum / presses : 0.0;
  if (rated > 0) j["runner_rate_mean"] = rate / rated;  // absent under --vision off
  j["press_histogram_20ms"] = hist;
  j["backend"] = backend;
  j["frame_ms"] = frameMs;
  return j.dump(2);
}

}  // namespace saccade::host
