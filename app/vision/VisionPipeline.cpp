// Implementation of the vision pipeline (VisionPipeline.h): the Vulkan backend records the GPU
// stages into two submissions per frame (everything up to the salient candidates; then the CNN on
// the samples drawn on the host), the cpu backend runs the OpenCV/Eigen references.
#include "vision/VisionPipeline.h"

#include <algorithm>
#include <chrono>

#include <opencv2/core/utility.hpp>

#include "core/Assets.h"
#include "core/Clock.h"
#include "gpu/ComputeBatch.h"
#include "vision/Aim.h"
#include "vision/AimParams.h"
#include "vision/CnnParams.h"
#include "vision/CnnStage.h"
#include "vision/EarlyVision.h"
#include "vision/Hough.h"
#include "vision/MeanShift.h"
#include "vision/RunnerTrack.h"
#include "vision/SalientPoints.h"
#include "vision/VisionParams.h"
#include "vision/ref/AimRef.h"
#include "vision/ref/CnnRef.h"
#include "vision/ref/EarlyVisionRef.h"
#include "vision/ref/HoughRef.h"

namespace saccade::vision {

core::Result<Backend> parseBackend(const std::string& name) {
  if (name == "vulkan") return Backend::Vulkan;
  if (name == "cpu") return Backend::Cpu;
  return core::makeError(core::ErrorCode::Usage, "--backend: expected vulkan or cpu, got '" + name + "'");
}

const char* backendName(Backend b) { return b == Backend::Vulkan ? "vulkan" : "cpu"; }

std::string defaultCnnWeightsPath() { return core::assetPath("rooftop/cnn.bin"); }

core::Result<PipelineModels> loadPipelineModels(const std::string& aimPath, const std::string& cnnPath) {
  auto aim = loadAimBasis(aimPath.empty() ? defaultAimBasisPath() : aimPath);
  if (!aim) return aim.error();
  auto cnn = loadCnnWeights(cnnPath.empty() ? defaultCnnWeightsPath() : cnnPath);
  if (!cnn) return cnn.error();
  return PipelineModels{std::move(aim.value()), std::move(cnn.value())};
}

void VisionPipeline::workingSize(const core::ParamRegistry& p, int& w, int& h) {
  w = p.integer32("vision.width");
  h = p.integer32("vision.height");
}

namespace {

double msSince(int64_t t0) { return static_cast<double>(core::monotonicNs() - t0) * 1e-6; }

// Host-side steps shared by both backends: salient selection + sampling, the blackboard's
// object list from classified samples, and the runner track across frames.
struct HostSteps {
  uint64_t seed;
  RunnerTracker tracker;
  void restart(uint64_t s) { seed = s, tracker.reset(); }
  void track(core::Blackboard& bb, const core::ParamRegistry& p) {
    bb.runnerTrack = tracker.update(bb.objects, bb.frameIndex, bb.workWidth, bb.workHeight, RunnerTrackSettings::from(p));
  }
  std::vector<core::SamplePoint> sample(std::vector<SalientCandidate> candidates, float maxValue, int64_t frameIndex,
                                        int W, int H, const SalientSettings& s, core::Blackboard& bb) const {
    bb.salient = selectSalientPoints(std::move(candidates), maxValue, s);
    core::Rng rng = core::Rng(seed).fork(static_cast<uint64_t>(frameIndex));
    // The roof samples first: where the salient points' samples fill cnn.max_samples, the CNN's
    // capacity cuts the least salient points' samples, not the roof samples.
    auto out = roofSamples(bb.lines, W, H, s);  // bb.lines: this frame's Hough segments
    const auto drawn = drawSamples(bb.salient, W, H, s, rng);
    out.insert(out.end(), drawn.begin(), drawn.end());
    return out;
  }
  // The crate recheck's samples (MeanShift.h): crateRecheckSamples around each target, from a
  // stream of their own so the first pass's samples do not change.
  std::vector<core::SamplePoint> recheckSamples(const std::vector<core::Point2f>& targets, int64_t frameIndex, int W, int H,
                                                SalientSettings s, int perTarget) const {
    std::vector<core::SalientPoint> points;
    for (const auto& t : targets) points.push_back({t.x, t.y, 0.0f});
    s.samplesPerPoint = perTarget;
    core::Rng rng = core::Rng(seed).fork(static_cast<uint64_t>(frameIndex)).fork(kRecheckStream);
    return drawSamples(points, W, H, s, rng);
  }
  static constexpr uint64_t kRecheckStream = 1;
  static std::vector<CnnSample> cnnSamples(const std::vector<core::SamplePoint>& samples, uint32_t maxSamples) {
    std::vector<CnnSample> out;
    out.reserve(std::min<size_t>(samples.size(), maxSamples));
    for (const auto& s : samples) {
      if (out.size() >= maxSamples) break;
      out.push_back({static_cast<uint32_t>(s.x), static_cast<uint32_t>(s.y)});
    }
    return out;
  }
  static void classify(std::vector<core::SamplePoint>& samples, std::span<const float> scores,
                       std::span<const uint32_t> classes) {
    samples.resize(classes.size());
    for (size_t i = 0; i < classes.size(); ++i) {
      samples[i].cls = static_cast<core::ObjectClass>(std::min<uint32_t>(classes[i], 3));
      samples[i].score = scores[i * 4 + classes[i]];
    }
  }
};

void startBlackboard(core::Blackboard& bb, const core::Frame& frame, core::Point2f gaze, int W, int H) {
  bb.frameIndex = frame.index;
  bb.tCaptureNs = frame.tCaptureNs;
  bb.workWidth = W;
  bb.workHeight = H;
  bb.frameWidth = frame.width;
  bb.frameHeight = frame.height;
  bb.gaze = gaze;
}

// ---------------------------------------------------------------------------------------------
class GpuPipeline final : public VisionPipeline {
 public:
  GpuPipeline(std::unique_ptr<gpu::GpuContext> owned, const gpu::GpuContext& ctx, PipelineModels models, uint64_t seed)
      : m_ownedCtx(std::move(owned)), m_ctx(ctx), m_models(std::move(models)), m_host{seed, {}} {}

