// `saccade collect-patches --game rooftop --games N --seed S -o PATCHES [--agent oracle|random]
// [--max-frames F] [--every K] [--max-per-class M] [--inset I] [--margin D] [--runner-inset-x X]
// [--pipeline-samples K] [--max-occluded F]`: the CNN's
// training-data tool. Plays games headless, runs every K-th frame through the CPU early-vision
// reference exactly as the pipeline does (resize to the working size, foveate around a gaze, gray),
// samples patch centres and labels each from the game's ground truth. A training tool: the only
// vision-side code that reads truth.
//
// Labelling rule (working px; boxes scaled from the 480x160 logical screen):
//   runner      the centre lies at least --inset px (default 3) inside the runner's drawn 24x24
//               sprite box (not its hitbox, the lower part of the sprite: the detection is scored
//               against the sprite's middle, so the runner class must be centred on it), and at
//               least --runner-inset-x px (default 16) inside its left and right edges: the figure
//               is half as wide as the sprite box, so centres on the sprite's sides get no label;
//   lethal      at least --inset px inside a bomb box (falling or landed), not a runner centre;
//   non-lethal  at least --inset px inside a crate box (standing or flying off), not runner/lethal;
//   other       at least --margin px (default 12) outside every runner-sprite/crate/bomb box, so an
//               "other" patch (30x30, half-width 15) holds at most a 3 px strip of any object.
// Centres between --inset inside a box and --margin outside it are never sampled: their patches
// look alike on both sides of the box edge (ambiguous labels). Object centres whose 11x11 working-px
// neighbourhood is more than --max-occluded (0.5) hidden by the foreground girders are not taken
// either (the truth boxes list what a girder hides; a second render without girders marks it).
// Frames: every K-th, and every frame while a bomb is on screen (bombs are rare). Sampling per kept
// frame: 4 points uniform in the runner box, 4 per crate, 12 per bomb (centres inside the image),
// and 8 "other" candidates uniform over the image, 8 on Sobel edges (the salient-ish places the
// pipeline samples) and 2 around each object (its box grown by 30 px: the hard negatives); with
// --pipeline-samples K also K of the cpu pipeline's own samples (around its salient points, any
// label: the clutter the pipeline really asks the CNN about).
// Gaze: the runner (p 0.5), an object (0.25) or a uniform point (0.25), so the patches span the
// blur levels of the foveated image. Classes are balanced at the end: n = min(count of the rarest
// object class that occurs, max-per-class) seeded random patches of each object class and --other-ratio x n
// (default 3, the thesis's 15,000 other : 5,000 per object class) of "other": the pipeline's
// samples are mostly background, so "other" must be recognised best.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/Rng.h"
#include "host/Command.h"
#include "host/ParamOptions.h"
#include "host/PatchLabels.h"
#include "rooftop/RooftopBaselines.h"
#include "rooftop/RooftopGame.h"
#include "vision/CnnParams.h"
#include "vision/CnnTrainer.h"
#include "vision/EarlyVision.h"
#include "vision/VisionParams.h"
#include "vision/VisionPipeline.h"
#include "vision/ref/CnnRef.h"
#include "vision/ref/EarlyVisionRef.h"

