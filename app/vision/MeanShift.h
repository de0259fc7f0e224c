// Localization by mean-shift (thesis 3.3.3): the classified sample points of each object class are
// clustered separately with a flat kernel (bandwidth 20 px, one parameter per class); a cluster is
// dropped when "other" points make up more than half of the points around it. Centroids become
// Blackboard objects; a runner centroid is then refined on the pixels (the localize step: the
// head anchor of its dark silhouette in the sharp gray image), and the runner prime keeps runner
// objects in the left part of the image, searching the silhouette there when the CNN found none
// with a silhouette.
// The crate recheck: dropped non-lethal clusters (and those below min support near the right edge,
// where crates scroll in) are the targets of a second CNN pass that the pipeline runs
// (crateRecheckTargets, keepConfirmedRechecks) before the final clustering.
// The crate localize step: after it, a grid around each crate object, classified by one more CNN
// pass, moves the object onto the crate (crateLocalizeSamples, applyCrateLocalize).
// CPU only (the thesis did it on the CPU too); shared by both backends, which both hand it the
// sharp gray and the salient points.
#pragma once

#include <optional>
#include <vector>

#include "core/Blackboard.h"
#include "core/Params.h"

namespace saccade::vision {

core::Status declareMeanShiftParams(core::ParamRegistry& registry);

struct MeanShiftSettings {
  float bandwidthPx = 20.0f;       // flat-kernel radius, working px (runner; the default)
  float crateBandwidthPx = 20.0f;  // the same for non-lethal (crate) and lethal (bomb) points
  float bombBandwidthPx = 20.0f;
  float maxOtherFraction = 0.6f;   // drop a cluster if other points exceed this share within its bandwidth (thesis 0.5)
  int minSupport = 3;              // clusters with fewer points of their class are noise
  int bombMinSupport = 20;        // the same for lethal clusters (bombs are large, lethal clutter small)
  int maxIterations = 30;
  // The runner's localize step: the runner centroid moves to the point `runnerHeadDx/Dy` from the
  // head of the dark silhouette found inside a window around it on the sharp gray image (samples
  // follow saliency, which sits on the head and torso, so the plain centroid is biased up-right).
  bool runnerSilhouette = true;
  float runnerWindowPx = 32.0f;    // half-side of the search window, working px
  float runnerDarkMin = 0.13f;     // gray at or above which (darker: the girders, 0.116; the runner 0.145) ...
  float runnerDarkMax = 0.16f;     // ... and at or below which a pixel belongs to a silhouette
  int runnerLinkPx = 4;            // dark pixels this close are one component
  int runnerBridgePx = 8;          // dark pixels on the two sides of at most this many occluder pixels in a row or column are one component too
  bool runnerDropFringe = true;    // band pixels between an occluder and a lighter pixel (a girder's resampled edge) count as the occluder
  int runnerHeadPx = 6;            // top rows of the silhouette = the head
  float runnerHeadDxPx = -6.0f;    // runner middle - head centre, working px
  float runnerHeadDyPx = 18.8f;    // runner middle - silhouette top, working px
  float runnerHeadHalfWidthPx = 4.8f;  // head centre - its edge pixel, working px (one side occluded)
  float runnerFeetDyPx = 16.8f;    // silhouette bottom - runner middle, working px (head off the top edge)
  float runnerRiseTrailPx = 12.0f;  // ... unless it reaches less than this left of its top rows' centre: the jump pose, whose
  float runnerRiseDxPx = -7.7f;     // middle lies at these offsets from the top rows' centre and ...
  float runnerRiseFeetDyPx = 13.2f; // ... the bottom (legs tucked), working px
  int runnerMinPixels = 40;        // smaller dark components are noise
  float runnerMaxWidthPx = 50.0f;  // larger components are background (girders, interiors), working px
  float runnerMaxHeightPx = 44.0f;
  // A part of the runner beside a girder whose head the girder hides (the fall pose's trailing leg
  // left of a girder bar): a silhouette in this height range (a whole figure is 28-39 px tall)
  // with an occluder within 2 px is placed from its bottom, head centre x + runnerFragmentDxPx.
  float runnerFragmentMinHeightPx = 17.0f;  // working px (0 = never)
  float runnerFragmentMaxHeightPx = 25.0f;
  float runnerFragmentDxPx = 1.0f;          // runner middle - head centre of such a part, working px
  float runnerStumbleTrailPx = 28.0f;  // a silhouette reaching this far left of its head centre is the stumble pose
  float runnerStumbleNarrowTrailPx = 14.0f;  // so is one reaching this far that is at most runnerStumbleMaxHeightPx
  float runnerStumbleMaxHeightPx = 31.0f;    // tall with no occluder right of its head (its trail cut by a girder), working px
  float runnerStumbleDxPx = -13.1f;    // runner middle - head centre of that pose, working px
  float runnerStumbleDyPx = 11.4f;     // runner middle - silhouette top of that pose, working px
  // The runner prime (thesis 3.3.3: the hierarchy is primed to look for the character on the left):
  // runner objects lie at x < runnerPrimeXPx (working px; 0 = anywhere). Runner clusters beyond it
  // are dropped; when the CNN leaves no runner with a silhouette there, the silhouette is searched
  // around the salient points inside it, then around a grid of points runnerWindowPx apart, the
  // first whole-figure-sized (else the largest) silhouette winning (the hallways' dark-on-dark
  // runner, which the CNN does not recognise); runner clusters without a silhouette give way to a
  // whole figure only. Needs runnerSilhouette and the gray image.
  float runnerPrimeXPx = 256.0f;
  int runnerPrimeWholePixels = 150;  // the prime's search stops at a silhouette this large (a whole figure)
  // The crate recheck: the salient points sit on a crate's edges, so about half of the samples
  // around them land beside the crate and are (rightly) "other", and the other-fraction rule drops
  // the crate's cluster. Each dropped non-lethal cluster gets this many more samples around its
  // centroid (inside the crate when the cluster is one), classified by a second CNN pass before
  // the final clustering. 0 = off. Run by the pipeline (both backends), not by localizeObjects.
  int crateRecheckSamples = 100;
  float crateRecheckMinFraction = 0.5f;  // a recheck counts only if this share of its samples is non-lethal
  int crateRecheckEntryPx = 256;  // clusters below minSupport within this of the right edge (where crates enter) are rechecked too, working px
  // The crate localize step: the cluster mean follows the samples, which follow the salient
  // points on one side of a crate and the patches beside it that hold part of it, so it can lie
  // past the crate's edge. A square grid (half-side crateLocalizeRadiusPx, spacing
  // crateLocalizeStepPx) around each crate object is classified by one more CNN pass, and the
  // object moves to the mean of the grid points called non-lethal (at least minSupport of them;
  // else it stays). 0 = off. Run by the pipeline (both backends).
  int crateLocalizeRadiusPx = 20;
  int crateLocalizeStepPx = 5;
  float bandwidthFor(core::ObjectClass c) const {
    return c == core::ObjectClass::NonLethal ? crateBandwidthPx : c == core::ObjectClass::Lethal ? bombBandwidthPx : bandwidthPx;
  }
  static MeanShiftSettings from(const core::ParamRegistry& registry);
};

// A gray image in working px (row-major, [0,1]): the sharp gray the CNN reads.
struct GrayView {
  const float* data = nullptr;
  int width = 0, height = 0;
  bool valid() const { return data && width > 0 && height > 0; }
  float at(int x, int y) const { return data[static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)]; }
};

