// `saccade accuracy --game rooftop --frames N --seed S [--json FILE]`: the vision pipeline over
// frames of played games (the oracle plays, so every object type comes up) against ground truth:
// runner detection (a runner centroid, or the runner track's prediction on a frame without one,
// within 5 px of the runner's middle, thesis 4.1), crate and bomb detection (a centroid of the
// class inside the object's box), false positives per frame, and the recall of building top edges
// by the Hough segments. An evaluation tool: it reads truth.
// Diagnostics explain the misses: per object, whether any sample point fell on it, whether its
// samples were classified as it, and (runner) how far and in which direction the nearest runner
// centroid lay; the CNN's confusion matrix on the pipeline's own samples, labelled by the
// training rule (host/PatchLabels.h); false positives per class.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <tuple>

#include <nlohmann/json.hpp>

#include "host/Command.h"
#include "host/ParamOptions.h"
#include "host/PatchLabels.h"
#include "rooftop/RooftopBaselines.h"
#include "rooftop/RooftopGame.h"
#include "vision/MeanShift.h"
#include "vision/VisionParams.h"
#include "vision/VisionPipeline.h"

namespace saccade::host {

namespace {

struct Counts {
  int runnerFrames = 0, runnerHits = 0;
  int crates = 0, crateHits = 0, bombs = 0, bombHits = 0;
  int frames = 0, falsePositives = 0;
  int edges = 0, edgeHits = 0;
  // Diagnostics. Runner misses: no sample on the sprite / samples but no runner centroid within
  // 24 px / a centroid within 24 px but more than 5 px off.
  int runnerNoSamples = 0, runnerNoCluster = 0, runnerOffset = 0;
  // Frames where the runner track was predicted (no runner object), and of them those whose
  // prediction hit the runner.
  int runnerPredicted = 0, runnerPredictedHits = 0;
  int runnerTrackHits = 0;  // frames whose track alone (seen or predicted) lies within 5 px
  // The no-cluster misses by how many of the sprite's samples the CNN called runner: none, fewer
  // than meanshift.min_support, enough (then mean-shift merged or dropped the cluster).
  std::array<int, 3> noClusterByRunnerSamples{};
  int64_t runnerSamples = 0, runnerSamplesAsRunner = 0;  // samples inside the sprite box, and of them classified runner
  double nearDx = 0, nearDy = 0, nearDist = 0;          // nearest runner centroid within 24 px - middle (frame px), summed
  int nearCount = 0;
  // Crate/bomb misses: no sample inside the box / samples but no centroid of the class inside.
  std::array<int, 2> objNoSamples{}, objNoCluster{};
  std::array<int64_t, 2> objSamples{}, objSamplesAsClass{};
  std::array<int, 3> fpByClass{};  // runner, crate, bomb
  std::array<std::array<int64_t, 4>, 4> confusion{};  // pipeline samples: [truth label][CNN class]
  int64_t ambiguousSamples = 0;
};

bool inside(core::Point2f p, const games::rooftop::TruthBox& b, float pad) {
  return p.x >= b.x * 2 - pad && p.x <= (b.x + b.w) * 2 + pad && p.y >= b.y * 2 - pad && p.y <= (b.y + b.h) * 2 + pad;
}

}  // namespace

void addAccuracyCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("accuracy", "Score the vision pipeline against ground truth on played frames");
  struct Opts {
    std::string game = "rooftop", backend = "cpu", json, misses, aimBasis, cnnWeights;
    int frames = 500, every = 7;
    uint64_t seed = 1;
    ParamOptions params;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--game", o->game, "Reference game (rooftop)")->check(CLI::IsMember({"rooftop"}));
  cmd->add_option("--frames", o->frames, "Frames to score")->check(CLI::Range(1, 10000000));
  cmd->add_option("--every", o->every, "Score every k-th game tick")->check(CLI::Range(1, 600));
  cmd->add_option("--seed", o->seed, "First game seed");
  cmd->add_option("--backend", o->backend, "cpu (default) or vulkan")->check(CLI::IsMember({"vulkan", "cpu"}));
  cmd->add_option("--aim-basis", o->aimBasis, "AIM basis file (default: shipped)");
  cmd->add_option("--cnn-weights", o->cnnWeights, "CNN weights file (default: shipped)");
  cmd->add_option("--json", o->json, "Write the rates as JSON to FILE");
  cmd->add_option("--misses", o->misses, "Write one JSON line per missed runner frame and per missed crate to FILE. Runner (kind runner): seed, tick, runner middle, state (0 running, 1 jumping, 2 falling, 3 stumbling), samples on the sprite and of them classified runner, runner centroids (a predicted runner track's position included), salient points within 60 px (frame px), the share of the sprite box the foreground girders cover, the runner track (position, predicted, frames unseen; null when none). Crate (kind crate): seed, tick, look, box, samples inside the box and within 20 px of it by CNN class (runner, non-lethal, lethal, other), objects within 60 px (class, x, y, support, cluster size), salient points within 12 px of the box, whether mean-shift without its drop rules puts a crate centroid inside, and those rule-free crate clusters within 60 px (loose: x, y, support, cluster size; before the crate localize step)");
  o->params.addTo(*cmd);
  out.push_back({cmd, [o]() -> int {
    core::ParamRegistry params;
    if (auto st = vision::declareVisionParams(params); !st) return reportError(st.error());
    if (auto st = o->params.apply(params); !st) return reportError(st.error());
    auto backend = vision::parseBackend(o->backend);
    if (!backend) return reportError(backend.error());
    auto models = vision::loadPipelineModels(o->aimBasis, o->cnnWeights);
    if (!models) return reportError(models.error());
    auto pipeline = vision::VisionPipeline::open(*backend, std::move(models.value()), params, o->seed);
    if (!pipeline) return reportError(pipeline.error());

    games::rooftop::RooftopGame game;
    games::rooftop::OraclePolicy oracle;
    uint64_t seed = o->seed;
    game.reset(seed);
    oracle.reset(seed);
    core::Frame frame;
    frame.width = games::kFrameWidth;
    frame.height = games::kFrameHeight;
    frame.rgba.resize(games::kFrameBytes);
    std::vector<uint8_t> clean(games::kFrameBytes);  // a missed runner's frame rendered without the girders
    Counts c;
    const int minSupport = params.integer32("meanshift.min_support");
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> misses(nullptr, &std::fclose);
    if (!o->misses.empty() && !(misses.reset(std::fopen(o->misses.c_str(), "w")), misses))
      return reportError(core::makeError(core::ErrorCode::BadInput, "--misses: cannot write '" + o->misses + "'"));
    for (int64_t tick = 0; c.frames < o->frames; ++tick) {
      game.step(oracle.act(game.world()));
      if (game.isOver()) {
        game.reset(++seed);
        oracle.reset(seed);
        continue;
      }
      if (tick % o->every != 0) continue;
      const auto truth = game.truth();
      game.render(frame.rgba);
      frame.index = tick;
      // Gaze as the agent would look: between the runner and the first object ahead of it.
      // The runner's middle: the middle of its drawn sprite (the hitbox is the lower part of it).
      const float rx = (truth.runnerSprite.x + truth.runnerSprite.w * 0.5f) * 2, ry = (truth.runnerSprite.y + truth.runnerSprite.h * 0.5f) * 2;
      float gx = rx + 150, gy = ry;
      for (const auto& ob : truth.objects)
        if ((ob.box.x * 2 > rx) && ob.box.x * 2 < 960) { gx = (rx + ob.box.x * 2) * 0.5f + 60; gy = ob.box.y * 2; break; }
      int W = 0, H = 0;
      vision::VisionPipeline::workingSize(params, W, H);
      const core::Point2f gaze{(gx + 0.5f) * static_cast<float>(W) / 960.0f - 0.5f, (gy + 0.5f) * static_cast<float>(H) / 320.0f - 0.5f};
      auto bb = pipeline.value()->run(frame, gaze, params);
      if (!bb) return reportError(bb.error());
      ++c.frames;

      std::vector<core::Point2f> runners, crates, bombs;
      for (const auto& ob : bb->objects) {
        const core::Point2f p = bb->toFrame({ob.x, ob.y});
        if (ob.cls == core::ObjectClass::Runner) runners.push_back(p);
        if (ob.cls == core::ObjectClass::NonLethal) crates.push_back(p);
        if (ob.cls == core::ObjectClass::Lethal) bombs.push_back(p);
      }
      // A predicted runner track (no runner object this frame) is the pipeline's runner position:
      // scored like a runner centroid, a false positive when far off.
      const auto& track = bb->runnerTrack;
      const bool predicted = track.valid && track.predicted;
      const core::Point2f trackAt = bb->toFrame({track.x, track.y});
      if (predicted) runners.push_back(trackAt);
      // Samples in frame px with their CNN class; the confusion matrix by the training label rule.
      const FrameObjects truthW(truth, W, H);
      std::vector<std::pair<core::Point2f, int>> samples;
      samples.reserve(bb->samples.size());
      for (const auto& sp : bb->samples) {
        const int cls = static_cast<int>(sp.cls);
        samples.push_back({bb->toFrame({sp.x, sp.y}), cls});
        const int label = truthW.label(sp.x, sp.y, PatchLabelRule{});
        if (label < 0) ++c.ambiguousSamples;
        else ++c.confusion[static_cast<size_t>(label)][static_cast<size_t>(std::clamp(cls, 0, 3))];
      }
      const bool runnerOnScreen = rx > 0 && rx < 960 && ry > 0 && ry < 320;
      if (runnerOnScreen) {
        ++c.runnerFrames;
        bool hit = false;
        const core::Point2f* nearest = nullptr;
        float nearestD = 24.0f;
        for (const auto& p : runners) {
          const float d = std::hypot(p.x - rx, p.y - ry);
          if (d <= 5.0f) hit = true;
          if (d <= nearestD) nearestD = d, nearest = &p;
        }
        int on = 0, asRunner = 0;
        for (const auto& [p, cls] : samples)
          if (inside(p, truth.runnerSprite, 0)) ++on, asRunner += cls == 0;
        c.runnerSamples += on;
        c.runnerSamplesAsRunner += asRunner;
        if (nearest) {
          c.nearDx += nearest->x - rx, c.nearDy += nearest->y - ry, c.nearDist += nearestD;
          ++c.nearCount;
        }
        c.runnerTrackHits += track.valid && std::hypot(trackAt.x - rx, trackAt.y - ry) <= 5.0f;
        c.runnerPredicted += predicted;
        c.runnerPredictedHits += predicted && hit;
        if (hit) ++c.runnerHits;
        else if (on == 0) ++c.runnerNoSamples;
        else if (!nearest) ++c.runnerNoCluster, ++c.noClusterByRunnerSamples[asRunner == 0 ? 0 : asRunner < minSupport ? 1 : 2];
        else ++c.runnerOffset;
        if (!hit && misses) {
          nlohmann::json runnerCentroids = nlohmann::json::array(), salient = nlohmann::json::array();
          for (const auto& p : runners) runnerCentroids.push_back({std::lround(p.x), std::lround(p.y)});
          for (const auto& sp : bb->salient)
            if (const auto p = bb->toFrame({sp.x, sp.y}); std::hypot(p.x - rx, p.y - ry) <= 60.0f) salient.push_back({std::lround(p.x), std::lround(p.y)});
          // How much of the sprite the foreground girders hide: the share of its box's pixels that
          // a render without them changes.
          games::rooftop::RenderOptions noGirders;
          noGirders.girders = false;
          game.setOptions(noGirders);
          game.render(clean);
          game.setOptions({});
          int covered = 0, boxPixels = 0;
          const int sx0 = std::max(0, static_cast<int>(truth.runnerSprite.x * 2)), sy0 = std::max(0, static_cast<int>(truth.runnerSprite.y * 2));
          const int sx1 = std::min(games::kFrameWidth, static_cast<int>((truth.runnerSprite.x + truth.runnerSprite.w) * 2));
          const int sy1 = std::min(games::kFrameHeight, static_cast<int>((truth.runnerSprite.y + truth.runnerSprite.h) * 2));
          for (int y = sy0; y < sy1; ++y)
            for (int x = sx0; x < sx1; ++x) {
              const size_t i = (static_cast<size_t>(y) * games::kFrameWidth + static_cast<size_t>(x)) * 4;
              ++boxPixels;
              covered += !std::equal(clean.begin() + static_cast<std::ptrdiff_t>(i), clean.begin() + static_cast<std::ptrdiff_t>(i + 3),
                                     frame.rgba.begin() + static_cast<std::ptrdiff_t>(i));
            }
          const nlohmann::json trackJson =
              track.valid ? nlohmann::json{{"at", {std::lround(trackAt.x), std::lround(trackAt.y)}},
                                           {"predicted", track.predicted}, {"unseen", track.unseenFrames}}
                          : nlohmann::json(nullptr);
          const nlohmann::json line{{"kind", "runner"}, {"seed", seed}, {"tick", tick}, {"runner", {rx, ry}}, {"state", static_cast<int>(truth.state)},
                                    {"sprite_samples", on}, {"sprite_as_runner", asRunner}, {"runner_centroids", runnerCentroids},
                                    {"salient_within_60", salient}, {"girder_cover", boxPixels ? static_cast<double>(covered) / boxPixels : 0.0},
                                    {"track", trackJson}};
          std::fprintf(misses.get(), "%s\n", line.dump().c_str());
        }
      }
      for (const auto& ob : truth.objects) {
        const bool onScreen = ob.box.x * 2 >= 0 && (ob.box.x + ob.box.w) * 2 <= 960 && ob.box.y * 2 >= 0 && (ob.box.y + ob.box.h) * 2 <= 320;
        if (!onScreen || (ob.cls == games::rooftop::ObjectClass::Crate && ob.hit)) continue;
        const auto& list = ob.cls == games::rooftop::ObjectClass::Crate ? crates : bombs;
        const bool hit = std::any_of(list.begin(), list.end(), [&](core::Point2f p) { return inside(p, ob.box, 0); });
        const bool isCrate = ob.cls == games::rooftop::ObjectClass::Crate;
        if (isCrate) { ++c.crates; c.crateHits += hit; }
        else { ++c.bombs; c.bombHits += hit; }
        const size_t k = isCrate ? 0 : 1;
        int on = 0, asClass = 0;
        for (const auto& [p, cls] : samples)
          if (inside(p, ob.box, 0)) ++on, asClass += cls == (isCrate ? 1 : 2);
        c.objSamples[k] += on;
        c.objSamplesAsClass[k] += asClass;
        if (!hit) ++(on == 0 ? c.objNoSamples[k] : c.objNoCluster[k]);
        if (!hit && isCrate && misses) {
          // Why this crate was missed: the samples in and around its box by CNN class, the
          // centroids near it, the salient points near it, and whether mean-shift without its
          // drop rules (other fraction, min support) would have put a crate centroid inside.
          std::array<int, 4> inBox{}, nearBox{};
          for (const auto& [p, cls] : samples) {
            if (inside(p, ob.box, 0)) ++inBox[static_cast<size_t>(std::clamp(cls, 0, 3))];
            if (inside(p, ob.box, 20.0f)) ++nearBox[static_cast<size_t>(std::clamp(cls, 0, 3))];
          }
          const float bx = (ob.box.x + ob.box.w * 0.5f) * 2, by = (ob.box.y + ob.box.h * 0.5f) * 2;
          nlohmann::json centroids = nlohmann::json::array(), salient = nlohmann::json::array();
          for (const auto& obj : bb->objects)
            if (const auto p = bb->toFrame({obj.x, obj.y}); std::hypot(p.x - bx, p.y - by) <= 60.0f)
              centroids.push_back({static_cast<int>(obj.cls), std::lround(p.x), std::lround(p.y), obj.support, obj.clusterSize});
          for (const auto& sp : bb->salient)
            if (const auto p = bb->toFrame({sp.x, sp.y}); inside(p, ob.box, 12.0f)) salient.push_back({std::lround(p.x), std::lround(p.y)});
          auto loose = vision::MeanShiftSettings::from(params);
          loose.maxOtherFraction = 1.0f, loose.minSupport = 1;
          const auto all = vision::localizeObjects(bb->samples, loose);
          const bool undropped = std::any_of(all.begin(), all.end(), [&](const core::DetectedObject& obj) {
            return obj.cls == core::ObjectClass::NonLethal && inside(bb->toFrame({obj.x, obj.y}), ob.box, 0);
          });
          nlohmann::json looseC = nlohmann::json::array();  // the crate clusters before the drop rules and the localize step
          for (const auto& obj : all)
            if (const auto p = bb->toFrame({obj.x, obj.y}); obj.cls == core::ObjectClass::NonLethal && std::hypot(p.x - bx, p.y - by) <= 60.0f)
              looseC.push_back({std::lround(p.x), std::lround(p.y), obj.support, obj.clusterSize});
          const nlohmann::json line{{"kind", "crate"}, {"seed", seed}, {"tick", tick}, {"look", ob.look}, {"loose", looseC},
                                    {"box", {ob.box.x * 2, ob.box.y * 2, (ob.box.x + ob.box.w) * 2, (ob.box.y + ob.box.h) * 2}},
                                    {"in_box", inBox}, {"near_box", nearBox}, {"centroids_within_60", centroids},
                                    {"salient_near", salient}, {"inside_without_drop_rules", undropped}};
          std::fprintf(misses.get(), "%s\n", line.dump().c_str());
        }
      }
      // False positives: detections of a class near no true object of that class.
      for (const auto& p : runners) c.fpByClass[0] += std::hypot(p.x - rx, p.y - ry) > 24.0f;
      for (const auto& [list, cls, k] : {std::tuple{&crates, games::rooftop::ObjectClass::Crate, 1},
                                         std::tuple{&bombs, games::rooftop::ObjectClass::Bomb, 2}})
        for (const auto& p : *list)
          c.fpByClass[static_cast<size_t>(k)] += std::none_of(truth.objects.begin(), truth.objects.end(), [&](const auto& ob) {
            return ob.cls == cls && inside(p, ob.box, 10.0f);
          });
      c.falsePositives = c.fpByClass[0] + c.fpByClass[1] + c.fpByClass[2];
      // Building tops: visible spans of at least 100 working px, recalled by a horizontal segment.
      for (const auto& e : truth.edges) {
        const float x0 = std::max(0.0f, e.x0 * 2), x1 = std::min(960.0f, e.x1 * 2), y = e.y * 2;
        if (x1 - x0 < 100.0f || y < 0 || y >= 320) continue;
        ++c.edges;
        const bool hit = std::any_of(bb->lines.begin(), bb->lines.end(), [&](const core::LineSegment& l) {
          if (!l.horizontal) return false;
          const core::Point2f a = bb->toFrame({l.x0, l.y0}), b = bb->toFrame({l.x1, l.y1});
          const float overlap = std::min(b.x, x1) - std::max(a.x, x0);
          return std::abs((a.y + b.y) * 0.5f - y) <= 4.0f && overlap >= 0.5f * (x1 - x0);
        });
        c.edgeHits += hit;
      }
    }
    auto rate = [](int hits, int n) { return n ? static_cast<double>(hits) / n : 0.0; };
    const double runner = rate(c.runnerHits, c.runnerFrames), crate = rate(c.crateHits, c.crates),
                 bomb = rate(c.bombHits, c.bombs), fp = static_cast<double>(c.falsePositives) / c.frames,
                 edge = rate(c.edgeHits, c.edges);
    std::printf("accuracy: %s backend on %s, %d frames from seed %llu (every %d ticks, oracle play)\n",
                o->backend.c_str(), pipeline.value()->deviceName().c_str(), c.frames,
                static_cast<unsigned long long>(o->seed), o->every);
    std::printf("runner   %6.2f%%  (%d/%d frames, centroid within 5 px)\n", 100 * runner, c.runnerHits, c.runnerFrames);
    std::printf("crates   %6.2f%%  (%d/%d)\n", 100 * crate, c.crateHits, c.crates);
    std::printf("bombs    %6.2f%%  (%d/%d)\n", 100 * bomb, c.bombHits, c.bombs);
    std::printf("false positives per frame %.3f\n", fp);
    std::printf("edge recall %6.2f%%  (%d/%d building tops)\n", 100 * edge, c.edgeHits, c.edges);
    auto share = [](int64_t a, int64_t b) { return b ? 100.0 * static_cast<double>(a) / static_cast<double>(b) : 0.0; };
    std::printf("diagnostics:\n");
    std::printf("  runner misses: %d no sample on the sprite, %d samples but no runner centroid within 24 px, %d centroid 5-24 px off\n",
                c.runnerNoSamples, c.runnerNoCluster, c.runnerOffset);
    std::printf("  runner track predicted on %d frames (no runner object), %d of them within 5 px; the track alone within 5 px on %.2f%%\n",
                c.runnerPredicted, c.runnerPredictedHits, 100 * rate(c.runnerTrackHits, c.runnerFrames));
    std::printf("  runner no-cluster misses by sprite samples classified runner: %d none, %d fewer than min_support, %d enough (merged or dropped)\n",
                c.noClusterByRunnerSamples[0], c.noClusterByRunnerSamples[1], c.noClusterByRunnerSamples[2]);
    std::printf("  runner samples: %.1f per frame on the sprite, %.1f%% of them classified runner\n",
                c.runnerFrames ? static_cast<double>(c.runnerSamples) / c.runnerFrames : 0.0,
                share(c.runnerSamplesAsRunner, c.runnerSamples));
    if (c.nearCount)
      std::printf("  nearest runner centroid (within 24 px, %d frames): mean offset (%+.2f, %+.2f) px, mean distance %.2f px\n",
                  c.nearCount, c.nearDx / c.nearCount, c.nearDy / c.nearCount, c.nearDist / c.nearCount);
    const int nObj[2] = {c.crates, c.bombs};
    for (size_t k = 0; k < 2; ++k)
      std::printf("  %s misses: %d no sample inside, %d samples but no centroid inside; %.1f samples per object, %.1f%% classified %s\n",
                  k ? "bomb" : "crate", c.objNoSamples[k], c.objNoCluster[k],
                  nObj[k] ? static_cast<double>(c.objSamples[k]) / nObj[k] : 0.0, share(c.objSamplesAsClass[k], c.objSamples[k]),
                  k ? "lethal" : "non-lethal");
    std::printf("  false positives per frame: runner %.3f, crate %.3f, bomb %.3f\n", static_cast<double>(c.fpByClass[0]) / c.frames,
                static_cast<double>(c.fpByClass[1]) / c.frames, static_cast<double>(c.fpByClass[2]) / c.frames);
    int64_t labelled = 0, agree = 0;
    for (size_t t = 0; t < 4; ++t)
      for (size_t p = 0; p < 4; ++p) labelled += c.confusion[t][p], agree += t == p ? c.confusion[t][p] : 0;
    std::printf("  CNN on the pipeline's samples (training label rule; %lld ambiguous left out): %.2f%% of %lld agree\n",
                static_cast<long long>(c.ambiguousSamples), share(agree, labelled), static_cast<long long>(labelled));
    std::printf("    true \\ CNN      runner non-lethal     lethal      other\n");
    const char* names[4] = {"runner", "non-lethal", "lethal", "other"};
    for (size_t t = 0; t < 4; ++t)
      std::printf("    %-10s %10lld %10lld %10lld %10lld\n", names[t], static_cast<long long>(c.confusion[t][0]),
                  static_cast<long long>(c.confusion[t][1]), static_cast<long long>(c.confusion[t][2]),
                  static_cast<long long>(c.confusion[t][3]));
    if (!o->json.empty()) {
      nlohmann::json j{{"runner_rate", runner}, {"crate_rate", crate}, {"bomb_rate", bomb},
                       {"false_pos_per_frame", fp}, {"edge_recall", edge}, {"frames", c.frames},
                       {"backend", o->backend}, {"device", pipeline.value()->deviceName()},
                       {"diagnostics",
                        {{"runner_miss_no_samples", c.runnerNoSamples}, {"runner_miss_no_cluster", c.runnerNoCluster},
                         {"runner_miss_offset", c.runnerOffset},
                         {"runner_predicted_frames", c.runnerPredicted}, {"runner_predicted_hits", c.runnerPredictedHits},
                         {"runner_track_rate", rate(c.runnerTrackHits, c.runnerFrames)},
                         {"crate_miss_no_samples", c.objNoSamples[0]}, {"crate_miss_no_cluster", c.objNoCluster[0]},
                         {"bomb_miss_no_samples", c.objNoSamples[1]}, {"bomb_miss_no_cluster", c.objNoCluster[1]},
                         {"false_pos_per_frame_by_class", {static_cast<double>(c.fpByClass[0]) / c.frames,
                                                           static_cast<double>(c.fpByClass[1]) / c.frames,
                                                           static_cast<double>(c.fpByClass[2]) / c.frames}},
                         {"sample_confusion", c.confusion}}}};
      if (auto st = writeJsonFile(o->json, j.dump(2)); !st) return reportError(st.error());
    }
    return 0;
  }});
}

}  // namespace saccade::host
