// Implementation of the crate track (CrateTrack.h).
#include "vision/CrateTrack.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace saccade::vision {

core::Status declareCrateTrackParams(core::ParamRegistry& r) {
  SACCADE_TRY(r.declareInt("track.crate_min_seen", 0, 0, 1000, "frames", "The crate track: a crate the clustering found on at least this many frames is carried, moved by the world's displacement measured on the pixels, onto frames that miss it (0 = off, the default: on the rooftop frames it found 1-2 crates more per 1,000 for 0.03-0.05 more false positives a frame, app/vision/CNN.md)."));
  SACCADE_TRY(r.declareInt("track.crate_max_unseen", 2, 0, 1000, "frames", "The crate track carries a crate on at most this many frames in a row without the clustering finding it (0 = off)."));
  SACCADE_TRY(r.declareInt("track.crate_confirm_points", 5, 0, 10000, "", "A carried crate is kept only where at least this many points of the crate localize step's grid around it are called non-lethal, or behind a foreground girder (0: no confirmation; needs meanshift.crate_localize_radius_px)."));
  SACCADE_TRY(r.declareInt("track.crate_max_shift_px", 208, 0, 4096, "px", "Largest leftward displacement of the world between two frames the crate track searches (working px; the rooftop camera's top speed moves it ~200 px in 7 ticks)."));
  SACCADE_TRY(r.declareInt("track.crate_max_rise_px", 48, 0, 1024, "px", "Largest vertical displacement of the world between two frames the crate track searches, either way (working px)."));
  SACCADE_TRY(r.declareFloat("track.crate_match_px", 20.0, 0.0, 1024.0, "px", "A crate object this close to a predicted crate is that crate, found again (working px)."));
  return {};
}

CrateTrackSettings CrateTrackSettings::from(const core::ParamRegistry& r) {
  CrateTrackSettings s;
  s.minSeen = r.integer32("track.crate_min_seen");
  s.maxUnseen = r.integer32("track.crate_max_unseen");
  s.confirmPoints = r.integer32("track.crate_confirm_points");
  s.maxShiftPx = r.integer32("track.crate_max_shift_px");
  s.maxRisePx = r.integer32("track.crate_max_rise_px");
  s.matchPx = r.real("track.crate_match_px");
  return s;
}

namespace {

constexpr int kCoarse = 4;       // block side of the coarse gray the first search runs on, working px
constexpr int kHalfWindow = 20;  // half-width of the window around each previous crate that is matched, working px
constexpr int kWindowUp = 16, kWindowDown = 28;  // its rows above and below the crate's centre (below: its roof edge and the facade)
constexpr int kPriorPx = 8;     // with a recent shift, dx is searched within this of it, working px
constexpr int kPriorFrames = 2;  // a shift this many frames old is still the prior
constexpr float kTruncate = 0.15f;  // gray differences are capped here: an occluder (a foreground girder) costs no more than this

// Means of f x f blocks of `in` (w x h; remainder rows and columns left out).
void blockMeans(const float* in, int w, int h, int f, std::vector<float>& out) {
  const int ow = w / f, oh = h / f;
  out.assign(static_cast<size_t>(ow) * static_cast<size_t>(oh), 0.0f);
  const float norm = 1.0f / static_cast<float>(f * f);
  for (int y = 0; y < oh * f; ++y) {
    const float* row = in + static_cast<size_t>(y) * static_cast<size_t>(w);
    float* o = out.data() + static_cast<size_t>(y / f) * static_cast<size_t>(ow);
    for (int x = 0; x < ow * f; ++x) o[x / f] += row[x] * norm;
  }
}

// Mean truncated |cur(p + d) - prev(p)| over the pixels p of the windows (every `stride`-th pixel)
// whose p + d lies on the image; infinity when fewer than 3/4 of them do.
float windowCost(const float* prev, const float* cur, int w, int h, const std::vector<std::array<int, 4>>& windows, int stride,
                 int dx, int dy) {
  double sum = 0;
  int64_t n = 0, all = 0;
  for (const auto& [x0, y0, x1, y1] : windows)
    for (int y = y0; y < y1; y += stride) {
      const int yc = y + dy;
      all += (x1 - x0 + stride - 1) / stride;
      if (yc < 0 || yc >= h) continue;
      const float* pr = prev + static_cast<size_t>(y) * static_cast<size_t>(w);
      const float* cr = cur + static_cast<size_t>(yc) * static_cast<size_t>(w);
      const int xs = std::max(x0, -dx), xe = std::min(x1, w - dx);
      for (int x = x0 + ((xs - x0 + stride - 1) / stride) * stride; x < xe; x += stride, ++n) sum += std::min(std::abs(cr[x + dx] - pr[x]), kTruncate);
    }
  if (4 * n < 3 * all || n == 0) return std::numeric_limits<float>::infinity();
  return static_cast<float>(sum / static_cast<double>(n));
}

}  // namespace

