// Implementation of the CNN labelling rule (PatchLabels.h).
#include "host/PatchLabels.h"

namespace saccade::host {

namespace {

WorkingBox toWorking(const games::rooftop::TruthBox& b, float sx, float sy) {
  return {b.x * 2 * sx, b.y * 2 * sy, (b.x + b.w) * 2 * sx, (b.y + b.h) * 2 * sy};
}

}  // namespace

FrameObjects::FrameObjects(const games::rooftop::RooftopTruth& truth, int workW, int workH) {
  const float sx = static_cast<float>(workW) / static_cast<float>(games::kFrameWidth);
  const float sy = static_cast<float>(workH) / static_cast<float>(games::kFrameHeight);
  runner = toWorking(truth.runnerSprite, sx, sy);
  for (const auto& obj : truth.objects)
    (obj.cls == games::rooftop::ObjectClass::Bomb ? bombs : crates).push_back(toWorking(obj.box, sx, sy));
}

int FrameObjects::label(float x, float y, const PatchLabelRule& rule) const {
  const float in = -rule.inset;
  // The sprite box is twice as wide as the drawn figure: its sides get no label (see runnerInsetX).
  if (runner.contains(x, y, in)) return x >= runner.x0 + rule.runnerInsetX && x < runner.x1 - rule.runnerInsetX ? 0 : -1;
  for (const auto& b : bombs)
    if (b.contains(x, y, in)) return 2;
  for (const auto& b : crates)
    if (b.contains(x, y, in)) return 1;
  if (runner.contains(x, y, rule.margin)) return -1;
  for (const auto& b : bombs)
    if (b.contains(x, y, rule.margin)) return -1;
  for (const auto& b : crates)
    if (b.contains(x, y, rule.margin)) return -1;
  return 3;
}

}  // namespace saccade::host
