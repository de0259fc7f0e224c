// ScrollShift (thesis 3.4.1, a pixel landmark): the horizontal displacement of the scrolling world
// between two processed frames, measured on the source frame's pixels. A column profile of the
// horizontal luminance gradient over a band of rows (the building facades under the roofs: walls and
// window columns are vertical, so small vertical camera moves barely change it) is matched against the
// previous frame's profile; the displacement with the smallest mean absolute difference wins. It
// feeds SpeedEstimator::addDisplacement, which applies the thesis's filtering (1-sd outliers, mean of
// 15, moving average of 10). Units: source-frame px (screen px) in and out. Not thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "sdk/ScanLine.h"

namespace saccade::agent::sdk {

struct ScrollShiftParams {
  int step = 2;                   // sample every step-th column and row (the rooftop frame is 2x logical)
  double maxShiftPx = 80;         // largest leftward displacement searched (screen px per frame pair)
  double rightwardPx = 2;         // largest rightward displacement searched (the world scrolls left)
  double minShiftPx = 0;          // > 0: only leftward displacements of at least this are searched
                                  // (rightwardPx is then ignored); callers that skip repeated frames
                                  // know every new frame moved (a periodic facade otherwise aliases to 0)
  int minOverlapPx = 48;          // at least this many screen px of columns must be compared
  double minContrast = 0.3;       // mean |gradient| (R+G+B units) below this: no texture, no estimate
  double maxResidual = 0.6;       // best cost / mean profile level above this: no reliable match
  double maxCostRatio = 0.6;      // best cost / median cost over all shifts above this: no distinct
                                  // minimum (a textureless or periodic band), no estimate
};

struct ScrollShiftResult {
  double dxPx = 0;       // displacement of the content (screen px, < 0 when it moved left)
  double cost = 0;       // mean |difference| at dxPx, relative to the profile's mean level
};

class ScrollShift {
 public:
  explicit ScrollShift(ScrollShiftParams params = {}) : m_params(params) {}
  void setParams(const ScrollShiftParams& p) { m_params = p; }
  const ScrollShiftParams& params() const { return m_params; }
  void reset() { m_prev.clear(); m_prevValid.clear(); m_repeat = false; }
  // One frame: rows [rowTop, rowBottom) of an RGBA8 image of width x height, columns inside `spans`
  // ([x0, x1) screen px; all columns when empty). Only columns inside the spans of both frames are
  // compared: the caller limits them to what moves with the world (the buildings, not the parallax
  // background in the gaps). Returns the displacement from the previous call's profile (nothing on
  // the first call, on a width change, without texture or with too few common columns). Columns with
  // an `occluders` pixel in the band (foreground that scrolls faster than the world) are left out too.
  std::optional<ScrollShiftResult> update(const uint8_t* rgba, int width, int height, int rowTop, int rowBottom,
                                          std::span<const std::pair<int, int>> spans = {},
                                          const ColourSet* occluders = nullptr);
  // The profile of the last call (one value per sampled column), for plots and tests.
  const std::vector<float>& profile() const { return m_prev; }
  // Which of those columns the last call compares (1: inside a span and no occluder pixel).
  const std::vector<uint8_t>& columnsUsed() const { return m_prevValid; }
  // The last call saw exactly the previous call's profile and columns: the same picture again (a
  // capture faster than the game draws: 84 fps of a 60 Hz game repeats ~30% of the frames). It
  // carries no motion (the caller skips it; update() measured it like any other frame).
  bool lastWasRepeat() const { return m_repeat; }

 private:
  ScrollShiftParams m_params;
  std::vector<float> m_prev, m_cur;
  std::vector<uint8_t> m_prevValid, m_curValid;  // per sampled column: inside a span
  std::vector<int32_t> m_luma, m_sum;             // one row's R+G+B per sampled column; the row sums
  bool m_repeat = false;
};

}  // namespace saccade::agent::sdk
