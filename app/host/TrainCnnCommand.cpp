// `saccade train-cnn PATCHES -o WEIGHTS [--epochs 400] [--batch 50] [--alpha 1.0] [--seed S]
// [--test-fraction 0.2] [--threads 2] [--init W]`: the in-tree CNN trainer (vision/CnnTrainer.h).
// Holds out a stratified test split, prints the loss per epoch, the final test accuracy and the
// confusion matrix, and writes the weights with their test accuracy recorded in the file.
#include <cstdio>
#include <fstream>

#include "core/Rng.h"
#include "host/Command.h"
#include "vision/CnnTrainer.h"

namespace saccade::host {

void addTrainCnnCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("train-cnn", "Train the recognition CNN on a patch file (from collect-patches)");
  struct Opts {
    std::string patches, output, init;
    vision::CnnTrainOptions train;
    double testFraction = 0.2;
    int reportEvery = 10;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("patches", o->patches, "Patch file written by `saccade collect-patches`")->required();
  cmd->add_option("-o,--output", o->output, "Weights file to write (e.g. assets/rooftop/cnn.bin)")->required();
  cmd->add_option("--epochs", o->train.epochs, "Epochs (default 400, the thesis)")->check(CLI::Range(1, 100000));
  cmd->add_option("--batch", o->train.batch, "Mini-batch size (default 50, the thesis)")->check(CLI::Range(1, 100000));
  cmd->add_option("--alpha", o->train.alpha, "SGD learning rate (default 1.0, the thesis)")->check(CLI::Range(1e-6, 100.0));
  cmd->add_option("--seed", o->train.seed, "Seed of the split, the initialisation and the permutations (default 1)");
  cmd->add_option("--threads", o->train.threads, "Threads per batch (default 2; results depend on it)")->check(CLI::Range(1, 64));
  cmd->add_option("--test-fraction", o->testFraction, "Held-out fraction of each class (default 0.2)")->check(CLI::Range(0.0, 0.9));
  cmd->add_option("--init", o->init, "Start from these weights instead of a random initialisation");
  cmd->add_option("--report-every", o->reportEvery, "Print test accuracy every N epochs (default 10)")->check(CLI::Range(1, 100000));
  out.push_back({cmd, [o]() -> int {
    auto set = vision::loadPatchSet(o->patches);
    if (!set) return reportError(set.error());
    {  // Fail on an unwritable output before hours of training.
      std::ofstream probe(o->output + ".tmp", std::ios::binary | std::ios::trunc);
      if (!probe) return reportError(core::makeError(core::ErrorCode::BadInput, o->output + ": cannot write CNN weights file"));
    }
    std::remove((o->output + ".tmp").c_str());
    core::Rng seedRng(o->train.seed);
    vision::PatchSet train, test;
    set->split(o->testFraction, seedRng.fork(1).next(), train, test);
    const auto counts = set->classCounts();
    std::printf("train-cnn: %zu patches (runner %zu, non-lethal %zu, lethal %zu, other %zu): %zu train, %zu test\n",
                set->size(), counts[0], counts[1], counts[2], counts[3], train.size(), test.size());
    std::printf("train-cnn: epochs %d, batch %d, alpha %g, seed %llu, threads %d\n", o->train.epochs,
                o->train.batch, static_cast<double>(o->train.alpha),
                static_cast<unsigned long long>(o->train.seed), o->train.threads);
    vision::CnnWeights init;
    if (o->init.empty()) {
      core::Rng rng = seedRng.fork(2);
      init = vision::CnnWeights::randomInit(rng);
    } else {
      auto w = vision::loadCnnWeights(o->init);
      if (!w) return reportError(w.error());
      init = std::move(w.value());
    }
    auto result = vision::trainCnn(train, init, o->train, [&](const vision::EpochReport& e) {
      std::printf("epoch %4d  loss %.6f  smoothed %.6f  %.2f s", e.epoch, e.loss, e.smoothedLoss, e.seconds);
      if (e.weights && test.size() && (e.epoch % o->reportEvery == 0 || e.epoch == o->train.epochs))
        std::printf("  test accuracy %.4f", vision::evaluateCnn(*e.weights, test).accuracy());
      std::printf("\n");
      std::fflush(stdout);
      return true;
    });
    if (!result) return reportError(result.error());
    vision::CnnWeights& w = result.value();
    const auto trainEval = vision::evaluateCnn(w, train);
    const auto testEval = vision::evaluateCnn(w, test);
    w.testAccuracy = static_cast<float>(test.size() ? testEval.accuracy() : -1.0);
    std::printf("train accuracy %.4f (%zu/%zu)\n", trainEval.accuracy(), trainEval.correct, trainEval.total);
    std::printf("test accuracy %.4f (%zu/%zu), test loss %.6f\n", testEval.accuracy(), testEval.correct,
                testEval.total, vision::cnnLoss(w, test));
    std::printf("test confusion matrix:\n%s", testEval.table().c_str());
    if (auto st = vision::saveCnnWeights(o->output, w); !st) return reportError(st.error());
    std::printf("wrote %s\n", o->output.c_str());
    return 0;
  }});
}

}  // namespace saccade::host