  core::Status build(const core::ParamRegistry& p) {
    m_early = EarlyVisionSettings::from(p);
    m_hough = HoughSettings::from(p);
    m_aim = AimSettings::from(p);
    m_salient = SalientSettings::from(p);
    m_cnn = CnnSettings::from(p);
    auto ev = EarlyVision::create(m_ctx, m_early);
    if (!ev) return ev.error();
    auto hough = Hough::create(m_ctx, m_early.width, m_early.height, m_hough);
    if (!hough) return hough.error();
    auto aim = AimStage::create(m_ctx, m_models.aim, m_early.width, m_early.height, m_aim);
    if (!aim) return aim.error();
    auto salient = SalientPeaks::create(m_ctx, m_early.width, m_early.height, m_salient);
    if (!salient) return salient.error();
    auto cnn = CnnStage::create(m_ctx, m_models.cnn, m_cnn.maxSamples, static_cast<CnnMode>(m_cnn.mode), m_cnn.workgroupSize);
    if (!cnn) return cnn.error();
    auto batch = gpu::ComputeBatch::create(m_ctx);
    if (!batch) return batch.error();
    m_earlyStage = std::make_unique<EarlyVision>(std::move(ev.value()));
    m_houghStage = std::make_unique<Hough>(std::move(hough.value()));
    m_aimStage = std::make_unique<AimStage>(std::move(aim.value()));
    m_salientStage = std::make_unique<SalientPeaks>(std::move(salient.value()));
    m_cnnStage = std::make_unique<CnnStage>(std::move(cnn.value()));
    m_batch = std::make_unique<gpu::ComputeBatch>(std::move(batch.value()));
    m_batch->setKernelMarks(m_kernelTiming);
    m_builtRevision = p.rebuildRevision();
    return {};
  }

