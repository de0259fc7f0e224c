// Implementation of mean-shift localization (MeanShift.h). Neighbour queries use a uniform grid of
// bandwidth-sized cells, so a frame's 5,000 samples cluster in well under a millisecond.
#include "vision/MeanShift.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace saccade::vision {

core::Status declareMeanShiftParams(core::ParamRegistry& r) {
  SACCADE_TRY(r.declareFloat("meanshift.bandwidth_px", 20.0, 2.0, 200.0, "px", "Mean-shift bandwidth (flat kernel radius) of the runner points; also the radius within which 'other' points count against a runner cluster."));
  SACCADE_TRY(r.declareFloat("meanshift.crate_bandwidth_px", 20.0, 2.0, 200.0, "px", "The same for non-lethal (crate) points."));
  SACCADE_TRY(r.declareFloat("meanshift.bomb_bandwidth_px", 20.0, 2.0, 200.0, "px", "The same for lethal (bomb) points."));
  SACCADE_TRY(r.declareFloat("meanshift.max_other_fraction", 0.6, 0.0, 1.0, "", "Clusters with more than this share of 'other' points around them are dropped (the thesis: 0.5; 0.6 measured better with the shipped rooftop weights, assets/rooftop/cnn.md)."));
  SACCADE_TRY(r.declareInt("meanshift.min_support", 3, 1, 1000, "", "Clusters with fewer points of their class are dropped."));
  SACCADE_TRY(r.declareInt("meanshift.bomb_min_support", 20, 1, 1000, "", "The same for lethal (bomb) clusters: a bomb is large (the rooftop's 42 x 77 working px get ~200 samples), the lethal clutter clusters are small."));
  SACCADE_TRY(r.declareChoice("meanshift.runner_localize", {"centroid", "silhouette"}, "silhouette", "Runner position: the cluster centroid, or (the localize step) a fixed offset from the head of the dark silhouette found around it on the sharp gray image."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_window_px", 32.0, 4.0, 128.0, "px", "Half-side of the window around a runner centroid searched for its silhouette."));
  SACCADE_TRY(r.declareInt("meanshift.runner_link_px", 4, 1, 16, "px", "Dark pixels this close (Chebyshev, working px) belong to one silhouette (joins the head across the neck)."));
  SACCADE_TRY(r.declareBool("meanshift.runner_drop_fringe", true, "A dark-band pixel between a pixel darker than the band (a foreground girder) and one lighter than it, in its row or column, is the girder's resampled edge, not the runner: left out of the silhouettes (the edge's one-pixel line otherwise joins a runner touching the girder into a component too tall for a silhouette)."));
  SACCADE_TRY(r.declareInt("meanshift.runner_bridge_px", 8, 0, 64, "px", "Dark pixels on the two sides of at most this many occluder pixels in a row or a column (darker than runner_dark_min: a foreground girder, or its resampled edge) belong to one silhouette too: joins the runner's parts across the girders' diagonals and crossbar, 3-7 working px (0 = off)."));
  SACCADE_TRY(r.declareInt("meanshift.runner_head_px", 6, 1, 64, "px", "Rows at the top of the silhouette that make up the head anchor."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_head_dx_px", -6.0, -64.0, 64.0, "px", "Runner middle minus head centre, x (working px): fitted to the rooftop poses on seed 1 (the sprites: running 2.5 logical px = 5.3 working px, the jump and fall poses more; medians over 5,000 frames: running -3.8, jumping -6.8, falling -4.8; app/vision/CNN.md)."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_feet_dy_px", 16.8, -64.0, 64.0, "px", "Silhouette bottom minus runner middle, for a silhouette cut by the image's top edge (working px; the rooftop poses' feet 9-12 logical px below the sprite middle, mean 10.5 = 16.8 working px)."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_rise_trail_px", 12.0, 0.0, 1024.0, "px", "A silhouette cut by the image's top edge that reaches less than this far left of its top rows' centre is the jump pose (legs tucked: 6-11 working px on the rooftop runner; the fall pose 11-16), placed by runner_rise_dx_px and runner_rise_feet_dy_px (0: never)."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_rise_dx_px", -7.7, -64.0, 64.0, "px", "Runner middle minus the top rows' centre of the jump pose cut by the top edge (working px; the median over seed 1)."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_rise_feet_dy_px", 13.2, -64.0, 64.0, "px", "Silhouette bottom minus runner middle of the jump pose cut by the top edge (working px; the sprite's tucked feet 9 logical px below its middle; the median over seed 1)."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_head_half_width_px", 4.8, 0.0, 64.0, "px", "Head centre minus its left edge pixel (working px; the rooftop head is 5 logical px = 10.7 working px wide): used from the visible edge when an occluder darker than the runner hides the head's other side."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_head_dy_px", 18.8, -64.0, 64.0, "px", "Runner middle minus silhouette top, y (working px): fitted like runner_head_dx_px (medians: running 17.3, jumping 19.5, falling 19.3)."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_dark_min", 0.13, 0.0, 1.0, "", "Gray (sharp image, [0,1]) at or above which a pixel can belong to a silhouette (the rooftop runner is 0.145; the darker girders, 0.116, are not it and would merge with it)."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_dark_max", 0.16, 0.0, 1.0, "", "Gray (sharp image, [0,1]) at or below which a pixel belongs to a silhouette."));
  SACCADE_TRY(r.declareInt("meanshift.runner_min_pixels", 40, 1, 100000, "px", "Dark components with fewer pixels are not a silhouette."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_max_width_px", 50.0, 1.0, 1024.0, "px", "Dark components wider than this are background, not the runner."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_max_height_px", 44.0, 1.0, 1024.0, "px", "Dark components taller than this are background, not the runner."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_fragment_min_height_px", 17.0, 0.0, 1024.0, "px", "A silhouette at least this tall and at most runner_fragment_max_height_px (shorter than a whole figure, 28-39 working px on the rooftop runner) with a pixel darker than the band within 2 px (a foreground girder) is a part of the runner whose head the girder hides (mostly the fall pose's trailing leg beside a girder bar): placed from its bottom (runner_feet_dy_px) and its top rows' centre + runner_fragment_dx_px (0 = never)."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_fragment_max_height_px", 25.0, 0.0, 1024.0, "px", "See runner_fragment_min_height_px (working px)."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_fragment_dx_px", 1.0, -64.0, 64.0, "px", "Runner middle minus the top rows' centre of a part whose head a girder hides, x (working px; fitted on the fall-pose parts of 5,000 frames of seed 1: median +1.0)."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_stumble_trail_px", 28.0, 0.0, 1024.0, "px", "A silhouette reaching at least this far left of its head centre is the stumble pose (bent forward, the head at the front: 35 working px on the rooftop runner, the other poses 9-26), placed by runner_stumble_dx/dy_px from its head (0: never)."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_stumble_narrow_trail_px", 14.0, 0.0, 1024.0, "px", "A silhouette at most runner_stumble_max_height_px tall that reaches at least this far left of its head centre, with no pixel darker than the band right of its head rows, is the stumble pose too: its trail cut short by a girder on its left (18-25 working px on the rooftop runner; the running poses 16-27, but 32-37 tall, and 28-30 only with a girder cutting their front) (0: never)."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_stumble_max_height_px", 31.0, 0.0, 1024.0, "px", "The tallest silhouette runner_stumble_narrow_trail_px applies to (working px; the stumble pose is 28-31 tall on the rooftop runner, the other whole poses 32-39)."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_stumble_dx_px", -13.1, -64.0, 64.0, "px", "Runner middle minus head centre of the stumble pose, x (working px; median over the stumble frames of 5,000 of seed 1; the sprite: -6.6 logical px = -14 working px)."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_stumble_dy_px", 11.4, -64.0, 64.0, "px", "Runner middle minus silhouette top of the stumble pose, y (working px; the sprite: 6.5 logical px = 10.4 working px)."));
  SACCADE_TRY(r.declareFloat("meanshift.runner_prime_x_px", 256.0, 0.0, 8192.0, "px", "The runner prime: runner objects lie left of this x (working px; 0 = anywhere). Runner clusters beyond it are dropped; with no runner silhouette left of it, the silhouette is searched around the salient points there, then around a grid runner_window_px apart, and a whole figure replaces runner clusters without a silhouette (needs runner_localize = silhouette)."));
  SACCADE_TRY(r.declareInt("meanshift.runner_prime_whole_px", 150, 1, 100000, "px", "The prime's search ends at the first silhouette with at least this many pixels (the whole rooftop runner: 240-330 working px); with none that large, the largest found is the runner."));
  SACCADE_TRY(r.declareInt("meanshift.crate_recheck_samples", 100, 0, 400, "", "The crate recheck: a non-lethal cluster that the other-fraction rule drops gets this many more samples drawn around its centroid (salient.sample_sigma_px), classified by a second CNN pass; then every class is clustered again (0 = off)."));
  SACCADE_TRY(r.declareFloat("meanshift.crate_recheck_min_fraction", 0.5, 0.0, 1.0, "", "A rechecked cluster's new samples join the clustering only if at least this share of them is classified non-lethal (the second look confirms the crate); otherwise they are discarded and the cluster stays dropped."));
  SACCADE_TRY(r.declareInt("meanshift.crate_recheck_entry_px", 256, 0, 4096, "px", "The crate recheck also takes the non-lethal clusters below min_support whose centroid lies within this many working px of the image's right edge, where the scrolling world brings new crates in and the periphery gets few samples (0 = off)."));
  SACCADE_TRY(r.declareInt("meanshift.crate_localize_radius_px", 20, 0, 64, "px", "The crate localize step: a crate object moves to the mean of the points of a square grid of this half-side around it that one more CNN pass calls non-lethal (0 = off)."));
  SACCADE_TRY(r.declareInt("meanshift.crate_localize_step_px", 5, 1, 32, "px", "Spacing of the crate localize step's grid, working px."));
  return {};
}

MeanShiftSettings MeanShiftSettings::from(const core::ParamRegistry& r) {
  MeanShiftSettings s;
  s.bandwidthPx = r.real("meanshift.bandwidth_px");
  s.crateBandwidthPx = r.real("meanshift.crate_bandwidth_px");
  s.bombBandwidthPx = r.real("meanshift.bomb_bandwidth_px");
  s.maxOtherFraction = r.real("meanshift.max_other_fraction");
  s.minSupport = r.integer32("meanshift.min_support");
  s.bombMinSupport = r.integer32("meanshift.bomb_min_support");
  s.runnerSilhouette = r.choice("meanshift.runner_localize") == "silhouette";
  s.runnerWindowPx = r.real("meanshift.runner_window_px");
  s.runnerDarkMin = r.real("meanshift.runner_dark_min");
  s.runnerDarkMax = r.real("meanshift.runner_dark_max");
  s.runnerLinkPx = r.integer32("meanshift.runner_link_px");
  s.runnerDropFringe = r.flag("meanshift.runner_drop_fringe");
  s.runnerHeadPx = r.integer32("meanshift.runner_head_px");
  s.runnerBridgePx = r.integer32("meanshift.runner_bridge_px");
  s.runnerHeadDxPx = r.real("meanshift.runner_head_dx_px");
  s.runnerHeadDyPx = r.real("meanshift.runner_head_dy_px");
  s.runnerHeadHalfWidthPx = r.real("meanshift.runner_head_half_width_px");
  s.runnerFeetDyPx = r.real("meanshift.runner_feet_dy_px");
  s.runnerRiseTrailPx = r.real("meanshift.runner_rise_trail_px");
  s.runnerRiseDxPx = r.real("meanshift.runner_rise_dx_px");
  s.runnerRiseFeetDyPx = r.real("meanshift.runner_rise_feet_dy_px");
  s.runnerMinPixels = r.integer32("meanshift.runner_min_pixels");
  s.runnerMaxWidthPx = r.real("meanshift.runner_max_width_px");
  s.runnerMaxHeightPx = r.real("meanshift.runner_max_height_px");
  s.runnerFragmentMinHeightPx = r.real("meanshift.runner_fragment_min_height_px");
  s.runnerFragmentMaxHeightPx = r.real("meanshift.runner_fragment_max_height_px");
  s.runnerFragmentDxPx = r.real("meanshift.runner_fragment_dx_px");
  s.runnerStumbleTrailPx = r.real("meanshift.runner_stumble_trail_px");
  s.runnerStumbleNarrowTrailPx = r.real("meanshift.runner_stumble_narrow_trail_px");
  s.runnerStumbleMaxHeightPx = r.real("meanshift.runner_stumble_max_height_px");
  s.runnerStumbleDxPx = r.real("meanshift.runner_stumble_dx_px");
  s.runnerStumbleDyPx = r.real("meanshift.runner_stumble_dy_px");
  s.runnerPrimeXPx = r.real("meanshift.runner_prime_x_px");
  s.runnerPrimeWholePixels = r.integer32("meanshift.runner_prime_whole_px");
  s.crateRecheckSamples = r.integer32("meanshift.crate_recheck_samples");
  s.crateRecheckMinFraction = r.real("meanshift.crate_recheck_min_fraction");
  s.crateRecheckEntryPx = r.integer32("meanshift.crate_recheck_entry_px");
  s.crateLocalizeRadiusPx = r.integer32("meanshift.crate_localize_radius_px");
  s.crateLocalizeStepPx = r.integer32("meanshift.crate_localize_step_px");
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

namespace {
// The silhouette found in the window around a point: its box (working px, inclusive), its head
// centre x (the mean x of its top runnerHeadPx rows) and whether it touches a side of the window
// that is not the image's edge (the window cut it).
struct Silhouette {
  int x0, y0, x1, y1;
  double headX;
  double headMeanX;  // the top rows' mean x, whatever borders them
  bool occludedRight;  // a pixel darker than the band within 2 px right of the top rows
  bool cut;
  int pixels;
  bool fragment;  // a part whose head an occluder hides (MeanShiftSettings::runnerFragment*)
};

std::optional<Silhouette> findSilhouette(const GrayView& g, core::Point2f c, const MeanShiftSettings& s) {
  if (!g.valid()) return std::nullopt;
  const int r = static_cast<int>(s.runnerWindowPx);
  const int cx = static_cast<int>(std::lround(c.x)), cy = static_cast<int>(std::lround(c.y));
  const int x0 = std::max(0, cx - r), x1 = std::min(g.width - 1, cx + r);
  const int y0 = std::max(0, cy - r), y1 = std::min(g.height - 1, cy + r);
  if (x0 > x1 || y0 > y1) return std::nullopt;
  const int ww = x1 - x0 + 1, wh = y1 - y0 + 1, link = s.runnerLinkPx;
  // 0 = not dark, 1 = dark and not yet reached, 2 = reached, 3 = occluder (darker than the band).
  std::vector<uint8_t> m(static_cast<size_t>(ww) * static_cast<size_t>(wh));
  for (int y = 0; y < wh; ++y)
    for (int x = 0; x < ww; ++x) {
      const float v = g.at(x0 + x, y0 + y);
      m[static_cast<size_t>(y * ww + x)] = v < s.runnerDarkMin ? 3 : v <= s.runnerDarkMax ? 1 : 0;
    }
  // A girder's edge, resampled from the frame to working px, blends the girder with what lies
  // beside it into a one-pixel line that can fall in the dark band: such a pixel has the girder
  // (darker than the band) on one side and something lighter than the band on the other: it
  // counts as part of the occluder.
  if (s.runnerDropFringe) {
    const auto fringe = [&](int x, int y, int dx, int dy) {
      const int ax = x - dx, ay = y - dy, bx = x + dx, by = y + dy;
      if (ax < 0 || ay < 0 || bx >= g.width || by >= g.height) return false;
      const float a = g.at(ax, ay), b = g.at(bx, by);
      return (a < s.runnerDarkMin && b > s.runnerDarkMax) || (b < s.runnerDarkMin && a > s.runnerDarkMax);
    };
    for (int y = 0; y < wh; ++y)
      for (int x = 0; x < ww; ++x)
        if (auto& v = m[static_cast<size_t>(y * ww + x)]; v == 1 && (fringe(x0 + x, y0 + y, 1, 0) || fringe(x0 + x, y0 + y, 0, 1))) v = 3;
  }
  std::vector<int> stack, comp, best;
  for (int start = 0; start < ww * wh; ++start) {
    if (m[static_cast<size_t>(start)] != 1) continue;
    int bx0 = ww, by0 = wh, bx1 = -1, by1 = -1;
    comp.clear();
    stack.assign(1, start);
    m[static_cast<size_t>(start)] = 2;
    while (!stack.empty()) {  // dark pixels within `link` px of each other (Chebyshev) are one component
      const int i = stack.back();
      stack.pop_back();
      comp.push_back(i);
      const int x = i % ww, y = i / ww;
      bx0 = std::min(bx0, x), bx1 = std::max(bx1, x), by0 = std::min(by0, y), by1 = std::max(by1, y);
      for (int ny = std::max(0, y - link); ny <= std::min(wh - 1, y + link); ++ny)
        for (int nx = std::max(0, x - link); nx <= std::min(ww - 1, x + link); ++nx) {
          auto& v = m[static_cast<size_t>(ny * ww + nx)];
          if (v == 1) v = 2, stack.push_back(ny * ww + nx);
        }
      // Across an occluder: the first dark pixel beyond at most runnerBridgePx occluder pixels
      // straight right, left, down or up.
      for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
        int nx = x + dx, ny = y + dy, run = 0;
        while (run <= s.runnerBridgePx && nx >= 0 && ny >= 0 && nx < ww && ny < wh && m[static_cast<size_t>(ny * ww + nx)] == 3) nx += dx, ny += dy, ++run;
        if (run == 0 || run > s.runnerBridgePx || nx < 0 || ny < 0 || nx >= ww || ny >= wh) continue;
        auto& v = m[static_cast<size_t>(ny * ww + nx)];
        if (v == 1) v = 2, stack.push_back(ny * ww + nx);
      }
    }
    const bool fits = static_cast<float>(bx1 - bx0 + 1) <= s.runnerMaxWidthPx && static_cast<float>(by1 - by0 + 1) <= s.runnerMaxHeightPx;
    if (fits && static_cast<int>(comp.size()) >= s.runnerMinPixels && comp.size() > best.size()) best = comp;
  }
  if (best.empty()) return std::nullopt;
  int bx0 = ww, bx1 = -1, by0 = wh, by1 = -1;
  for (int i : best) bx0 = std::min(bx0, i % ww), bx1 = std::max(bx1, i % ww), by0 = std::min(by0, i / ww), by1 = std::max(by1, i / ww);
  // The head: the top `runnerHeadPx` rows. Its centre is their mean x, unless an occluder darker
  // than the silhouette (a girder drawn in front of the runner) borders the head on one side
  // only: then the head's visible far edge -+ runnerHeadHalfWidthPx (the mean of the visible part
  // lies off-centre there).
  double sx = 0;
  int n = 0, hx0 = ww, hx1 = -1;
  for (int i : best)
    if (i / ww < by0 + s.runnerHeadPx) sx += i % ww, ++n, hx0 = std::min(hx0, i % ww), hx1 = std::max(hx1, i % ww);
  auto occluderBeside = [&](int side) {  // side -1: left of the head, +1: right of it
    const int edge = side < 0 ? hx0 : hx1;
    for (int y = by0; y < std::min(wh, by0 + s.runnerHeadPx); ++y)
      for (int d = 1; d <= 2; ++d) {
        const int x = x0 + edge + side * d;
        if (x >= 0 && x < g.width && g.at(x, y0 + y) < s.runnerDarkMin) return true;
      }
    return false;
  };
  const bool occludedLeft = occluderBeside(-1), occludedRight = occluderBeside(1);
  double headX = sx / n;
  if (occludedRight && !occludedLeft) headX = static_cast<double>(hx0) + static_cast<double>(s.runnerHeadHalfWidthPx);
  if (occludedLeft && !occludedRight) headX = static_cast<double>(hx1) - static_cast<double>(s.runnerHeadHalfWidthPx);
  const bool cut = (bx0 == 0 && x0 > 0) || (by0 == 0 && y0 > 0) || (bx1 == ww - 1 && x1 < g.width - 1) || (by1 == wh - 1 && y1 < g.height - 1);
  const float height = static_cast<float>(by1 - by0 + 1);
  bool fragment = false;
  if (s.runnerFragmentMinHeightPx > 0 && height >= s.runnerFragmentMinHeightPx && height <= s.runnerFragmentMaxHeightPx)
    for (size_t k = 0; k < best.size() && !fragment; ++k) {
      const int x = x0 + best[k] % ww, y = y0 + best[k] / ww;
      for (int d = 1; d <= 2 && !fragment; ++d)
        for (const auto& [dx, dy] : {std::pair{d, 0}, std::pair{-d, 0}, std::pair{0, d}, std::pair{0, -d}}) {
          const int nx = x + dx, ny = y + dy;
          if (nx >= 0 && ny >= 0 && nx < g.width && ny < g.height && g.at(nx, ny) < s.runnerDarkMin) fragment = true;
        }
    }
  return Silhouette{x0 + bx0, y0 + by0, x0 + bx1, y0 + by1, x0 + headX, x0 + sx / n, occludedRight, cut, static_cast<int>(best.size()), fragment};
}

core::Point2f middleOf(const Silhouette& sil, const MeanShiftSettings& s) {
  // Anchor on the head: the top `runnerHeadPx` rows of the silhouette (arms and legs swing, the
  // head does not); the runner's middle lies at a fixed offset from it. A silhouette that starts
  // at the image's top row has its head (partly) off screen: its bottom, the feet, at the poses'
  // mean offset, is the better estimate of the height there. The stumble pose (bent forward, the
  // body trailing far behind the head, which lies lower and further forward in the sprite) has
  // offsets of its own. A part of the figure shorter than a whole one beside an occluder (its
  // head hidden behind it) is placed from its bottom too.
  if (sil.fragment) return {static_cast<float>(sil.headX) + s.runnerFragmentDxPx, static_cast<float>(sil.y1 + 1) - s.runnerFeetDyPx};
  if (sil.y0 == 0) {
    // High in a jump: rising (the jump pose: legs tucked under the body, its trail left of the
    // top rows' centre short; the feet higher) or falling (legs hanging, arms up).
    const bool rising = sil.headX - static_cast<double>(sil.x0) < static_cast<double>(s.runnerRiseTrailPx);
    return {static_cast<float>(sil.headX) + (rising ? s.runnerRiseDxPx : s.runnerHeadDxPx),
            static_cast<float>(sil.y1 + 1) - (rising ? s.runnerRiseFeetDyPx : s.runnerFeetDyPx)};
  }
  // The stumble pose: its trail reaches far left of the head, or (a girder on its left cutting the
  // trail short) less far but the figure is no taller than the pose, with nothing darker right of
  // the head (a running figure whose front a girder cuts looks alike). Its forearm reaches forward
  // within the head rows, so their far edge beside an occluder is the hand, not the head's: that
  // pose takes the rows' mean.
  const double trail = sil.headX - static_cast<double>(sil.x0);
  const bool stumble = (s.runnerStumbleTrailPx > 0 && trail >= static_cast<double>(s.runnerStumbleTrailPx)) ||
                       (s.runnerStumbleNarrowTrailPx > 0 && trail >= static_cast<double>(s.runnerStumbleNarrowTrailPx) &&
                        static_cast<float>(sil.y1 - sil.y0 + 1) <= s.runnerStumbleMaxHeightPx && !sil.occludedRight);
  if (stumble) return {static_cast<float>(sil.headMeanX) + s.runnerStumbleDxPx, static_cast<float>(sil.y0) + s.runnerStumbleDyPx};
  return {static_cast<float>(sil.headX) + s.runnerHeadDxPx, static_cast<float>(sil.y0) + s.runnerHeadDyPx};
}
}  // namespace

std::optional<core::Point2f> silhouetteMiddle(const GrayView& g, core::Point2f c, const MeanShiftSettings& s) {
  const auto sil = findSilhouette(g, c, s);
  if (!sil) return std::nullopt;
  return middleOf(*sil, s);
}

namespace {
// The silhouette found around `around`, searched again around the middle it gives: the first
// window (around a cluster centroid or a salient point, often on the torso, the feet or the floor
// edge) can cut off the head, the second one holds the whole figure. A silhouette that the first
// window cut (one around the feet holds only the legs, whose top is no head) is searched again
// around its box centre before its middle is taken. Also returns the silhouette that gave the
// middle.
struct RunnerFix {
  core::Point2f middle;
  Silhouette silhouette;
};
std::optional<RunnerFix> runnerMiddle(const GrayView& gray, core::Point2f around, const MeanShiftSettings& s) {
  auto sil = findSilhouette(gray, around, s);
  if (!sil) return std::nullopt;
  if (sil->cut)
    if (const auto whole = findSilhouette(gray, {0.5f * static_cast<float>(sil->x0 + sil->x1), 0.5f * static_cast<float>(sil->y0 + sil->y1)}, s)) sil = whole;
  RunnerFix fix{middleOf(*sil, s), *sil};
  if (const auto again = findSilhouette(gray, fix.middle, s)) fix = {middleOf(*again, s), *again};
  return fix;
}
}  // namespace

namespace {
// The clusters of one class: centroid, support (its points), cluster size (+ the other points
// within the class bandwidth of the centroid); `dropped` by the other-fraction rule. Clusters
// below min_support are left out.
struct ClassCluster {
  core::DetectedObject object;
  bool dropped = false;
};
std::vector<ClassCluster> classClusters(const std::vector<core::SamplePoint>& samples, const std::vector<core::Point2f>& others,
                                        core::ObjectClass cls, const MeanShiftSettings& s, int minSupportOverride = 0) {
  const float h = s.bandwidthFor(cls), h2 = h * h;
  const Grid otherGrid(others, h);
  std::vector<core::Point2f> pts;
  for (const auto& p : samples)
    if (p.cls == cls) pts.push_back({p.x, p.y});
  const MeanShiftResult ms = meanShift(pts, h, s.maxIterations);
  std::vector<double> sx(ms.modes.size(), 0), sy(ms.modes.size(), 0);
  std::vector<int> count(ms.modes.size(), 0);
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto k = static_cast<size_t>(ms.label[i]);
    sx[k] += pts[i].x;
    sy[k] += pts[i].y;
    ++count[k];
  }
  std::vector<ClassCluster> out;
  for (size_t k = 0; k < ms.modes.size(); ++k) {
    if (count[k] < (minSupportOverride > 0 ? minSupportOverride : cls == core::ObjectClass::Lethal ? s.bombMinSupport : s.minSupport)) continue;
    ClassCluster c;
    core::DetectedObject& o = c.object;
    o.cls = cls;
    o.x = static_cast<float>(sx[k] / count[k]);
    o.y = static_cast<float>(sy[k] / count[k]);
    o.support = count[k];
    int otherNear = 0;
    otherGrid.near({o.x, o.y}, [&](int j) {
      if (dist2(others[static_cast<size_t>(j)], {o.x, o.y}) <= h2) ++otherNear;
    });
    o.clusterSize = o.support + otherNear;
    c.dropped = static_cast<float>(otherNear) > s.maxOtherFraction * static_cast<float>(o.clusterSize);
    out.push_back(c);
  }
  return out;
}

std::vector<core::Point2f> otherPoints(const std::vector<core::SamplePoint>& samples) {
  std::vector<core::Point2f> others;
  for (const auto& p : samples)
    if (p.cls == core::ObjectClass::Other) others.push_back({p.x, p.y});
  return others;
}
}  // namespace

std::vector<core::Point2f> crateRecheckTargets(const std::vector<core::SamplePoint>& samples, const MeanShiftSettings& s, int width) {
  std::vector<core::Point2f> out;
  if (s.crateRecheckSamples <= 0) return out;
  const bool entry = s.crateRecheckEntryPx > 0 && width > 0;
  for (const auto& c : classClusters(samples, otherPoints(samples), core::ObjectClass::NonLethal, s, entry ? 1 : 0)) {
    const bool small = c.object.support < s.minSupport;
    if (small ? c.object.x >= static_cast<float>(width - s.crateRecheckEntryPx) : c.dropped) out.push_back({c.object.x, c.object.y});
  }
  return out;
}

void keepConfirmedRechecks(std::vector<core::SamplePoint>& samples, size_t firstRecheck, int perTarget, const MeanShiftSettings& s) {
  if (perTarget <= 0 || firstRecheck >= samples.size()) return;
  size_t out = firstRecheck;
  for (size_t t = firstRecheck; t < samples.size(); t += static_cast<size_t>(perTarget)) {
    const size_t end = std::min(samples.size(), t + static_cast<size_t>(perTarget));
    const auto crates = std::count_if(samples.begin() + static_cast<std::ptrdiff_t>(t), samples.begin() + static_cast<std::ptrdiff_t>(end),
                                      [](const core::SamplePoint& p) { return p.cls == core::ObjectClass::NonLethal; });
    if (static_cast<float>(crates) < s.crateRecheckMinFraction * static_cast<float>(end - t)) continue;
    for (size_t i = t; i < end; ++i) samples[out++] = samples[i];
  }
  samples.resize(out);
}

int crateLocalizeGridSize(const MeanShiftSettings& s) {
  if (s.crateLocalizeRadiusPx <= 0) return 0;
  const int side = 2 * (s.crateLocalizeRadiusPx / s.crateLocalizeStepPx) + 1;
  return side * side;
}

std::vector<core::SamplePoint> crateLocalizeSamples(const std::vector<core::DetectedObject>& objects, int W, int H,
                                                    const MeanShiftSettings& s) {
  std::vector<core::SamplePoint> out;
  if (crateLocalizeGridSize(s) == 0) return out;
  const int n = s.crateLocalizeRadiusPx / s.crateLocalizeStepPx, step = s.crateLocalizeStepPx;
  for (const auto& o : objects) {
    if (o.cls != core::ObjectClass::NonLethal) continue;
    const float cx = std::round(o.x), cy = std::round(o.y);
    for (int j = -n; j <= n; ++j)
      for (int i = -n; i <= n; ++i) {
        core::SamplePoint p;
        p.x = std::clamp(cx + static_cast<float>(i * step), 0.0f, static_cast<float>(W - 1));
        p.y = std::clamp(cy + static_cast<float>(j * step), 0.0f, static_cast<float>(H - 1));
        out.push_back(p);
      }
  }
  return out;
}

void applyCrateLocalize(std::vector<core::DetectedObject>& objects, const std::vector<core::SamplePoint>& grid,
                        const MeanShiftSettings& s) {
  const auto per = static_cast<size_t>(crateLocalizeGridSize(s));
  if (per == 0) return;
  size_t t = 0;
  for (auto& o : objects) {
    if (o.cls != core::ObjectClass::NonLethal) continue;
    if (t + per > grid.size()) break;  // the CNN's capacity cut the grid
    double sx = 0, sy = 0;
    int n = 0;
    for (size_t i = t; i < t + per; ++i)
      if (grid[i].cls == core::ObjectClass::NonLethal) sx += grid[i].x, sy += grid[i].y, ++n;
    if (n >= s.minSupport) o.x = static_cast<float>(sx / n), o.y = static_cast<float>(sy / n);
    t += per;
  }
}

std::vector<core::DetectedObject> localizeObjects(const std::vector<core::SamplePoint>& samples,
                                                  const MeanShiftSettings& s, const GrayView& gray,
                                                  const std::vector<core::SalientPoint>& salient) {
  const bool primed = s.runnerPrimeXPx > 0;
  const auto inPrime = [&](core::Point2f p) { return !primed || p.x < s.runnerPrimeXPx; };
  const std::vector<core::Point2f> others = otherPoints(samples);
  std::vector<core::DetectedObject> out;
  int seenRunners = 0, blindRunners = 0;  // runner objects in the prime with / without a silhouette (the centroid kept)
  for (auto cls : {core::ObjectClass::Runner, core::ObjectClass::NonLethal, core::ObjectClass::Lethal})
    for (auto& c : classClusters(samples, others, cls, s)) {
      if (c.dropped) continue;
      core::DetectedObject& o = c.object;
      bool seen = false;
      if (cls == core::ObjectClass::Runner && s.runnerSilhouette)
        if (const auto fix = runnerMiddle(gray, {o.x, o.y}, s)) o.x = fix->middle.x, o.y = fix->middle.y, seen = true;
      if (cls == core::ObjectClass::Runner && !inPrime({o.x, o.y})) continue;
      if (cls == core::ObjectClass::Runner) ++(seen ? seenRunners : blindRunners);
      out.push_back(o);
    }
  // The runner prime's search: no runner cluster in the primed region has a silhouette, so look
  // for one around its salient points, most salient first, then (none of them giving a whole
  // figure: the runner in a hallway, dark on the dark interior, is seldom salient) around the
  // points of a grid over the prime, runnerWindowPx apart. The first with at least
  // runnerPrimeWholePixels pixels (a whole figure) ends the search, else the largest one wins
  // (the runner's figure, not a girder's blended fringe). A point inside the best silhouette's box
  // so far would find that silhouette again: skipped. Runner clusters without a silhouette (the
  // CNN's runner on hallway clutter) give way to a whole figure only. Support = the samples (any
  // class) within the runner bandwidth.
  if (primed && s.runnerSilhouette && gray.valid() && seenRunners == 0) {
    std::optional<RunnerFix> best;
    const auto whole = [&] { return best && best->silhouette.pixels >= s.runnerPrimeWholePixels; };
    const auto searchAt = [&](core::Point2f p) {
      if (!inPrime(p) || (best && p.x >= static_cast<float>(best->silhouette.x0) && p.x <= static_cast<float>(best->silhouette.x1) &&
                          p.y >= static_cast<float>(best->silhouette.y0) && p.y <= static_cast<float>(best->silhouette.y1)))
        return;
      const auto fix = runnerMiddle(gray, p, s);
      if (fix && inPrime(fix->middle) && (!best || fix->silhouette.pixels > best->silhouette.pixels)) best = fix;
    };
    for (size_t i = 0; i < salient.size() && !whole(); ++i) searchAt({salient[i].x, salient[i].y});
    const float step = s.runnerWindowPx, xEnd = std::min(s.runnerPrimeXPx, static_cast<float>(gray.width));
    for (float y = 0.5f * step; y < static_cast<float>(gray.height) && !whole(); y += step)
      for (float x = 0.5f * step; x < xEnd && !whole(); x += step) searchAt({x, y});
    if (best && (blindRunners == 0 || whole())) {
      std::erase_if(out, [](const core::DetectedObject& o) { return o.cls == core::ObjectClass::Runner; });
      core::DetectedObject o;
      o.cls = core::ObjectClass::Runner;
      o.x = best->middle.x, o.y = best->middle.y;
      const float h2 = s.bandwidthPx * s.bandwidthPx;
      o.support = static_cast<int>(std::count_if(samples.begin(), samples.end(), [&](const auto& p) { return dist2({p.x, p.y}, best->middle) <= h2; }));
      o.clusterSize = o.support;
      out.push_back(o);
    }
  }
  return out;
}

}  // namespace saccade::vision
