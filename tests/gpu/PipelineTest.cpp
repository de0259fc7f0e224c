// The whole vision pipeline on rendered reference-game frames: the vulkan and cpu backends give
// the same Blackboard within tolerance (random but fixed models: this tests the plumbing and the
// agreement of the backends, not recognition quality), with zero validation messages.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "rooftop/RooftopBaselines.h"
#include "rooftop/RooftopGame.h"
#include "vision/VisionParams.h"
#include "vision/VisionPipeline.h"
#include "GpuTestContext.h"

using namespace saccade;
using saccade::test::gpuContext;
using saccade::test::ValidationGuard;

namespace {

vision::PipelineModels randomModels() {
  core::Rng rng(77);
  return {vision::randomAimBasis(8, 7, 5), vision::CnnWeights::randomInit(rng)};
}

core::Frame gameFrame(int steps) {
  games::rooftop::RooftopGame game;
  game.reset(3);
  for (int i = 0; i < steps; ++i) game.step({});
  core::Frame f;
  f.width = games::kFrameWidth;
  f.height = games::kFrameHeight;
  f.rgba.resize(games::kFrameBytes);
  game.render(f.rgba);
  f.index = steps;
  return f;
}

// The vulkan and cpu pipelines with the shipped models (each its own copy), `params` as given.
struct ShippedBackends {
  std::unique_ptr<vision::VisionPipeline> gpu, cpu;
  // One frame through both backends (each must succeed): their Blackboards, gpu first; with taps
  // when given.
  std::pair<core::Blackboard, core::Blackboard> run(const core::Frame& f, core::Point2f gaze, const core::ParamRegistry& params,
                                                    vision::DebugTaps* gpuTaps = nullptr,
                                                    vision::DebugTaps* cpuTaps = nullptr) const {
    auto g = gpu->run(f, gaze, params, gpuTaps);
    auto c = cpu->run(f, gaze, params, cpuTaps);
    REQUIRE(g.ok());
    REQUIRE(c.ok());
    return {std::move(g.value()), std::move(c.value())};
  }
};
ShippedBackends shippedBackends(const core::ParamRegistry& params, uint64_t seed) {
  auto gm = vision::loadPipelineModels(), cm = vision::loadPipelineModels();
  REQUIRE(gm.ok());
  REQUIRE(cm.ok());
  auto gpuP = vision::VisionPipeline::create(vision::Backend::Vulkan, &gpuContext(), std::move(gm.value()), params, seed);
  auto cpuP = vision::VisionPipeline::create(vision::Backend::Cpu, nullptr, std::move(cm.value()), params, seed);
  REQUIRE(gpuP.ok());
  REQUIRE(cpuP.ok());
  return {std::move(gpuP.value()), std::move(cpuP.value())};
}

// Oracle play on seed 1 (out of the launch hallway, onto the roofs): one game step per tick
// firstTick..lastTick, then use(frame) on the rendered frame of every tick that keep(tick) accepts.
template <class Keep, class Use> void forOracleFrames(int firstTick, int lastTick, Keep keep, Use use) {
  games::rooftop::RooftopGame game;
  games::rooftop::OraclePolicy oracle;
  game.reset(1);
  oracle.reset(1);
  core::Frame f;
  f.width = games::kFrameWidth;
  f.height = games::kFrameHeight;
  f.rgba.resize(games::kFrameBytes);
  for (int tick = firstTick; tick <= lastTick; ++tick) {
    game.step(oracle.act(game.world()));
    if (!keep(tick)) continue;
    game.render(f.rgba);
    f.index = tick;
    use(f);
  }
}

// The vision parameters with a thin sampling (30 points x 20 samples, the eval preset's until 2026-12-22): fast on lavapipe.
core::ParamRegistry thinSamplingParams() {
  core::ParamRegistry params;
  REQUIRE(vision::declareVisionParams(params).ok());
  REQUIRE(params.applyOverride("salient.max_points=30").ok());
  REQUIRE(params.applyOverride("salient.samples_per_point=20").ok());
  return params;
}

// Distance from (x, y) to the nearest object of class `cls` (1e9 when there is none).
float nearestOfClass(const core::Blackboard& bb, core::ObjectClass cls, float x, float y) {
  float best = 1e9f;
  for (const auto& o : bb.objects)
    if (o.cls == cls) best = std::min(best, std::hypot(o.x - x, o.y - y));
  return best;
}

}  // namespace