  core::Result<core::Blackboard> run(const core::Frame& frame, core::Point2f gaze, const core::ParamRegistry& p,
                                     DebugTaps* taps) override {
    const int64_t t0 = core::monotonicNs();
    if (!m_batch || p.rebuildRevision() != m_builtRevision) SACCADE_TRY(build(p));
    // Live settings.
    m_early = EarlyVisionSettings::from(p);
    m_hough = HoughSettings::from(p);
    m_aim = AimSettings::from(p);
    m_salient = SalientSettings::from(p);
    const MeanShiftSettings meanShift = MeanShiftSettings::from(p);
    const int W = m_early.width, H = m_early.height;
    core::Blackboard bb;
    startBlackboard(bb, frame, gaze, W, H);
    m_kernels.clear();
    m_cnnPasses = 0;

    SACCADE_TRY(m_batch->begin());
    // The foveation's 4x4 blocks write AIM's input planes when AIM runs at a quarter of the size;
    // then only the debug taps read the foveated image.
    const gpu::Buffer* aimPlanes = m_earlyStage->blockBlend(m_early) ? m_aimStage->quarterPlanes() : nullptr;
    SACCADE_TRY(m_earlyStage->record(*m_batch, frame, gaze, m_early, aimPlanes, m_aimStage->planePitch(), taps != nullptr));
    // The localize step reads the sharp gray on the host: copied in this batch, not downloaded later.
    if (meanShift.runnerSilhouette) SACCADE_TRY(m_earlyStage->recordSharpGrayReadback(*m_batch));
    m_houghStage->record(*m_batch, m_earlyStage->maskBuffer());
    SACCADE_TRY(m_aimStage->record(*m_batch, m_earlyStage->foveaBuffer(), m_aim, aimPlanes != nullptr));
    m_salientStage->record(*m_batch, m_aimStage->saliencyBuffer(), m_salient);
    SACCADE_TRY(submit());
    for (const auto& s : m_batch->stageTimes()) bb.stages.push_back({s.name, s.ms, 0.0});

    int64_t th = core::monotonicNs();
    bb.edgeCount = m_earlyStage->edgeCount();
    bb.lines = m_houghStage->segments(m_earlyStage->mask(), m_hough);
    bb.stages.push_back({"hough_segments", 0.0, msSince(th)});
    th = core::monotonicNs();
    bb.samples = m_host.sample(m_salientStage->candidates(), m_salientStage->maxValue(), frame.index, W, H, m_salient, bb);
    bb.stages.push_back({"sampling", 0.0, msSince(th)});

    if (!bb.samples.empty()) {
      SACCADE_TRY(cnnPass(bb.samples, W, H));
      for (const auto& s : m_batch->stageTimes()) bb.stages.push_back({s.name, s.ms, 0.0});
    }
    const size_t firstPass = bb.samples.size();  // the first pass's samples stay first (the tap's)
    if (const auto targets = crateRecheckTargets(bb.samples, meanShift, W); !targets.empty()) {
      th = core::monotonicNs();
      auto extra = m_host.recheckSamples(targets, frame.index, W, H, m_salient, meanShift.crateRecheckSamples);
      SACCADE_TRY(cnnPass(extra, W, H));
      const double gpuMs = m_batch->totalMs();
      const size_t first = bb.samples.size();
      bb.samples.insert(bb.samples.end(), extra.begin(), extra.end());
      keepConfirmedRechecks(bb.samples, first, meanShift.crateRecheckSamples, meanShift);
      bb.stages.push_back({"crate_recheck", gpuMs, msSince(th)});
    }
    th = core::monotonicNs();
    GrayView sharp;
    if (meanShift.runnerSilhouette) sharp = {m_earlyStage->sharpGrayHost().data(), W, H};  // copied in the first batch
    bb.objects = localizeObjects(bb.samples, meanShift, sharp, bb.salient);
    m_host.track(bb, p);
    bb.stages.push_back({"meanshift", 0.0, msSince(th)});
    if (auto grid = crateLocalizeSamples(bb.objects, W, H, meanShift); !grid.empty()) {
      th = core::monotonicNs();
      SACCADE_TRY(cnnPass(grid, W, H));
      applyCrateLocalize(bb.objects, grid, meanShift);
      bb.stages.push_back({"crate_localize", m_batch->totalMs(), msSince(th)});
    }

    if (taps)
      SACCADE_TRY(fillTaps(*taps, HostSteps::cnnSamples(bb.samples, static_cast<uint32_t>(std::min(firstPass, DebugTaps::kMaxTapPatches)))));
    for (const auto& s : bb.stages) bb.totalGpuMs += s.gpuMs;
    bb.kernels = std::move(m_kernels);
    bb.totalWallMs = msSince(t0);
    return bb;
  }

