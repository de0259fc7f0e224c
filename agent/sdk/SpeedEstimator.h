// SpeedEstimator (thesis 3.4.1): the scrolling speed of the world from landmark x positions in
// consecutive processed frames (object centroids, rooftop-edge endpoints). Input of the jump planner.
// Units: working px (horizontal), ns timestamps, px/s output. Not thread-safe (one agent thread).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace saccade::agent::sdk {

enum class LandmarkKind : uint8_t {
  Object = 0,    // an object centroid (crate, bomb)
  EdgeStart = 1, // left endpoint of a rooftop edge
  EdgeEnd = 2,   // right endpoint of a rooftop edge
};

struct Landmark {
  float x = 0;                          // working px
  LandmarkKind kind = LandmarkKind::Object;
};

struct SpeedSample {
  int64_t tNs = 0;          // timestamp of the frame that produced it
  double dtS = 0;           // s since the previous frame with landmarks
  double dxPx = 0;          // chosen displacement (working px, <= 0 when the world scrolls left)
  int support = 0;          // landmarks that agreed with dxPx
  double instantPxPerS = 0; // -dx/dt
  double meanPxPerS = 0;    // step 1: trimmed mean of the last meanWindow instant samples
  double smoothPxPerS = 0;  // step 2: moving average of the last smoothWindow means
  double speedPxPerS = 0;   // the output: step 2 plus the lag term (see compensateLag)
};

struct SpeedEstimatorParams {
  double matchTolerancePx = 1.5;    // displacements within this agree (rasterization: +-1 px)
  double rightwardTolerancePx = 1.0;// the world scrolls left: dx must be <= this
  double maxSpeedPxPerS = 4000.0;   // displacements faster than this are not candidates
  double maxGapS = 0.25;            // frames further apart than this restart the matching
  // Once valid, candidates must lie within the predicted displacement -speed*dt +- (gatePx + one
  // game frame of motion): with one or two landmarks in view, a landmark leaving as another of the
  // same kind enters is otherwise the only (wrong) candidate. After gateMisses frames in a row with
  // nothing inside the gate it opens again (re-acquisition after a sudden change).
  double gatePx = 3.0;
  int gateMisses = 8;
  int meanWindow = 15;              // thesis: 15 previous displacements
  int smoothWindow = 10;            // thesis: k = 10
  int minSamples = 3;               // valid() once this many instant samples exist
  double outlierSigmas = 1.0;       // thesis: samples beyond one standard deviation are removed
  // Rasterization makes +-1 px per displacement normal: a sample is only an outlier if it is also
  // this far (in px of displacement) from the mean. Without it the 1-sigma rule quantizes the
  // estimate to whole px per frame (a bias of up to 1/dt px/s).
  double outlierFloorPx = 1.5;
  // Asynchronous sampling (thesis fig. 15): captures at 70-90 fps of a 60 Hz game see 0, 1 or 2 game
  // frames of motion, so displacements also vary by a whole game frame (speed * gameFrameS). Samples
  // within that of the mean are never outliers, which keeps the dt-weighted sum telescoping.
  // 0: continuous motion (a source that renders every capture).
  double gameFrameS = 1.0 / 60.0;
  bool weightByDt = true;           // step 1 as sum(dx)/sum(dt) over the kept samples (false: plain mean)
  // The two averages lag the true speed by about (meanWindow + smoothWindow)/2 frames (~0.15 s at
  // 80 fps: 10 working px/s while the game accelerates). With compensation on, the output adds the
  // acceleration (a line fitted to the last accelWindowS of step-2 values) times that lag.
  bool compensateLag = true;
  double accelWindowS = 1.0;
  double maxAccelPxPerS2 = 500.0;   // clamp of the lag term's acceleration (rooftop: 64 at most)
  size_t historyCapacity = 1200;    // samples kept for plots (oldest dropped)
};

// Internal sample records (value, displacement, dt, time in s).
struct SpeedEstimatorInstant { double v, dx, dt, t; };
struct SpeedEstimatorMean { double v, t; };  // value and the centroid time of its samples (s)

class SpeedEstimator {
 public:
  explicit SpeedEstimator(SpeedEstimatorParams params = {}) : m_params(params) {}
  void setParams(const SpeedEstimatorParams& params) { m_params = params; }
  const SpeedEstimatorParams& params() const { return m_params; }
  // Forget everything (a new game).
  void reset();
  // One processed frame. An empty span (nothing visible, e.g. a bare rooftop) holds the speed.
  void update(int64_t tNs, std::span<const Landmark> landmarks);
  // One displacement measured by other means (ScrollShift: the pixels of the whole band as one
  // landmark), dtS after the previous measurement; the same range check (right-to-left, maxSpeed)
  // and the same filtering as matched landmarks. Do not mix with update() in one estimator.
  void addDisplacement(int64_t tNs, double dtS, double dxPx, int support = 1);
  // Nothing measurable this frame: keep the speed.
  void hold();
  // A speed change known from elsewhere (rooftop: a crate hit, x0.7): every stored sample is
  // rescaled so that the output is v now, and the filtering goes on from there (no lag to wait out).
  // Does nothing before the first sample.
  void rescaleTo(double speedPxPerS);
  // When the last measurement was taken (ns; 0: none since reset): a held speed goes stale.
  int64_t lastMeasurementNs() const { return m_lastMeasurementNs; }
  // The smoothed speed in working px/s (0 until valid()).
  double speedPxPerS() const { return m_speed; }
  // The acceleration used for the lag term (working px/s^2; 0 when compensation is off).
  double accelerationPxPerS2() const { return m_accel; }
  bool valid() const { return m_instant.size() >= static_cast<size_t>(m_params.minSamples); }
  // The last chosen displacement and its support (0 when the last frame could not be matched).
  double lastDisplacementPx() const { return m_lastDx; }
  int lastSupport() const { return m_lastSupport; }
  std::span<const SpeedSample> history() const { return m_history; }

  // The matching step on its own: the displacement most landmarks agree with (same kind only,
  // dx in [-maxStepPx, rightwardTolerancePx]); ties go to the one closest to predictedDx, or to the
  // smallest |dx| when there is no prediction. Returns the support (0: no candidate).
  int matchDisplacement(std::span<const Landmark> previous, std::span<const Landmark> current,
                        double maxStepPx, const double* predictedDx, double& dxOut, double gateHalfWidthPx = -1) const;

 private:
  SpeedEstimatorParams m_params;
  void addSample(int64_t tNs, double dtS, double dxPx, int support);

  std::vector<Landmark> m_prev;
  int64_t m_prevT = 0;
  bool m_havePrev = false;
  std::vector<SpeedEstimatorInstant> m_instant; // the last meanWindow instant samples
  std::vector<SpeedEstimatorMean> m_means;      // the last smoothWindow means
  std::vector<SpeedEstimatorMean> m_smoothed;   // step-2 values over the last accelWindowS (for the lag term)
  std::vector<SpeedSample> m_history;
  double m_speed = 0;
  double m_accel = 0;
  double m_lastDx = 0;
  int m_lastSupport = 0;
  int m_misses = 0;
  int64_t m_lastMeasurementNs = 0;
};

}  // namespace saccade::agent::sdk
