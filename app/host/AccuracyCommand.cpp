// `saccade accuracy --game rooftop --frames N --seed S [--json FILE]`: the vision pipeline over
// frames of played games (the oracle plays, so every object type comes up) against ground truth:
// runner detection (a runner centroid within 5 px of the runner's middle, thesis 4.1), crate and
// bomb detection (a centroid of the class inside the object's box), false positives per frame,
// and the recall of building top edges by the Hough segments. An evaluation tool: it reads truth.
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "host/Command.h"
#include "host/ParamOptions.h"
#include "rooftop/RooftopBaselines.h"
#include "rooftop/RooftopGame.h"
#include "vision/VisionParams.h"
#include "vision/VisionPipeline.h"

namespace saccade::host {

namespace {

struct Counts {
  int runnerFrames = 0, runnerHits = 0;
  int crates = 0, crateHits = 0, bombs = 0, bombHits = 0;
  int frames = 0, falsePositives = 0;
  int edges = 0, edgeHits = 0;
};

bool inside(core::Point2f p, const games::rooftop::TruthBox& b, float pad) {
  return p.x >= b.x * 2 - pad && p.x <= (b.x + b.w) * 2 + pad && p.y >= b.y * 2 - pad && p.y <= (b.y + b.h) * 2 + pad;
}

}  // namespace

void addAccuracyCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("accuracy", "Score the vision pipeline against ground truth on played frames");
  struct Opts {
    std::string game = "rooftop", backend = "cpu", json, aimBasis, cnnWeights;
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
    Counts c;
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
      const bool runnerOnScreen = rx > 0 && rx < 960 && ry > 0 && ry < 320;
      if (runnerOnScreen) {
        ++c.runnerFrames;
        for (const auto& p : runners)
          if (std::hypot(p.x - rx, p.y - ry) <= 5.0f) { ++c.runnerHits; break; }
      }
      for (const auto& ob : truth.objects) {
        const bool onScreen = ob.box.x * 2 >= 0 && (ob.box.x + ob.box.w) * 2 <= 960 && ob.box.y * 2 >= 0 && (ob.box.y + ob.box.h) * 2 <= 320;
        if (!onScreen || (ob.cls == games::rooftop::ObjectClass::Crate && ob.hit)) continue;
        const auto& list = ob.cls == games::rooftop::ObjectClass::Crate ? crates : bombs;
        const bool hit = std::any_of(list.begin(), list.end(), [&](core::Point2f p) { return inside(p, ob.box, 0); });
        if (ob.cls == games::rooftop::ObjectClass::Crate) { ++c.crates; c.crateHits += hit; }
        else { ++c.bombs; c.bombHits += hit; }
      }
      // False positives: detections of a class near no true object of that class.
      for (const auto& p : runners) c.falsePositives += std::hypot(p.x - rx, p.y - ry) > 24.0f;
      for (const auto& [list, cls] : {std::pair{&crates, games::rooftop::ObjectClass::Crate}, std::pair{&bombs, games::rooftop::ObjectClass::Bomb}})
        for (const auto& p : *list)
          c.falsePositives += std::none_of(truth.objects.begin(), truth.objects.end(), [&](const auto& ob) {
            return ob.cls == cls && inside(p, ob.box, 10.0f);
          });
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
    if (!o->json.empty()) {
      nlohmann::json j{{"runner_rate", runner}, {"crate_rate", crate}, {"bomb_rate", bomb},
                       {"false_pos_per_frame", fp}, {"edge_recall", edge}, {"frames", c.frames},
                       {"backend", o->backend}, {"device", pipeline.value()->deviceName()}};
      if (auto st = writeJsonFile(o->json, j.dump(2)); !st) return reportError(st.error());
    }
    return 0;
  }});
}

}  // namespace saccade::host