  Backend backend() const override { return Backend::Vulkan; }
  void reseed(uint64_t seed) override { m_host.restart(seed); }
  void setKernelTiming(bool on) override {
    m_kernelTiming = on;
    if (m_batch) m_batch->setKernelMarks(on);
  }
  std::string deviceName() const override { return m_ctx.info().name; }

 private:
  const gpu::Buffer& cnnInput() const { return m_cnn.sharpInput ? m_earlyStage->sharpGrayBuffer() : m_earlyStage->grayBuffer(); }
  // One CNN pass over `points` (cut to the stage's capacity, classified in place); its GPU times
  // are the batch's.
  core::Status cnnPass(std::vector<core::SamplePoint>& points, int W, int H) {
    SACCADE_TRY(m_batch->begin());
    // A frame's later passes reuse the conv map blocks its earlier ones computed.
    const CnnImage image = m_cnnPasses++ == 0 ? CnnImage::New : CnnImage::Same;
    SACCADE_TRY(m_cnnStage->record(*m_batch, cnnInput(), W, H, HostSteps::cnnSamples(points, m_cnnStage->maxSamples()),
                                   image));
    SACCADE_TRY(submit());
    HostSteps::classify(points, m_cnnStage->scores(), m_cnnStage->classes());
    return {};
  }
  // Submits the batch and adds its kernel times (setKernelTiming) to the frame's, by kernel name.
  core::Status submit() {
    SACCADE_TRY(m_batch->submitAndWait());
    for (const auto& k : m_batch->kernelTimes()) {
      auto it = std::find_if(m_kernels.begin(), m_kernels.end(), [&](const core::StageTiming& t) { return t.name == k.name; });
      if (it == m_kernels.end()) m_kernels.push_back({k.name, k.ms, 0.0});
      else it->gpuMs += k.ms;
    }
    return {};
  }
  // patchSamples: the first CNN pass's (first) samples, whose patches the tap shows, as the cpu
  // backend's.
  core::Status fillTaps(DebugTaps& t, std::span<const CnnSample> patchSamples) {
    t.width = m_early.width;
    t.height = m_early.height;
    SACCADE_TRY(m_earlyStage->readFovea(t.fovea));
    const auto mask = m_earlyStage->mask();
    t.edges.assign(mask.begin(), mask.end());
    SACCADE_TRY(m_aimStage->readSaliency(t.saliency));
    SACCADE_TRY(m_houghStage->readAccumulator(t.hough));
    t.houghAngles = m_houghStage->geometry().nAngles;
    t.houghRho = m_houghStage->geometry().nRho;
    SACCADE_TRY(m_cnnStage->readPatches(cnnInput(), m_early.width, m_early.height, patchSamples, t.patches));
    return {};
  }

  std::unique_ptr<gpu::GpuContext> m_ownedCtx;  // first member: destroyed after every stage
  const gpu::GpuContext& m_ctx;
  PipelineModels m_models;
  HostSteps m_host;
  EarlyVisionSettings m_early;
  HoughSettings m_hough;
  AimSettings m_aim;
  SalientSettings m_salient;
  CnnSettings m_cnn;
  std::unique_ptr<EarlyVision> m_earlyStage;
  std::unique_ptr<Hough> m_houghStage;
  std::unique_ptr<AimStage> m_aimStage;
  std::unique_ptr<SalientPeaks> m_salientStage;
  std::unique_ptr<CnnStage> m_cnnStage;
  std::unique_ptr<gpu::ComputeBatch> m_batch;
  std::vector<core::StageTiming> m_kernels;  // this frame's kernel times so far (setKernelTiming)
  int m_cnnPasses = 0;                       // CNN passes over this frame so far
  bool m_kernelTiming = false;
  uint64_t m_builtRevision = ~0ull;
};

// ---------------------------------------------------------------------------------------------
class CpuPipeline final : public VisionPipeline {
 public:
  CpuPipeline(PipelineModels models, uint64_t seed) : m_models(std::move(models)), m_host{seed, {}} {}

