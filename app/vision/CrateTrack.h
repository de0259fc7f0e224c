// The crate track (thesis 3.3.3, "track"): the world stands still while the camera scrolls, so a
// crate seen in one frame lies, in the next, where the world's displacement between the two frames
// moves it. The pipeline (both backends, on the host, after mean-shift) keeps tracks of the crate
// objects; a track the clustering found on track.crate_min_seen frames that this frame's objects
// miss becomes a tracked crate object at its predicted place (for at most track.crate_max_unseen
// frames in a row), which the crate localize step's grid (MeanShift.h) places and confirms: kept
// with at least track.crate_confirm_points grid points called non-lethal, or behind a foreground
// girder. The displacement is measured on the pixels (WorldShift: a window around each track on the
// sharp gray matched against the previous frame's), never taken from the game. Off by default
// (min_seen 0: it found few crates more for more false positives, app/vision/CNN.md). CPU only,
// deterministic: the same gray and objects give the same track on both backends.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "core/Blackboard.h"
#include "core/Params.h"
#include "vision/MeanShift.h"

namespace saccade::vision {

core::Status declareCrateTrackParams(core::ParamRegistry& registry);

struct CrateTrackSettings {
  int minSeen = 0;            // frames a crate is found by the clustering before the track carries it (0: the track is off)
  int maxUnseen = 2;          // frames in a row the track carries a crate the clustering does not find
  int confirmPoints = 5;      // grid points called non-lethal that a carried crate needs, unless behind a girder (0: none)
  int maxShiftPx = 208;       // largest leftward world displacement between two frames searched, working px
  int maxRisePx = 48;         // largest vertical displacement searched (either way), working px
  float matchPx = 20.0f;      // a crate object this close to a prediction is the predicted crate, found again, working px
  bool on() const { return minSeen > 0 && maxUnseen > 0; }
  static CrateTrackSettings from(const core::ParamRegistry& registry);
};

// The displacement of the scrolling world between consecutive frames, measured on the sharp gray
// around each of the previous frame's crates: a window of 40 x 44 working px around it (+-20 px in
// x, 16 above and 28 below its centre: the crate, its roof edge, a little facade; the sky beside a
// crate shows the parallax skyline, which moves otherwise) is matched against this frame by the
// mean gray difference capped at 0.15 (an occluder costs no more than that), at 4x4 block means over
// the whole range first, then at full resolution (every other pixel) within +-4 px of the three best
// block shifts; a shift counts only where 3/4 of the window stay on the image. Once measured, the
// next two frames search dx within +-8 px of the last median dx (the camera's x speed changes by
// less than a pixel a frame; a crate behind a girder then still gets its dy). Local windows,
// because the whole image is not the world: the parallax skyline moves at 0.01-0.1 and the
// foreground girders at 3 and 5 times the scroll, and a global match followed them on most frames
// (app/vision/CNN.md); one window per crate, because a joint match is biased where a crate's window
// leaves the image (the left edge) and others' do not.
class WorldShift {
 public:
  // One frame: for each point of `around` (the previous frame's, working px), the displacement of
  // the world around it since the previous call's frame (content at p then lies at p + shift now):
  // the searched shift with the smallest cost among those that keep 3/4 of its window on the image
  // (so a wrong one where the true shift takes the window off the image: what it predicts lies off
  // the image or is left to the confirmation look); nothing on the first call or after a size change.
  std::vector<std::optional<core::Point2f>> update(const GrayView& gray, const CrateTrackSettings& settings,
                                                   const std::vector<core::Point2f>& around);
  void reset() { m_prev.clear(), m_prevCoarse.clear(), m_prior.reset(); }

 private:
  std::optional<float> m_prior;             // the last measured dx (the median over its windows)
  int m_priorAge = 0;                       // frames since it was measured
  std::vector<float> m_prev, m_prevCoarse;  // the previous frame's gray and its 4x4 block means
  std::vector<float> m_curCoarse;           // this frame's block means
  int m_width = 0, m_height = 0;            // working size they were made from
};

class CrateTracker {
 public:
  // This frame's predictions, before the crate localize step: every track (a crate followed over
  // the previous frames) moved by the world's shift around it (measured on `gray`, which feeds the
  // shift every frame); those with no crate object of `objects` within matchPx, seen on at least
  // minSeen frames and unseen on fewer than maxUnseen frames in a row so far, and still on the
  // image, are returned: the crates this frame missed. Empty when the track is off, on the first
  // frame and after a frame index that does not increase (a seek, a rerun).
  std::vector<core::Point2f> predict(const GrayView& gray, int64_t frameIndex, const std::vector<core::DetectedObject>& objects,
                                     const CrateTrackSettings& settings);
  // This frame's final crate objects (after the localize step and the confirmation): each continues
  // the track whose prediction lies nearest within matchPx (seen again, or, a tracked object,
  // unseen once more) or starts one; tracks continued by none end.
  void update(const std::vector<core::DetectedObject>& objects, const CrateTrackSettings& settings);
  void reset() { m_shift.reset(), m_tracks.clear(), m_havePrevious = false; }
  // The first measured window's shift this frame (the Blackboard's worldShift), if any.
  std::optional<core::Point2f> lastShift() const { return m_lastShift; }

  struct Track {
    core::Point2f at;        // last frame's position; after predict(), this frame's prediction (working px)
    bool predicted = false;  // predict() measured a shift for it this frame
    int seen = 0;            // frames with a crate object of the clustering on it
    int unseen = 0;          // frames in a row carried by the track alone
  };
  const std::vector<Track>& tracks() const { return m_tracks; }

 private:
  WorldShift m_shift;
  std::vector<Track> m_tracks;
  std::optional<core::Point2f> m_lastShift;
  int64_t m_previousIndex = 0;
  bool m_havePrevious = false;
};

// Appends `predicted` to `objects` as tracked crate objects (support 0), for the crate localize
// step's grid to place and confirm.
void appendTrackedCrates(std::vector<core::DetectedObject>& objects, const std::vector<core::Point2f>& predicted);

}  // namespace saccade::vision
