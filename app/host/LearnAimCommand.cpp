// `saccade learn-aim --frames DIR_OR_PNG... -o assets/<game>/aim_basis.bin`: learns the AIM basis
// (AimLearn.h) from game frames: each frame resized to the working size and by aim.scale as the
// AIM stage sees it, random p x p x 3 patches, PCA whitening keeping --variance, symmetric FastICA.
// Prints the components kept and the convergence. Frames: PNG files or directories of them, or the
// headless reference game (--game rooftop --frames-count N): episodes played alternately by the
// oracle and the random baseline (restarting on death), a frame kept every 4-20 ticks.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "core/Log.h"
#include "core/Rng.h"
#include "host/Command.h"
#include "host/ParamOptions.h"
#include "vision/AimLearn.h"
#include "vision/ImageFile.h"
#include "vision/VisionParams.h"
#include "rooftop/RooftopBaselines.h"
#include "rooftop/RooftopGame.h"

namespace saccade::host {

namespace {

core::Result<std::vector<std::string>> framePaths(const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  for (const auto& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> files;
      for (const auto& e : fs::directory_iterator(in, ec)) {
        auto ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (e.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".ppm"))
          files.push_back(e.path().string());
      }
      if (ec) return core::makeError(core::ErrorCode::BadInput, in + ": cannot list the frame directory");
      if (files.empty()) return core::makeError(core::ErrorCode::BadInput, in + ": no image files (.png, .jpg, .ppm) in the frame directory");
      std::sort(files.begin(), files.end());
      out.insert(out.end(), files.begin(), files.end());
    } else if (fs::is_regular_file(in, ec)) {
      out.push_back(in);
    } else {
      return core::makeError(core::ErrorCode::BadInput, in + ": no such frame directory or image file");
    }
  }
  return out;
}

// Frames of the headless game, converted to AIM planes as they are rendered (no frame is kept).
std::vector<vision::AimPlanes> gameFrames(int count, uint64_t seed, int W, int H, float scale) {
  namespace rt = games::rooftop;
  core::Rng rng = core::Rng(seed).fork(0x6a3e);
  rt::RooftopGame game;
  std::unique_ptr<rt::Policy> policy;
  std::vector<uint8_t> pixels(games::kFrameBytes);
  std::vector<vision::AimPlanes> out;
  uint64_t episodeSeed = seed;
  auto newEpisode = [&] {
    ++episodeSeed;
    game.reset(episodeSeed);
    policy = rt::makePolicy(rng.chance(0.5) ? "oracle" : "random");
    policy->reset(episodeSeed);
  };
  newEpisode();
  int64_t wait = rng.uniformInt(4, 20), ticks = 0;
  while (static_cast<int>(out.size()) < count) {
    game.step(policy->act(game.world()));
    ++ticks;
    if (game.isOver() || ticks > 60 * 120) {
      newEpisode();
      ticks = 0;
      continue;
    }
    if (--wait > 0) continue;
    wait = rng.uniformInt(4, 20);
    game.render(pixels);
    core::Frame f;
    f.width = games::kFrameWidth;
    f.height = games::kFrameHeight;
    f.rgba = pixels;
    out.push_back(vision::aimPlanesFromFrame(f, W, H, scale));
  }
  return out;
}

}  // namespace

void addLearnAimCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("learn-aim", "Learn an AIM saliency basis (PCA + FastICA) from game frames");
  struct Opts {
    std::vector<std::string> frames;
    std::string output, game;
    int framesCount = 400;
    int patches = 100000, patch = 9, maxComponents = 32, maxFrames = 5000;
    double variance = 0.95;
    uint64_t seed = 1;
    ParamOptions params;
  };
  auto o = std::make_shared<Opts>();
  auto* frames = cmd->add_option("--frames", o->frames, "Frame images (PNG, ...) or directories of them")->take_all();
  auto* game = cmd->add_option("--game", o->game, "Sample frames from a headless reference game instead")
                   ->check(CLI::IsMember({"rooftop"}));
  frames->excludes(game);
  cmd->add_option("--frames-count", o->framesCount, "Frames to sample from --game")->check(CLI::Range(1, 100000));
  cmd->add_option("-o,--output", o->output, "Output basis file (e.g. assets/rooftop/aim_basis.bin)")->required();
  cmd->add_option("--patches", o->patches, "Random patches to sample")->check(CLI::Range(1000, 2000000));
  cmd->add_option("--patch", o->patch, "Patch side p in AIM px (odd)")->check(CLI::Range(1, 31));
  cmd->add_option("--variance", o->variance, "PCA variance fraction to keep")->check(CLI::Range(0.5, 1.0));
  cmd->add_option("--max-components", o->maxComponents, "Most ICA components (basis rows) to keep")->check(CLI::Range(1, 64));
  cmd->add_option("--max-frames", o->maxFrames, "Use at most this many frames (evenly spaced)")->check(CLI::Range(1, 1000000));
  cmd->add_option("--seed", o->seed, "Seed of the patch sampling and of FastICA's start");
  o->params.addTo(*cmd);
  out.push_back({cmd, [o]() -> int {
    core::ParamRegistry registry;
    if (auto st = vision::declareVisionParams(registry); !st) return reportError(st.error());
    if (auto st = o->params.apply(registry); !st) return reportError(st.error());
    if (o->patch % 2 == 0) return reportError(core::makeError(core::ErrorCode::Usage, "--patch must be odd"));
    if (o->frames.empty() && o->game.empty())
      return reportError(core::makeError(core::ErrorCode::Usage, "learn-aim: give --frames PATH... or --game rooftop"));
    const int W = registry.integer32("vision.width"), H = registry.integer32("vision.height");
    const float scale = registry.real("aim.scale");
    std::vector<vision::AimPlanes> planes;
    size_t total = 0, use = 0;
    if (!o->game.empty()) {
      planes = gameFrames(o->framesCount, o->seed, W, H, scale);
      total = use = planes.size();
    } else {
      auto paths = framePaths(o->frames);
      if (!paths) return reportError(paths.error());
      total = paths->size();
      use = std::min(total, static_cast<size_t>(o->maxFrames));
      for (size_t i = 0; i < use; ++i) {
        const auto& path = (*paths)[i * total / use];
        auto frame = vision::loadFrame(path);
        if (!frame) return reportError(frame.error());
        planes.push_back(vision::aimPlanesFromFrame(frame.value(), W, H, scale));
      }
    }
    vision::AimLearnOptions lo;
    lo.patch = o->patch;
    lo.patches = o->patches;
    lo.variance = o->variance;
    lo.maxComponents = o->maxComponents;
    lo.scale = scale;
    lo.seed = o->seed;
    lo.ica.seed = o->seed;
    const std::string source = o->game.empty() ? "files" : "game " + o->game;
    std::printf("learn-aim: %s: %zu frames (of %zu) at %dx%d * scale %.3g, %d patches of %dx%dx3, seed %llu\n",
                source.c_str(), use, total, W, H,
                static_cast<double>(scale), o->patches, o->patch, o->patch, static_cast<unsigned long long>(o->seed));
    std::fflush(stdout);
    vision::FastIcaResult report;
    auto basis = vision::learnAimBasis(planes, lo, &report);
    if (!basis) return reportError(basis.error());
    std::printf("PCA: kept %d components (%.2f%% of the variance; asked %.2f%%, at most %d)\n", report.components,
                100.0 * report.varianceKept, 100.0 * o->variance, o->maxComponents);
    std::printf("FastICA (symmetric, tanh): %s after %d iterations (delta %.3g)\n",
                report.converged ? "converged" : "NOT converged", report.iterations, report.delta);
    if (auto st = vision::saveAimBasis(o->output, basis.value()); !st) return reportError(st.error());
    std::printf("wrote %s (K=%d, p=%d, learned at scale %.3g)\n", o->output.c_str(), basis->features, basis->patch,
                static_cast<double>(scale));
    return 0;
  }});
}

}  // namespace saccade::host