  core::Result<core::Blackboard> run(const core::Frame& frame, core::Point2f gaze, const core::ParamRegistry& p,
                                     DebugTaps* taps) override {
    if (!frame.valid()) return core::makeError(core::ErrorCode::BadInput, "vision: invalid frame");
    const int64_t t0 = core::monotonicNs();
    const auto early = EarlyVisionSettings::from(p);
    const auto hough = HoughSettings::from(p);
    const auto aimSettings = AimSettings::from(p);
    const auto salient = SalientSettings::from(p);
    const auto meanShift = MeanShiftSettings::from(p);
    const auto cnn = CnnSettings::from(p);
    const int W = early.width, H = early.height;
    if (!m_aim || p.rebuildRevision() != m_builtRevision) {
      m_aim = std::make_unique<ref::AimRef>(m_models.aim, W, H, aimSettings.scale);
      if (!m_aim->geometry().ok())
        return core::makeError(core::ErrorCode::BadInput, "aim: the valid region is empty at this scale");
      m_builtRevision = p.rebuildRevision();
    }
    core::Blackboard bb;
    startBlackboard(bb, frame, gaze, W, H);

    int64_t ts = core::monotonicNs();
    ref::EarlyVisionRef& ev = m_ev;
    ref::runEarlyVision(frame, gaze, early, ev);
    bb.stages.push_back({"early", 0.0, msSince(ts)});
    bb.edgeCount = ev.edges.count;
    // Hough (edge mask) and AIM + salient points (fovea) are independent: one task each, on two
    // threads (nested parallel loops inside a task run on its thread).
    double houghMs = 0, aimMs = 0, salientMs = 0;
    ref::HoughRef lines;
    const ref::AimRefResult* aimResult = nullptr;
    float maxValue = 0;
    std::vector<SalientCandidate> candidates;
    cv::parallel_for_(cv::Range(0, 2), [&](const cv::Range& range) {
      for (int task = range.start; task < range.end; ++task) {
        const int64_t t = core::monotonicNs();
        if (task == 0) {
          lines = ref::houghLines(ev.edges.words, W, H, hough);
          houghMs = msSince(t);
        } else {
          aimResult = &m_aim->run(ev.fovea, aimSettings);
          aimMs = msSince(t);
          const int64_t t2 = core::monotonicNs();
          const std::span<const float> sal(reinterpret_cast<const float*>(aimResult->working.data), aimResult->working.total());
          candidates = ref::salientCandidatesRef(sal, W, H, salient.fraction, maxValue);
          salientMs = msSince(t2);
        }
      }
    }, 2);
    bb.lines = lines.segments;
    bb.stages.push_back({"hough", 0.0, houghMs});
    bb.stages.push_back({"aim", 0.0, aimMs});
    ts = core::monotonicNs();
    const auto& aim = *aimResult;
    const std::span<const float> sal(reinterpret_cast<const float*>(aim.working.data), aim.working.total());
    bb.samples = m_host.sample(std::move(candidates), maxValue, frame.index, W, H, salient, bb);
    salientMs += msSince(ts);
    bb.stages.push_back({"salient", 0.0, salientMs});
    ts = core::monotonicNs();
    const cv::Mat& cnnInput = cnn.sharpInput ? ev.sharpGray : ev.gray;
    // One CNN pass over `points` (cut to the capacity, classified in place).
    const auto cnnPass = [&](std::vector<core::SamplePoint>& points) {
      const auto cls = ref::classifyPoints(m_models.cnn, cnnInput, HostSteps::cnnSamples(points, cnn.maxSamples));
      HostSteps::classify(points, cls.scores, cls.classes);
    };
    cnnPass(bb.samples);
    const size_t firstPass = bb.samples.size();  // the first pass's samples stay first (the tap's)
    bb.stages.push_back({"cnn", 0.0, msSince(ts)});
    if (const auto targets = crateRecheckTargets(bb.samples, meanShift, W); !targets.empty()) {
      ts = core::monotonicNs();
      auto extra = m_host.recheckSamples(targets, frame.index, W, H, salient, meanShift.crateRecheckSamples);
      cnnPass(extra);
      const size_t first = bb.samples.size();
      bb.samples.insert(bb.samples.end(), extra.begin(), extra.end());
      keepConfirmedRechecks(bb.samples, first, meanShift.crateRecheckSamples, meanShift);
      bb.stages.push_back({"crate_recheck", 0.0, msSince(ts)});
    }
    ts = core::monotonicNs();
    bb.objects = localizeObjects(bb.samples, meanShift, {ev.sharpGray.ptr<float>(), W, H}, bb.salient);
    m_host.track(bb, p);
    bb.stages.push_back({"meanshift", 0.0, msSince(ts)});
    if (auto grid = crateLocalizeSamples(bb.objects, W, H, meanShift); !grid.empty()) {
      ts = core::monotonicNs();
      cnnPass(grid);
      applyCrateLocalize(bb.objects, grid, meanShift);
      bb.stages.push_back({"crate_localize", 0.0, msSince(ts)});
    }

    if (taps) {
      taps->width = W;
      taps->height = H;
      taps->fovea.assign(reinterpret_cast<const float*>(ev.fovea.datastart), reinterpret_cast<const float*>(ev.fovea.dataend));
      taps->edges.assign(ev.edges.mask.datastart, ev.edges.mask.dataend);
      taps->saliency.assign(sal.begin(), sal.end());
      taps->hough = lines.accumulator;
      const auto g = HoughGeometry::make(W, H, hough);
      taps->houghAngles = g.nAngles;
      taps->houghRho = g.nRho;
      taps->patches.clear();
      const auto tapSamples = HostSteps::cnnSamples(bb.samples, static_cast<uint32_t>(std::min(firstPass, DebugTaps::kMaxTapPatches)));
      taps->patches.resize(tapSamples.size() * kCnnPatchPixels);
      for (size_t i = 0; i < tapSamples.size(); ++i) ref::extractPatch(cnnInput, tapSamples[i], taps->patches.data() + i * kCnnPatchPixels);
    }
    bb.totalWallMs = msSince(t0);
    return bb;
  }
  Backend backend() const override { return Backend::Cpu; }
  void reseed(uint64_t seed) override { m_host.restart(seed); }
  std::string deviceName() const override { return "cpu (OpenCV reference)"; }

