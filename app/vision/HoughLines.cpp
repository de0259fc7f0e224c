// Implementation of the shared Hough logic (HoughLines.h).
#include "vision/HoughLines.h"

#include <algorithm>
#include <cmath>

namespace saccade::vision {

using core::ParamApply;

core::Status declareHoughParams(core::ParamRegistry& r) {
  SACCADE_TRY(r.declareFloat("hough.window_deg", 2.0, 0.0, 20.0, "deg", "Half-width of the angle windows around 0 and 90 degrees.", ParamApply::Rebuild));
  SACCADE_TRY(r.declareFloat("hough.step_deg", 0.5, 0.05, 5.0, "deg", "Angle step inside a window.", ParamApply::Rebuild));
  SACCADE_TRY(r.declareInt("hough.min_length_px", 100, 5, 4096, "px", "Shortest line segment kept."));
  SACCADE_TRY(r.declareFloat("hough.max_gap_fraction", 0.15, 0.0, 1.0, "", "Segments whose gaps total more than this fraction of their length are discarded."));
  SACCADE_TRY(r.declareInt("hough.split_gap_px", 12, 1, 512, "px", "A gap longer than this ends a segment."));
  SACCADE_TRY(r.declareInt("hough.tolerance_px", 1, 0, 5, "px", "How far off the line an edge pixel may be and still count."));
  SACCADE_TRY(r.declareInt("hough.max_segments", 10, 1, 64, "", "Most segments reported per frame."));
  SACCADE_TRY(r.declareInt("hough.max_points", 65536, 1024, 1 << 22, "", "Capacity of the edge-point list.", ParamApply::Rebuild));
  return {};
}

HoughSettings HoughSettings::from(const core::ParamRegistry& r) {
  HoughSettings s;
  s.windowDeg = r.real("hough.window_deg");
  s.stepDeg = r.real("hough.step_deg");
  s.minLengthPx = r.integer32("hough.min_length_px");
  s.maxGapFraction = r.real("hough.max_gap_fraction");
  s.splitGapPx = r.integer32("hough.split_gap_px");
  s.tolerancePx = r.integer32("hough.tolerance_px");
  s.maxSegments = r.integer32("hough.max_segments");
  s.maxPoints = r.integer32("hough.max_points");
  return s;
}

HoughGeometry HoughGeometry::make(int width, int height, const HoughSettings& s) {
  HoughGeometry g;
  const int half = static_cast<int>(std::floor(s.windowDeg / s.stepDeg + 1e-4f));
  g.anglesPerWindow = std::min(2 * half + 1, 127);
  g.nAngles = 2 * g.anglesPerWindow;
  const int halfN = (g.anglesPerWindow - 1) / 2;
  for (int w = 0; w < 2; ++w)
    for (int k = -halfN; k <= halfN; ++k) {
      const double deg = (w == 0 ? 0.0 : 90.0) + k * static_cast<double>(s.stepDeg);
      const double rad = deg * 3.14159265358979323846 / 180.0;
      g.angleDeg.push_back(static_cast<float>(deg));
      g.cosSin.push_back(static_cast<float>(std::cos(rad)));
      g.cosSin.push_back(static_cast<float>(std::sin(rad)));
    }
  // |rho| <= diagonal; negative rho occurs for angles just below 0 deg.
  const int diag = static_cast<int>(std::ceil(std::hypot(width, height))) + 1;
  g.rhoOffset = diag;
  g.nRho = 2 * diag + 1;
  g.minVotes = static_cast<uint32_t>(std::ceil(static_cast<float>(s.minLengthPx) * (1.0f - s.maxGapFraction)));
  return g;
}

std::vector<HoughPeak> orderPeaks(std::span<const uint32_t> words, uint32_t count) {
  std::vector<HoughPeak> peaks;
  const size_t n = std::min<size_t>(count, words.size() / 2);
  peaks.reserve(n);
  for (size_t i = 0; i < n; ++i) peaks.push_back({words[2 * i] & 0xffu, words[2 * i] >> 8, words[2 * i + 1]});
  std::sort(peaks.begin(), peaks.end(), [](const HoughPeak& a, const HoughPeak& b) {
    if (a.votes != b.votes) return a.votes > b.votes;
    if (a.angle != b.angle) return a.angle < b.angle;
    return a.rhoBin < b.rhoBin;
  });
  return peaks;
}

namespace {

// std::lround for the walk's coordinates without the libm call: half away from zero (exact: the
// fraction v - trunc(v) is representable); far-off values clamp (they hit nothing anyway).
int roundHalfAway(float v) {
  v = std::clamp(v, -1e8f, 1e8f);
  int i = static_cast<int>(v);
  const float frac = v - static_cast<float>(i);
  if (frac >= 0.5f) ++i;
  else if (frac <= -0.5f) --i;
  return i;
}

bool duplicates(const core::LineSegment& a, const core::LineSegment& b, int tolerance) {
  if (a.horizontal != b.horizontal) return false;
  // Perpendicular offset between the lines at the middle of a, and overlap along the walk axis.
  const float mid = a.horizontal ? (a.x0 + a.x1) * 0.5f : (a.y0 + a.y1) * 0.5f;
  auto crossAt = [&](const core::LineSegment& s) {
    if (s.horizontal) return s.x1 == s.x0 ? s.y0 : s.y0 + (s.y1 - s.y0) * (mid - s.x0) / (s.x1 - s.x0);
    return s.y1 == s.y0 ? s.x0 : s.x0 + (s.x1 - s.x0) * (mid - s.y0) / (s.y1 - s.y0);
  };
  if (std::abs(crossAt(a) - crossAt(b)) > static_cast<float>(2 * tolerance + 2)) return false;
  const float a0 = a.horizontal ? a.x0 : a.y0, a1 = a.horizontal ? a.x1 : a.y1;
  const float b0 = b.horizontal ? b.x0 : b.y0, b1 = b.horizontal ? b.x1 : b.y1;
  const float overlap = std::min(a1, b1) - std::max(a0, b0);
  return overlap > 0.5f * std::min(a1 - a0, b1 - b0);
}

}  // namespace

std::vector<core::LineSegment> extractSegments(const std::vector<HoughPeak>& peaks, const HoughGeometry& g,
                                               std::span<const uint32_t> mask, int W, int H,
                                               const HoughSettings& s) {
  std::vector<core::LineSegment> out;
  auto edgeAt = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < W && y < H && mask[static_cast<size_t>(y) * static_cast<size_t>(W) + static_cast<size_t>(x)] != 0;
  };
  for (const HoughPeak& p : peaks) {
    if (static_cast<int>(out.size()) >= s.maxSegments) break;
    if (p.angle >= static_cast<uint32_t>(g.nAngles)) continue;
    const bool horizontal = static_cast<int>(p.angle) >= g.anglesPerWindow;
    const float c = g.cosSin[2 * p.angle], sn = g.cosSin[2 * p.angle + 1];
    const float rho = static_cast<float>(static_cast<int>(p.rhoBin) - g.rhoOffset);
    const int n = horizontal ? W : H;
    // Position across the line for walk coordinate t.
    auto across = [&](int t) {
      return horizontal ? (rho - static_cast<float>(t) * c) / sn : (rho - static_cast<float>(t) * sn) / c;
    };
    auto hit = [&](int t) {
      const int a = roundHalfAway(across(t));
      for (int d = -s.tolerancePx; d <= s.tolerancePx; ++d)
        if (horizontal ? edgeAt(t, a + d) : edgeAt(a + d, t)) return true;
      return false;
    };
    int start = -1, last = -1, hits = 0;
    auto finish = [&]() {
      if (start < 0) return;
      const int length = last - start + 1;
      const int gaps = length - hits;
      if (length >= s.minLengthPx && static_cast<float>(gaps) <= s.maxGapFraction * static_cast<float>(length)) {
        core::LineSegment seg;
        seg.horizontal = horizontal;
        seg.angleDeg = g.angleDeg[p.angle];
        seg.lengthPx = length;
        seg.gapPx = gaps;
        seg.votes = p.votes;
        if (horizontal) {
          seg.x0 = static_cast<float>(start);
          seg.x1 = static_cast<float>(last);
          seg.y0 = across(start);
          seg.y1 = across(last);
        } else {
          seg.y0 = static_cast<float>(start);
          seg.y1 = static_cast<float>(last);
          seg.x0 = across(start);
          seg.x1 = across(last);
        }
        const bool dup = std::any_of(out.begin(), out.end(),
                                     [&](const core::LineSegment& o) { return duplicates(seg, o, s.tolerancePx); });
        if (!dup && static_cast<int>(out.size()) < s.maxSegments) out.push_back(seg);
      }
      start = -1;
      hits = 0;
    };
    for (int t = 0; t < n; ++t) {
      if (!hit(t)) continue;
      if (start >= 0 && t - last - 1 > s.splitGapPx) finish();
      if (start < 0) start = t;
      last = t;
      ++hits;
    }
    finish();
  }
  return out;
}

}  // namespace saccade::vision
