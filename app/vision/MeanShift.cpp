// Implementation of mean-shift localization (MeanShift.h). Neighbour queries use a uniform grid of
// bandwidth-sized cells, so a frame's 5,000 samples cluster in well under a millisecond.
#include "vision/MeanShift.h"

#include <cmath>
#include <unordered_map>

namespace saccade::vision {

core::Status declareMeanShiftParams(core::ParamRegistry& r) {
  SACCADE_TRY(r.declareFloat("meanshift.bandwidth_px", 20.0, 2.0, 200.0, "px", "Mean-shift bandwidth (flat kernel radius)."));
  SACCADE_TRY(r.declareFloat("meanshift.max_other_fraction", 0.5, 0.0, 1.0, "", "Clusters with more than this share of 'other' points around them are dropped."));
  SACCADE_TRY(r.declareInt("meanshift.min_support", 3, 1, 1000, "", "Clusters with fewer points of their class are dropped."));
  return {};
}

MeanShiftSettings MeanShiftSettings::from(const core::ParamRegistry& r) {
  MeanShiftSettings s;
  s.bandwidthPx = r.real("meanshift.bandwidth_px");
  s.maxOtherFraction = r.real("meanshift.max_other_fraction");
  s.minSupport = r.integer32("meanshift.min_support");
  return s;
}

namespace {

struct Grid {
  float cell;
  std::unordered_map<int64_t, std::vector<int>> cells;
  static int64_t key(int cx, int cy) { return (static_cast<int64_t>(cx) << 32) ^ static_cast<int64_t>(static_cast<uint32_t>(cy)); }
  Grid(const std::vector<core::Point2f>& pts, float c) : cell(c) {
    for (int i = 0; i < static_cast<int>(pts.size()); ++i)
      cells[key(static_cast<int>(std::floor(pts[static_cast<size_t>(i)].x / cell)),
                static_cast<int>(std::floor(pts[static_cast<size_t>(i)].y / cell)))]
          .push_back(i);
  }
  template <class F>
  void near(core::Point2f p, F&& f) const {
    const int cx = static_cast<int>(std::floor(p.x / cell)), cy = static_cast<int>(std::floor(p.y / cell));
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        auto it = cells.find(key(cx + dx, cy + dy));
        if (it != cells.end())
          for (int i : it->second) f(i);
      }
  }
};

float dist2(core::Point2f a, core::Point2f b) {
  const float dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy;
}

}  // namespace

MeanShiftResult meanShift(const std::vector<core::Point2f>& pts, float h, int maxIterations) {
  MeanShiftResult r;
  r.label.assign(pts.size(), -1);
  if (pts.empty()) return r;
  const Grid grid(pts, h);
  const float h2 = h * h;
  for (size_t i = 0; i < pts.size(); ++i) {
    core::Point2f m = pts[i];
    for (int it = 0; it < maxIterations; ++it) {
      double sx = 0, sy = 0;
      int n = 0;
      grid.near(m, [&](int j) {
        if (dist2(pts[static_cast<size_t>(j)], m) <= h2) {
          sx += pts[static_cast<size_t>(j)].x;
          sy += pts[static_cast<size_t>(j)].y;
          ++n;
        }
      });
      const core::Point2f next{static_cast<float>(sx / n), static_cast<float>(sy / n)};
      const bool done = dist2(next, m) < 1e-4f;
      m = next;
      if (done) break;
    }
    // Modes closer than half the bandwidth are the same mode.
    int label = -1;
    for (size_t k = 0; k < r.modes.size(); ++k)
      if (dist2(r.modes[k], m) < 0.25f * h2) { label = static_cast<int>(k); break; }
    if (label < 0) {
      label = static_cast<int>(r.modes.size());
      r.modes.push_back(m);
    }
    r.label[i] = label;
  }
  return r;
}

std::vector<core::DetectedObject> localizeObjects(const std::vector<core::SamplePoint>& samples,
                                                  const MeanShiftSettings& s) {
  std::vector<core::Point2f> others;
  for (const auto& p : samples)
    if (p.cls == core::ObjectClass::Other) others.push_back({p.x, p.y});
  const Grid otherGrid(others, s.bandwidthPx);
  const float h2 = s.bandwidthPx * s.bandwidthPx;
  std::vector<core::DetectedObject> out;
  for (auto cls : {core::ObjectClass::Runner, core::ObjectClass::NonLethal, core::ObjectClass::Lethal}) {
    std::vector<core::Point2f> pts;
    for (const auto& p : samples)
      if (p.cls == cls) pts.push_back({p.x, p.y});
    const MeanShiftResult ms = meanShift(pts, s.bandwidthPx, s.maxIterations);
    std::vector<double> sx(ms.modes.size(), 0), sy(ms.modes.size(), 0);
    std::vector<int> count(ms.modes.size(), 0);
    for (size_t i = 0; i < pts.size(); ++i) {
      const auto k = static_cast<size_t>(ms.label[i]);
      sx[k] += pts[i].x;
      sy[k] += pts[i].y;
      ++count[k];
    }
    for (size_t k = 0; k < ms.modes.size(); ++k) {
      if (count[k] < s.minSupport) continue;
      core::DetectedObject o;
      o.cls = cls;
      o.x = static_cast<float>(sx[k] / count[k]);
      o.y = static_cast<float>(sy[k] / count[k]);
      o.support = count[k];
      int otherNear = 0;
      otherGrid.near({o.x, o.y}, [&](int j) {
        if (dist2(others[static_cast<size_t>(j)], {o.x, o.y}) <= h2) ++otherNear;
      });
      o.clusterSize = o.support + otherNear;
      if (static_cast<float>(otherNear) > s.maxOtherFraction * static_cast<float>(o.clusterSize)) continue;
      out.push_back(o);
    }
  }
  return out;
}

}  // namespace saccade::vision