 private:
  PipelineModels m_models;
  HostSteps m_host;
  std::unique_ptr<ref::AimRef> m_aim;
  ref::EarlyVisionRef m_ev;          // images reused from frame to frame
  uint64_t m_builtRevision = ~0ull;
};

}  // namespace

core::Result<std::unique_ptr<VisionPipeline>> VisionPipeline::create(Backend backend, const gpu::GpuContext* ctx,
                                                                     PipelineModels models,
                                                                     const core::ParamRegistry& params, uint64_t seed) {
  if (backend == Backend::Cpu) return std::unique_ptr<VisionPipeline>(new CpuPipeline(std::move(models), seed));
  if (!ctx) return core::makeError(core::ErrorCode::Runtime, "vision: the vulkan backend needs a GPU context");
  auto p = std::make_unique<GpuPipeline>(nullptr, *ctx, std::move(models), seed);
  SACCADE_TRY(p->build(params));
  return std::unique_ptr<VisionPipeline>(std::move(p));
}

core::Result<std::unique_ptr<VisionPipeline>> VisionPipeline::open(Backend backend, PipelineModels models,
                                                                   const core::ParamRegistry& params, uint64_t seed) {
  if (backend == Backend::Cpu) return create(backend, nullptr, std::move(models), params, seed);
  auto ctx = gpu::GpuContext::create(gpu::GpuOptions::fromEnvironment());
  if (!ctx) return ctx.error();
  const gpu::GpuContext& ref = *ctx.value();
  auto p = std::make_unique<GpuPipeline>(std::move(ctx.value()), ref, std::move(models), seed);
  SACCADE_TRY(p->build(params));
  return std::unique_ptr<VisionPipeline>(std::move(p));
}

}  // namespace saccade::vision