namespace saccade::host {

namespace rt = games::rooftop;

void addCollectPatchesCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("collect-patches", "Collect labelled CNN training patches from a reference game's ground truth");
  struct Opts {
    std::string game = "rooftop", agent = "oracle", output;
    int games = 20, maxFrames = 3600, every = 6, maxPerClass = 100000, pipelineSamples = 0;
    PatchLabelRule rule;
    double sharpFraction = 0.25, otherRatio = 3.0, maxOccluded = 0.5;
    uint64_t seed = 1;
    ParamOptions params;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--game", o->game, "Reference game (rooftop)")->check(CLI::IsMember({"rooftop"}));
  cmd->add_option("--games", o->games, "Games to play (default 20)")->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", o->seed, "First game seed; game g uses seed+g; also seeds sampling (default 1)");
  cmd->add_option("-o,--output", o->output, "Patch file to write")->required();
  cmd->add_option("--agent", o->agent, "Who plays: oracle (default, long games) or random")->check(CLI::IsMember({"oracle", "random"}));
  cmd->add_option("--max-frames", o->maxFrames, "Frames per game at most (default 3600 = 60 s)")->check(CLI::Range(1, 10000000));
  cmd->add_option("--every", o->every, "Sample every K-th frame (default 6)")->check(CLI::Range(1, 100000));
  cmd->add_option("--max-per-class", o->maxPerClass, "Patches kept per class at most (default 100000)")->check(CLI::Range(1, 10000000));
  cmd->add_option("--margin", o->rule.margin, "Other-class centres keep this distance from every object box, working px (default 12)")
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--inset", o->rule.inset, "Object-class centres lie at least this far inside their box, working px (default 3)")
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--runner-inset-x", o->rule.runnerInsetX, "Runner centres also lie this far inside the sprite box's left and right edges, working px (default 16: inside the drawn figure's columns; 3 = the old rule)")
      ->check(CLI::Range(0.0, 25.0));
  cmd->add_option("--pipeline-samples", o->pipelineSamples, "Also take this many of the cpu pipeline's own CNN samples per kept frame, any label (default 0; the shipped AIM basis and CNN weights)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--max-occluded", o->maxOccluded, "Object centres whose 11x11 working-px neighbourhood is more than this fraction hidden by the foreground girders get no label (default 0.5; 1 = the truth boxes alone)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--other-ratio", o->otherRatio, "Keep this many times as many 'other' patches as per object class (default 3, the thesis)")
      ->check(CLI::Range(0.1, 100.0));
  cmd->add_option("--sharp-fraction", o->sharpFraction, "With cnn.input=fovea: fraction of frames taken without foveation blur (default 0.25); with sharp every patch is unblurred")
      ->check(CLI::Range(0.0, 1.0));
  o->params.addTo(*cmd);
  out.push_back({cmd, [o]() -> int {
    core::ParamRegistry registry;
    if (auto st = vision::declareVisionParams(registry); !st) return reportError(st.error());
    if (auto st = o->params.apply(registry); !st) return reportError(st.error());
    {  // Fail on an unwritable output before playing.
      std::FILE* probe = std::fopen((o->output + ".tmp").c_str(), "wb");
      if (!probe) return reportError(core::makeError(core::ErrorCode::BadInput, o->output + ": cannot write patch file"));
      std::fclose(probe);
      std::remove((o->output + ".tmp").c_str());
    }
    const auto settings = vision::EarlyVisionSettings::from(registry);
    // The patches come from the image the pipeline classifies (cnn.input).
    const bool sharpInput = vision::CnnSettings::from(registry).sharpInput;
    const int W = settings.width, H = settings.height;
    core::Rng rng = core::Rng(o->seed).fork(0x70617463ull);  // "patc"
    // With --pipeline-samples: the cpu pipeline's own samples (around its salient points) are
    // candidates too, so the training set holds the clutter the pipeline really asks about.
    std::unique_ptr<vision::VisionPipeline> pipeline;
    if (o->pipelineSamples > 0) {
      auto models = vision::loadPipelineModels();
      if (!models) return reportError(models.error());
      auto opened = vision::VisionPipeline::open(vision::Backend::Cpu, std::move(models.value()), registry, o->seed);
      if (!opened) return reportError(opened.error());
      pipeline = std::move(opened.value());
    }
    vision::PatchSet all;
    float patch[vision::kCnnPatchPixels];
    size_t framesUsed = 0, fromPipeline = 0, occludedSkipped = 0;
    rt::RooftopGame game;
    core::Frame frame;
    frame.width = games::kFrameWidth;
    frame.height = games::kFrameHeight;
    frame.rgba.resize(games::kFrameBytes);
    std::vector<uint8_t> unoccluded(games::kFrameBytes);
    rt::RenderOptions withoutGirders;
    withoutGirders.girders = false;
    for (int g = 0; g < o->games; ++g) {
      const uint64_t seed = o->seed + static_cast<uint64_t>(g);
      game.reset(seed);
      auto policy = rt::makePolicy(o->agent);
      policy->reset(seed);
      for (int f = 0; f < o->maxFrames && !game.isOver(); ++f) {
        game.step(policy->act(game.world()));
        if (game.isOver()) break;
        const rt::RooftopTruth truth = game.truth();
        bool bombVisible = false;
        for (const auto& obj : truth.objects)
          if (obj.cls == rt::ObjectClass::Bomb && obj.box.y + obj.box.h > 0) bombVisible = true;
        // Bombs are on screen in ~1% of frames: sample every one of those frames.
        if (!bombVisible && f % o->every != 0) continue;
        game.render(frame.rgba);
        frame.index = f;
        // The truth boxes list objects that a foreground girder hides: the pixels a render without
        // the girders changes are the hidden ones.
        OcclusionMask occluded;
        if (o->maxOccluded < 1.0) {
          game.setOptions(withoutGirders);
          game.render(unoccluded);
          game.setOptions(rt::RenderOptions{});
          occluded = OcclusionMask(frame.rgba, unoccluded, games::kFrameWidth, games::kFrameHeight);
        }
        const FrameObjects objects(truth, W, H);
        const WorkingBox& runner = objects.runner;
        const auto& crates = objects.crates;
        const auto& bombs = objects.bombs;
        // Gaze in working px.
        core::Point2f gaze{(runner.x0 + runner.x1) / 2, (runner.y0 + runner.y1) / 2};
        const double pick = rng.uniform();
        if (pick >= 0.5 && pick < 0.75 && !(crates.empty() && bombs.empty())) {
          const size_t k = static_cast<size_t>(rng.uniformInt(0, static_cast<int64_t>(crates.size() + bombs.size()) - 1));
          const WorkingBox& b = k < crates.size() ? crates[k] : bombs[k - crates.size()];
          gaze = {(b.x0 + b.x1) / 2, (b.y0 + b.y1) / 2};
        } else if (pick >= 0.75) {
          gaze = {static_cast<float>(rng.uniform(0, W)), static_cast<float>(rng.uniform(0, H))};
        }
        // A fraction of the frames unblurred (fovea radius beyond the image), as the thesis's
        // screenshot patches were; the rest foveated like the pipeline's gray image.
        vision::EarlyVisionSettings frameSettings = settings;
        if (rng.uniform() < o->sharpFraction) frameSettings.radiusPx = 1e6f;
        const auto ev = vision::ref::runEarlyVision(frame, gaze, frameSettings);
        ++framesUsed;
        auto take = [&](float x, float y, int wantLabel) {
          const float rx = std::round(x), ry = std::round(y);
          if (rx < 0 || ry < 0 || rx > static_cast<float>(W - 1) || ry > static_cast<float>(H - 1)) return;
          const int label = objects.label(rx, ry, o->rule);
          if (label < 0 || (wantLabel >= 0 && label != wantLabel)) return;
          if (label != 3 && occluded.hiddenFraction(rx, ry, W, H) > o->maxOccluded) {
            ++occludedSkipped;
            return;
          }
          const vision::CnnSample s{static_cast<uint32_t>(rx), static_cast<uint32_t>(ry)};
          vision::ref::extractPatch(sharpInput ? ev.sharpGray : ev.gray, s, patch);
          all.add(patch, static_cast<uint32_t>(label),
                  {static_cast<uint32_t>(seed), static_cast<uint32_t>(f), s.x, s.y});
        };
        auto inBox = [&](const WorkingBox& b, int n, int label) {
          for (int i = 0; i < n; ++i)
            take(static_cast<float>(rng.uniform(b.x0, b.x1)), static_cast<float>(rng.uniform(b.y0, b.y1)), label);
        };
        inBox(runner, 4, 0);
        for (const auto& b : crates) inBox(b, 4, 1);
        for (const auto& b : bombs) inBox(b, 12, 2);
        for (int i = 0; i < 8; ++i)
          take(static_cast<float>(rng.uniformInt(0, W - 1)), static_cast<float>(rng.uniformInt(0, H - 1)), 3);
        // Hard negatives: 2 "other" candidates around each object (its box grown by 30 px).
        auto around = [&](const WorkingBox& b) {
          inBox(WorkingBox{b.x0 - 30, b.y0 - 30, b.x1 + 30, b.y1 + 30}, 2, 3);
        };
        around(runner);
        for (const auto& b : crates) around(b);
        for (const auto& b : bombs) around(b);
        if (pipeline) {
          auto bb = pipeline->run(frame, gaze, registry);
          if (!bb) return reportError(bb.error());
          const auto& sp = bb->samples;
          for (int i = 0; i < o->pipelineSamples && !sp.empty(); ++i) {
            const auto& p = sp[static_cast<size_t>(rng.uniformInt(0, static_cast<int64_t>(sp.size()) - 1))];
            const size_t before = all.size();
            take(p.x, p.y, -1);
            fromPipeline += all.size() - before;
          }
        }
        for (int i = 0, tries = 0; i < 8 && tries < 400; ++tries) {
          const int x = static_cast<int>(rng.uniformInt(0, W - 1)), y = static_cast<int>(rng.uniformInt(0, H - 1));
          if (!ev.edges.mask.at<uint8_t>(y, x)) continue;
          ++i;
          take(static_cast<float>(x), static_cast<float>(y), 3);
        }
      }
      std::fprintf(stderr, "\rcollect-patches: game %d/%d, %zu frames, %zu patches", g + 1, o->games, framesUsed, all.size());
    }
    std::fprintf(stderr, "\n");
    const auto counts = all.classCounts();
    std::printf("collect-patches: %zu frames from %d games; raw counts runner %zu, non-lethal %zu, lethal %zu, other %zu"
                " (%zu of them the pipeline's samples); %zu object centres hidden by girders left out\n",
                framesUsed, o->games, counts[0], counts[1], counts[2], counts[3], fromPipeline, occludedSkipped);
    // Balanced over the object classes that occur (short games, e.g. only the launch hallway, have
    // no bombs: that class then stays empty instead of emptying the file).
    size_t keep = static_cast<size_t>(o->maxPerClass);
    for (uint32_t cls = 0; cls < 3; ++cls)
      if (counts[cls] > 0) keep = std::min(keep, counts[cls]);
    keep = std::min(keep, static_cast<size_t>(static_cast<double>(counts[3]) / o->otherRatio));
    if (keep == 0 || counts[0] + counts[1] + counts[2] == 0)
      return reportError(core::makeError(core::ErrorCode::Runtime, "collect-patches: no object or no 'other' patches; play more games"));
    vision::PatchSet balanced;
    for (uint32_t cls = 0; cls < vision::kCnnClasses; ++cls) {
      std::vector<size_t> idx;
      for (size_t i = 0; i < all.size(); ++i)
        if (all.labels[i] == cls) idx.push_back(i);
      for (size_t i = idx.size(); i > 1; --i)
        std::swap(idx[i - 1], idx[static_cast<size_t>(rng.uniformInt(0, static_cast<int64_t>(i - 1)))]);
      idx.resize(std::min(idx.size(), cls == 3 ? static_cast<size_t>(o->otherRatio * static_cast<double>(keep)) : keep));
      std::sort(idx.begin(), idx.end());
      for (size_t i : idx) balanced.add(all.patch(i), cls, all.origins[i]);
    }
    if (auto st = vision::savePatchSet(o->output, balanced); !st) return reportError(st.error());
    std::printf("wrote %s: %zu patches, %zu per object class, %zu other\n", o->output.c_str(), balanced.size(), keep,
                balanced.classCounts()[3]);
    return 0;
  }});
}

}  // namespace saccade::host