std::vector<std::optional<core::Point2f>> WorldShift::update(const GrayView& gray, const CrateTrackSettings& s,
                                                             const std::vector<core::Point2f>& around) {
  std::vector<std::optional<core::Point2f>> out(around.size());
  if (!gray.valid() || gray.width < 4 * kCoarse || gray.height < 4 * kCoarse) {
    reset();
    return out;
  }
  const int W = gray.width, H = gray.height, cw = W / kCoarse, ch = H / kCoarse;
  blockMeans(gray.data, W, H, kCoarse, m_curCoarse);
  if (!m_prev.empty() && m_width == W && m_height == H)
    for (size_t k = 0; k < around.size(); ++k) {
      // The window in the previous frame, at both scales.
      const int x = static_cast<int>(std::lround(around[k].x)), y = static_cast<int>(std::lround(around[k].y));
      const std::array<int, 4> f{std::max(0, x - kHalfWindow), std::max(0, y - kWindowUp), std::min(W, x + kHalfWindow),
                                 std::min(H, y + kWindowDown)};
      if (f[2] - f[0] < kCoarse || f[3] - f[1] < kCoarse) continue;
      const std::vector<std::array<int, 4>> fine{f};
      const std::vector<std::array<int, 4>> coarse{{f[0] / kCoarse, f[1] / kCoarse, f[2] / kCoarse, f[3] / kCoarse}};
      // Coarse: every block shift in range; the three best (at least two blocks apart) are refined
      // at full resolution within +-kCoarse px, on every other pixel.
      int dxMin = -(s.maxShiftPx + kCoarse - 1) / kCoarse, dxMax = 1;
      const int dyMax = (s.maxRisePx + kCoarse - 1) / kCoarse;
      if (m_prior && m_priorAge <= kPriorFrames) {  // the camera's x speed changes slowly: search around the last shift
        const int lo = static_cast<int>(std::floor((*m_prior - kPriorPx) / kCoarse)), hi = static_cast<int>(std::ceil((*m_prior + kPriorPx) / kCoarse));
        dxMin = std::max(dxMin, lo), dxMax = std::min(dxMax, hi);
        if (dxMin > dxMax) dxMin = -(s.maxShiftPx + kCoarse - 1) / kCoarse, dxMax = 1;
      }
      struct Candidate { float cost; int dx, dy; };
      std::vector<Candidate> all;
      for (int dy = -dyMax; dy <= dyMax; ++dy)
        for (int dx = dxMin; dx <= dxMax; ++dx)
          if (const float c = windowCost(m_prevCoarse.data(), m_curCoarse.data(), cw, ch, coarse, 1, dx, dy); std::isfinite(c))
            all.push_back({c, dx, dy});
      std::stable_sort(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });
      std::vector<Candidate> picked;
      for (const auto& c : all) {
        if (picked.size() == 3) break;
        if (std::none_of(picked.begin(), picked.end(), [&](const Candidate& p) { return std::abs(p.dx - c.dx) < 2 && std::abs(p.dy - c.dy) < 2; }))
          picked.push_back(c);
      }
      float best = std::numeric_limits<float>::infinity();
      for (const auto& c : picked)
        for (int dy = c.dy * kCoarse - kCoarse; dy <= c.dy * kCoarse + kCoarse; ++dy)
          for (int dx = c.dx * kCoarse - kCoarse; dx <= c.dx * kCoarse + kCoarse; ++dx)
            if (const float cost = windowCost(m_prev.data(), gray.data, W, H, fine, 2, dx, dy); cost < best)
              best = cost, out[k] = core::Point2f{static_cast<float>(dx), static_cast<float>(dy)};
    }
  std::vector<float> dxs;
  for (const auto& o : out)
    if (o) dxs.push_back(o->x);
  if (!dxs.empty()) {
    std::nth_element(dxs.begin(), dxs.begin() + static_cast<std::ptrdiff_t>(dxs.size() / 2), dxs.end());
    m_prior = dxs[dxs.size() / 2], m_priorAge = 0;
  } else {
    ++m_priorAge;
  }
  m_prev.assign(gray.data, gray.data + static_cast<size_t>(W) * static_cast<size_t>(H));
  std::swap(m_prevCoarse, m_curCoarse);
  m_width = W, m_height = H;
  return out;
}

