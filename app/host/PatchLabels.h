// The CNN's labelling rule from the rooftop game's ground truth, shared by `collect-patches` (which
// labels its training patches with it) and `accuracy` (which scores the pipeline's classified
// samples with it). Reads truth: host-side training/evaluation code only, never vision/agent code.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "rooftop/RooftopGame.h"

namespace saccade::host {

struct WorkingBox {
  float x0, y0, x1, y1;  // working px
  // Inside the box grown by `margin` px on every side (a negative margin shrinks it).
  bool contains(float x, float y, float margin = 0) const {
    return x >= x0 - margin && x < x1 + margin && y >= y0 - margin && y < y1 + margin;
  }
};

struct PatchLabelRule {
  float inset = 3.0f;    // object classes: the centre lies at least this far inside the box, working px
  float margin = 12.0f;  // other: the centre lies at least this far outside every box, working px
  // Runner: the centre also lies this far inside the sprite box's left and right edges, working px.
  // The 24-px-wide sprite box holds a figure ~12 px wide (the hitbox's columns, 6 logical px in from
  // each side = 12.8 working px): 16 keeps runner centres >= 3 px inside the figure's columns, and
  // the sprite's sides are left unlabelled (their patches hold half a figure). 3 = the old rule.
  float runnerInsetX = 16.0f;
};

// The objects of one frame in working px: truth boxes (logical 480x160 px) x2 to frame px, then
// x (workW / 960, workH / 320). The runner is its drawn 24x24 sprite box, not its hitbox.
struct FrameObjects {
  WorkingBox runner;
  std::vector<WorkingBox> crates, bombs;
  FrameObjects(const games::rooftop::RooftopTruth& truth, int workW, int workH);
  // CnnClass of a patch centred at (x, y) working px: 0 runner, 2 lethal, 1 non-lethal (in that
  // priority), 3 other, or -1 for an ambiguous centre (between `inset` inside a box and `margin`
  // outside it, or on the runner sprite's sides beyond `runnerInsetX`) that gets no label.
  int label(float x, float y, const PatchLabelRule& rule) const;
};

// The pixels of a frame that foreground occluders (the rooftop girders) hide: those where the
// frame as drawn differs from a render of the same state without them (both RGBA, frame px). The
// truth boxes still list a hidden object; `collect-patches` takes no object label where most of a
// centre's neighbourhood is hidden (its patch shows the girder, not the object).
class OcclusionMask {
 public:
  OcclusionMask() = default;
  OcclusionMask(std::span<const uint8_t> drawn, std::span<const uint8_t> withoutOccluders, int width, int height);
  // Fraction of the 11x11 working-px neighbourhood of (x, y) that is hidden; the working image is
  // workW x workH for the whole frame. 0 for an empty mask.
  double hiddenFraction(float x, float y, int workW, int workH) const;

 private:
  std::vector<uint8_t> m_hidden;
  int m_width = 0, m_height = 0;
};

}  // namespace saccade::host