// Modes of `points` (flat kernel) and, per point, the index of the mode it converged to.
struct MeanShiftResult {
  std::vector<core::Point2f> modes;
  std::vector<int> label;
};
MeanShiftResult meanShift(const std::vector<core::Point2f>& points, float bandwidth, int maxIterations);

// The centroids of the non-lethal clusters that the other-fraction rule drops (none when
// crateRecheckSamples is 0): where the pipeline draws the crate recheck's samples.
// With crateRecheckEntryPx, also the clusters below minSupport whose centroid lies at x >= width -
// crateRecheckEntryPx (the crates that scroll in at the right edge, in the sparsely sampled periphery).
std::vector<core::Point2f> crateRecheckTargets(const std::vector<core::SamplePoint>& samples, const MeanShiftSettings& settings,
                                               int width = 0);

// The recheck's samples are appended to `samples` from `firstRecheck` on, `perTarget` per target
// (fewer for the last if the CNN's capacity cut them): keeps a target's samples only where at
// least crateRecheckMinFraction of them are non-lethal (the second look confirms a crate), and
// removes the others.
void keepConfirmedRechecks(std::vector<core::SamplePoint>& samples, size_t firstRecheck, int perTarget, const MeanShiftSettings& settings);

// The crate localize step's grid points around every non-lethal object (none when
// crateLocalizeRadiusPx is 0), clamped to the W x H image; crateLocalizeGridSize() per object.
int crateLocalizeGridSize(const MeanShiftSettings& settings);
std::vector<core::SamplePoint> crateLocalizeSamples(const std::vector<core::DetectedObject>& objects, int width, int height,
                                                    const MeanShiftSettings& settings);
// Moves each non-lethal object to the mean of its classified grid points called non-lethal.
void applyCrateLocalize(std::vector<core::DetectedObject>& objects, const std::vector<core::SamplePoint>& grid,
                        const MeanShiftSettings& settings);

// `gray` is needed only for the runner's silhouette step (ignored when invalid), `salient` (most
// salient first, as selectSalientPoints orders them) only for the runner prime's search.
std::vector<core::DetectedObject> localizeObjects(const std::vector<core::SamplePoint>& samples,
                                                  const MeanShiftSettings& settings, const GrayView& gray = {},
                                                  const std::vector<core::SalientPoint>& salient = {});

// The runner's middle from the largest dark component (runnerDarkMin <= gray <= runnerDarkMax;
// pixels within runnerLinkPx of each other are one component) inside the window around `around`
// whose box fits the size limits: head centre x + runnerHeadDxPx, silhouette top + runnerHeadDyPx,
// or for a component reaching at least runnerStumbleTrailPx left of its head centre (the stumble
// pose, bent forward; also at least runnerStumbleNarrowTrailPx when at most
// runnerStumbleMaxHeightPx tall with no occluder right of its head) the head rows' mean x +
// runnerStumbleDxPx, silhouette top + runnerStumbleDyPx.
// Nothing if no component qualifies. Working px.
std::optional<core::Point2f> silhouetteMiddle(const GrayView& gray, core::Point2f around, const MeanShiftSettings& s);

}  // namespace saccade::vision
