// Implementation of the CNN labelling rule (PatchLabels.h).
#include "host/PatchLabels.h"

#include <algorithm>
#include <cstring>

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

OcclusionMask::OcclusionMask(std::span<const uint8_t> drawn, std::span<const uint8_t> withoutOccluders, int width,
                             int height)
    : m_hidden(static_cast<size_t>(width) * static_cast<size_t>(height)), m_width(width), m_height(height) {
  for (size_t i = 0; i < m_hidden.size(); ++i)
    m_hidden[i] = std::memcmp(&drawn[4 * i], &withoutOccluders[4 * i], 4) != 0 ? 1 : 0;
}

double OcclusionMask::hiddenFraction(float x, float y, int workW, int workH) const {
  if (m_hidden.empty()) return 0.0;
  const float sx = static_cast<float>(m_width) / static_cast<float>(workW);
  const float sy = static_cast<float>(m_height) / static_cast<float>(workH);
  const int x0 = std::max(0, static_cast<int>((x - 5) * sx)), x1 = std::min(m_width, static_cast<int>((x + 6) * sx));
  const int y0 = std::max(0, static_cast<int>((y - 5) * sy)), y1 = std::min(m_height, static_cast<int>((y + 6) * sy));
  size_t n = 0, hidden = 0;
  for (int yy = y0; yy < y1; ++yy)
    for (int xx = x0; xx < x1; ++xx, ++n) hidden += m_hidden[static_cast<size_t>(yy) * static_cast<size_t>(m_width) + static_cast<size_t>(xx)];
  return n ? static_cast<double>(hidden) / static_cast<double>(n) : 0.0;
}

}  // namespace saccade::host