std::vector<core::Point2f> CrateTracker::predict(const GrayView& gray, int64_t frameIndex,
                                                 const std::vector<core::DetectedObject>& objects, const CrateTrackSettings& s) {
  std::vector<core::Point2f> out;
  m_lastShift.reset();
  if (!s.on()) {
    reset();
    return out;
  }
  if (m_havePrevious && frameIndex <= m_previousIndex) reset();
  m_previousIndex = frameIndex;
  m_havePrevious = true;
  std::vector<core::Point2f> around;
  for (const auto& t : m_tracks) around.push_back(t.at);
  const auto shifts = m_shift.update(gray, s, around);
  const float m2 = s.matchPx * s.matchPx;
  for (size_t k = 0; k < m_tracks.size(); ++k) {
    Track& t = m_tracks[k];
    t.predicted = shifts[k].has_value();
    if (!t.predicted) continue;
    if (!m_lastShift) m_lastShift = shifts[k];
    t.at = {t.at.x + shifts[k]->x, t.at.y + shifts[k]->y};
    const core::Point2f p = t.at;
    if (t.seen < s.minSeen || t.unseen >= s.maxUnseen) continue;
    if (p.x < 0 || p.y < 0 || p.x >= static_cast<float>(gray.width) || p.y >= static_cast<float>(gray.height)) continue;
    const bool found = std::any_of(objects.begin(), objects.end(), [&](const core::DetectedObject& o) {
      return o.cls == core::ObjectClass::NonLethal && (o.x - p.x) * (o.x - p.x) + (o.y - p.y) * (o.y - p.y) <= m2;
    });
    if (!found) out.push_back(p);
  }
  return out;
}

void CrateTracker::update(const std::vector<core::DetectedObject>& objects, const CrateTrackSettings& s) {
  if (!s.on()) return;
  const float m2 = s.matchPx * s.matchPx;
  std::vector<Track> next;
  std::vector<uint8_t> used(m_tracks.size(), 0);
  for (const auto& o : objects) {
    if (o.cls != core::ObjectClass::NonLethal) continue;
    int best = -1;
    float bestD = m2;
    for (size_t k = 0; k < m_tracks.size(); ++k) {
      if (used[k] || !m_tracks[k].predicted) continue;
      const float d = (o.x - m_tracks[k].at.x) * (o.x - m_tracks[k].at.x) + (o.y - m_tracks[k].at.y) * (o.y - m_tracks[k].at.y);
      if (d <= bestD) bestD = d, best = static_cast<int>(k);
    }
    Track t;
    if (best >= 0) used[static_cast<size_t>(best)] = 1, t = m_tracks[static_cast<size_t>(best)];
    t.at = {o.x, o.y};
    t.predicted = false;
    if (o.tracked) ++t.unseen;
    else ++t.seen, t.unseen = 0;
    next.push_back(t);
  }
  m_tracks = std::move(next);
}

void appendTrackedCrates(std::vector<core::DetectedObject>& objects, const std::vector<core::Point2f>& predicted) {
  for (const auto& p : predicted) {
    core::DetectedObject o;
    o.cls = core::ObjectClass::NonLethal;
    o.x = p.x, o.y = p.y;
    o.tracked = true;
    objects.push_back(o);
  }
}

}  // namespace saccade::vision