TEST_SUITE("gpu") {

TEST_CASE("vulkan and cpu backends agree on game frames") {
  ValidationGuard guard;
  core::ParamRegistry params;
  REQUIRE(vision::declareVisionParams(params).ok());
  auto gpuP = vision::VisionPipeline::create(vision::Backend::Vulkan, &gpuContext(), randomModels(), params, 9);
  auto cpuP = vision::VisionPipeline::create(vision::Backend::Cpu, nullptr, randomModels(), params, 9);
  REQUIRE(gpuP.ok());
  REQUIRE(cpuP.ok());
  for (int steps : {40, 200}) {
    CAPTURE(steps);
    const core::Frame f = gameFrame(steps);
    const core::Point2f gaze{300, 150};
    vision::DebugTaps tg, tc;
    auto g = gpuP.value()->run(f, gaze, params, &tg);
    auto c = cpuP.value()->run(f, gaze, params, &tc);
    REQUIRE(g.ok());
    REQUIRE(c.ok());
    MESSAGE("frame " << steps << ": edges " << g->edgeCount << "/" << c->edgeCount << ", lines " << g->lines.size()
                     << "/" << c->lines.size() << ", salient " << g->salient.size() << "/" << c->salient.size()
                     << ", samples " << g->samples.size() << "/" << c->samples.size() << ", objects "
                     << g->objects.size() << "/" << c->objects.size() << "; gpu total " << g->totalGpuMs << " ms");
    CHECK(std::abs(static_cast<int64_t>(g->edgeCount) - static_cast<int64_t>(c->edgeCount)) <= 2);
    REQUIRE(g->lines.size() == c->lines.size());
    for (size_t i = 0; i < g->lines.size(); ++i) {
      CHECK(std::abs(g->lines[i].x0 - c->lines[i].x0) <= 1.0f);
      CHECK(std::abs(g->lines[i].y0 - c->lines[i].y0) <= 1.0f);
    }
    // Salient points: the same peaks within a pixel (near-ties may reorder a few).
    size_t matched = 0;
    for (const auto& p : g->salient)
      matched += std::any_of(c->salient.begin(), c->salient.end(), [&](const core::SalientPoint& q) {
        return std::abs(p.x - q.x) <= 1 && std::abs(p.y - q.y) <= 1;
      });
    CHECK(g->salient.size() > 0);
    CHECK(matched >= g->salient.size() * 9 / 10);
    CHECK(std::abs(static_cast<int>(g->salient.size()) - static_cast<int>(c->salient.size())) <= 2);
    // Taps are filled and sized.
    CHECK(tg.fovea.size() == static_cast<size_t>(tg.width * tg.height * 4));
    CHECK(tg.saliency.size() == tc.saliency.size());
    CHECK(tg.hough.size() == tc.hough.size());
    float salErr = 0;
    for (size_t i = 0; i < tg.saliency.size(); ++i) salErr = std::max(salErr, std::abs(tg.saliency[i] - tc.saliency[i]));
    MESSAGE("saliency max |gpu-cpu| " << salErr);
    CHECK(salErr < 0.05f);
  }
}

TEST_CASE("a shape parameter change rebuilds the stages on the next frame") {
  ValidationGuard guard;
  core::ParamRegistry params;
  REQUIRE(vision::declareVisionParams(params).ok());
  auto p = vision::VisionPipeline::create(vision::Backend::Vulkan, &gpuContext(), randomModels(), params, 1);
  REQUIRE(p.ok());
  const core::Frame f = gameFrame(60);
  auto a = p.value()->run(f, {100, 100}, params);
  REQUIRE(a.ok());
  CHECK(a->workWidth == 1024);
  REQUIRE(params.applyOverride("vision.width=512").ok());
  REQUIRE(params.applyOverride("vision.height=128").ok());
  auto b = p.value()->run(f, {50, 50}, params);
  REQUIRE(b.ok());
  CHECK(b->workWidth == 512);
  CHECK(b->workHeight == 128);
}

TEST_CASE("with the shipped models both backends localize the same runner on its silhouette") {
  ValidationGuard guard;
  core::ParamRegistry params = thinSamplingParams();
  const ShippedBackends p = shippedBackends(params, 4);
  int compared = 0;
  forOracleFrames(1, 900, [](int tick) { return tick % 150 == 0; }, [&](const core::Frame& f) {
    const core::Point2f gaze{300, 128};
    const auto [g, c] = p.run(f, gaze, params);
    for (const auto& co : c.objects) {
      if (co.cls != core::ObjectClass::Runner) continue;
      CAPTURE(f.index);
      CAPTURE(co.x);
      CAPTURE(co.y);
      // The silhouette anchor is a pixel position: both land on the same one.
      CHECK(nearestOfClass(g, core::ObjectClass::Runner, co.x, co.y) <= 1.0f);
      ++compared;
    }
  });
  MESSAGE("runner objects compared: " << compared);
  CHECK(compared >= 3);
}

TEST_CASE("with the shipped models the crate recheck and the crate localize step run on both backends and give the same crates") {
  ValidationGuard guard;
  core::ParamRegistry params;
  REQUIRE(vision::declareVisionParams(params).ok());
  const ShippedBackends p = shippedBackends(params, 1);
  // Past the launch crates: ticks 483-532 hold crates whose first-pass clusters the other-fraction
  // rule drops.
  int rechecked = 0, localized = 0, crates = 0;
  forOracleFrames(0, 532, [](int tick) { return tick >= 483 && (tick - 483) % 7 == 0; }, [&](const core::Frame& f) {
    const core::Point2f gaze{500, 128};
    vision::DebugTaps gt, ct;
    const auto [g, c] = p.run(f, gaze, params, &gt, &ct);
    CAPTURE(f.index);
    // The patch tap shows the first pass's samples on both backends, whatever pass ran last.
    REQUIRE(gt.patches.size() == ct.patches.size());
    float patchErr = 0;
    for (size_t i = 0; i < gt.patches.size(); ++i) patchErr = std::max(patchErr, std::abs(gt.patches[i] - ct.patches[i]));
    CHECK(patchErr < 1e-5f);
    const auto hasRecheck = [](const core::Blackboard& bb) {
      return std::any_of(bb.stages.begin(), bb.stages.end(), [](const auto& st) { return st.name == "crate_recheck"; });
    };
    const auto hasLocalize = [](const core::Blackboard& bb) {
      return std::any_of(bb.stages.begin(), bb.stages.end(), [](const auto& st) { return st.name == "crate_localize"; });
    };
    CHECK(hasRecheck(g) == hasRecheck(c));
    CHECK(hasLocalize(g) == hasLocalize(c));
    rechecked += hasRecheck(c);
    localized += hasLocalize(c);
    CHECK(g.samples.size() == c.samples.size());  // the same targets, the same confirmed rechecks
    for (const auto& co : c.objects) {
      if (co.cls != core::ObjectClass::NonLethal) continue;
      CAPTURE(co.x);
      CAPTURE(co.y);
      CHECK(nearestOfClass(g, core::ObjectClass::NonLethal, co.x, co.y) <= 1.0f);
      ++crates;
    }
  });
  MESSAGE("frames with a crate recheck: " << rechecked << ", with the crate localize step: " << localized << ", crate objects compared: " << crates);
  CHECK(rechecked >= 3);
  CHECK(localized >= 3);
  CHECK(crates >= 3);
}

TEST_CASE("with the shipped models both backends keep the same runner track, predicted through a frame without the runner") {
  ValidationGuard guard;
  core::ParamRegistry params = thinSamplingParams();
  const ShippedBackends p = shippedBackends(params, 4);
  // Every 7th tick of oracle play on the roofs; the 4th frame is replaced by a flat sky-gray
  // frame (no runner object on either backend: the track is predicted there).
  int frames = 0, seen = 0, predicted = 0;
  forOracleFrames(1, 335, [](int tick) { return tick >= 300 && tick % 7 == 0; }, [&](const core::Frame& game) {
    core::Frame f = game;
    if (frames == 3)
      for (size_t i = 0; i < f.rgba.size(); i += 4) f.rgba[i] = 0xb0, f.rgba[i + 1] = 0xb0, f.rgba[i + 2] = 0xbf, f.rgba[i + 3] = 0xff;
    ++frames;
    const core::Point2f gaze{300, 128};
    const auto [g, c] = p.run(f, gaze, params);
    CAPTURE(f.index);
    const core::RunnerTrack &tg = g.runnerTrack, &tc = c.runnerTrack;
    CHECK(tg.valid == tc.valid);
    CHECK(tg.predicted == tc.predicted);
    CHECK(tg.lastSeenFrame == tc.lastSeenFrame);
    CHECK(tg.unseenFrames == tc.unseenFrames);
    CHECK(std::abs(tg.x - tc.x) <= 1.0f);
    CHECK(std::abs(tg.y - tc.y) <= 1.0f);
    CHECK(std::abs(tg.vx - tc.vx) <= 0.3f);
    CHECK(std::abs(tg.vy - tc.vy) <= 0.3f);
    seen += tc.valid && !tc.predicted;
    predicted += tc.valid && tc.predicted;
  });
  MESSAGE("frames " << frames << ": track seen on " << seen << ", predicted on " << predicted);
  CHECK(frames == 5);
  CHECK(seen == 4);
  CHECK(predicted == 1);
}

}  // TEST_SUITE
