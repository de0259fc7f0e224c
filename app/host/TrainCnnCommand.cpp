// `saccade train-cnn PATCHES -o WEIGHTS [--epochs 400] [--batch 50] [--alpha 1.0] [--seed S]
// [--test-fraction 0.2] [--threads 2] [--loss mse|logistic|softmax] [--alpha-end A] [--adam] [--init W]
// [--maps1 5 --maps2 4]`: the in-tree CNN trainer (vision/CnnTrainer.h).
// Holds out a stratified test split, prints the loss per epoch, the final test accuracy and the
// confusion matrix, and writes the weights with their test accuracy recorded in the file.
#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>

#include "core/Rng.h"
#include "host/Command.h"
#include "vision/CnnTrainer.h"

namespace saccade::host {

void addTrainCnnCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("train-cnn", "Train the recognition CNN on a patch file (from collect-patches)");
  struct Opts {
    std::vector<std::string> patches;
    std::string output, init;
    vision::CnnTrainOptions train;
    double testFraction = 0.2;
    int reportEvery = 10;
    std::string splitBy = "game";
    std::string loss = "mse";
    std::string checkOut;
    int limitPerClass = 0;
    vision::CnnLayout layout;
    bool checkpoint = false;
    bool evalOnly = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("patches", o->patches, "Patch file(s) written by `saccade collect-patches` (several are joined)")->required();
  cmd->add_option("-o,--output", o->output, "Weights file to write (e.g. assets/rooftop/cnn.bin); required unless --eval-only");
  cmd->add_option("--epochs", o->train.epochs, "Epochs (default 400, the thesis)")->check(CLI::Range(1, 100000));
  cmd->add_option("--batch", o->train.batch, "Mini-batch size (default 50, the thesis)")->check(CLI::Range(1, 100000));
  cmd->add_option("--alpha", o->train.alpha, "SGD learning rate (default 1.0, the thesis)")->check(CLI::Range(1e-6, 100.0));
  cmd->add_option("--seed", o->train.seed, "Seed of the split, the initialisation and the permutations (default 1)");
  cmd->add_option("--threads", o->train.threads, "Threads per batch (default 2; results depend on it)")->check(CLI::Range(1, 64));
  cmd->add_option("--test-fraction", o->testFraction, "Held-out fraction of each class (default 0.2)")->check(CLI::Range(0.0, 0.9));
  cmd->add_option("--split", o->splitBy, "Hold out whole games (game, default) or random patches per class (patch)")
      ->check(CLI::IsMember({"game", "patch"}));
  cmd->add_option("--momentum", o->train.momentum, "SGD momentum (default 0: plain SGD, the thesis)")->check(CLI::Range(0.0, 0.999));
  cmd->add_flag("--adam", o->train.adam, "Adam instead of SGD (--alpha is then Adam's step size, e.g. 0.003; --momentum is ignored)");
  cmd->add_option("--loss", o->loss, "Training loss: mse (default, the thesis), logistic (cross-entropy per sigmoid output) or softmax (cross-entropy over the classes)")
      ->check(CLI::IsMember({"mse", "logistic", "softmax"}));
  cmd->add_option("--alpha-end", o->train.alphaEnd, "Decay the learning rate geometrically from --alpha to this over the epochs (default 0: constant)")
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_flag("!--no-normalize", o->train.normalize, "Train on raw gray (the thesis) instead of standardised input folded into conv1");
  cmd->add_option("--check-out", o->checkOut, "Also write 10 held-out test patches per class here (the shipped-weights test data)");
  cmd->add_option("--limit-per-class", o->limitPerClass, "Use at most N patches per class (seeded choice; 0 = all)")->check(CLI::Range(0, 10000000));
  cmd->add_flag("--eval-only", o->evalOnly, "Only evaluate --init on the test split (confusion matrix); writes nothing");
  cmd->add_flag("--checkpoint", o->checkpoint, "Write the weights to the output at every report (a stopped run keeps them)");
  cmd->add_option("--init", o->init, "Start from these weights instead of a random initialisation");
  auto* maps1 = cmd->add_option("--maps1", o->layout.maps1, "conv1 maps of a net trained from scratch (default 5, the thesis)")
                    ->check(CLI::Range(1, vision::kCnnMaxMaps));
  auto* maps2 = cmd->add_option("--maps2", o->layout.maps2, "conv2 maps of a net trained from scratch (default 4, the thesis)")
                    ->check(CLI::Range(1, vision::kCnnMaxMaps));
  cmd->add_option("--report-every", o->reportEvery, "Print test accuracy every N epochs (default 10)")->check(CLI::Range(1, 100000));
  out.push_back({cmd, [o, maps1, maps2]() -> int {
    o->train.loss = o->loss == "logistic" ? vision::CnnLoss::Logistic
                    : o->loss == "softmax"  ? vision::CnnLoss::Softmax
                                            : vision::CnnLoss::Mse;
    auto set = vision::loadPatchSet(o->patches.front());
    if (!set) return reportError(set.error());
    for (size_t f = 1; f < o->patches.size(); ++f) {
      auto more = vision::loadPatchSet(o->patches[f]);
      if (!more) return reportError(more.error());
      for (size_t i = 0; i < more->size(); ++i) set->add(more->patch(i), more->labels[i], more->origins[i]);
    }
    if (o->output.empty() && !o->evalOnly)
      return reportError(core::makeError(core::ErrorCode::Usage, "train-cnn: -o/--output is required"));
    if (!o->evalOnly) {  // Fail on an unwritable output before hours of training.
      std::ofstream probe(o->output + ".tmp", std::ios::binary | std::ios::trunc);
      if (!probe) return reportError(core::makeError(core::ErrorCode::BadInput, o->output + ": cannot write CNN weights file"));
    }
    if (!o->evalOnly) std::remove((o->output + ".tmp").c_str());
    core::Rng seedRng(o->train.seed);
    if (o->limitPerClass > 0) {
      vision::PatchSet limited;
      core::Rng pick = seedRng.fork(3);
      std::array<std::vector<size_t>, vision::kCnnClasses> idx;
      for (size_t i = 0; i < set->size(); ++i) idx[set->labels[i]].push_back(i);
      std::vector<size_t> chosen;
      for (auto& v : idx) {
        for (size_t i = v.size(); i > 1; --i)
          std::swap(v[i - 1], v[static_cast<size_t>(pick.uniformInt(0, static_cast<int64_t>(i - 1)))]);
        if (v.size() > static_cast<size_t>(o->limitPerClass)) v.resize(static_cast<size_t>(o->limitPerClass));
        chosen.insert(chosen.end(), v.begin(), v.end());
      }
      std::sort(chosen.begin(), chosen.end());
      for (size_t i : chosen) limited.add(set->patch(i), set->labels[i], set->origins[i]);
      set = std::move(limited);
    }
    vision::PatchSet train, test;
    if (o->splitBy == "game")
      set->splitByGame(o->testFraction, seedRng.fork(1).next(), train, test);
    else
      set->split(o->testFraction, seedRng.fork(1).next(), train, test);
    const auto counts = set->classCounts();
    const auto testCounts = test.classCounts();
    std::printf("train-cnn: %zu patches (runner %zu, non-lethal %zu, lethal %zu, other %zu): %zu train, %zu test "
                "(split by %s; test runner %zu, non-lethal %zu, lethal %zu, other %zu)\n",
                set->size(), counts[0], counts[1], counts[2], counts[3], train.size(), test.size(), o->splitBy.c_str(),
                testCounts[0], testCounts[1], testCounts[2], testCounts[3]);
    std::printf("train-cnn: epochs %d, batch %d, %s alpha %g -> %g, momentum %g, loss %s, normalize %s, seed %llu, threads %d\n",
                o->train.epochs, o->train.batch, o->train.adam ? "adam" : "sgd", static_cast<double>(o->train.alpha),
                static_cast<double>(o->train.alphaEnd > 0 ? o->train.alphaEnd : o->train.alpha),
                static_cast<double>(o->train.momentum), vision::cnnLossName(o->train.loss), o->train.normalize ? "on" : "off",
                static_cast<unsigned long long>(o->train.seed), o->train.threads);
    vision::CnnWeights init;
    if (o->init.empty()) {
      core::Rng rng = seedRng.fork(2);
      init = vision::CnnWeights::randomInit(rng, o->layout);
    } else {
      auto w = vision::loadCnnWeights(o->init);
      if (!w) return reportError(w.error());
      init = std::move(w.value());
      if ((maps1->count() > 0 || maps2->count() > 0) && !(init.layout == o->layout))
        return reportError(core::makeError(
            core::ErrorCode::Usage, "train-cnn: --maps1 " + std::to_string(o->layout.maps1) + " --maps2 " +
                                        std::to_string(o->layout.maps2) + " differ from --init's " +
                                        std::to_string(init.layout.maps1) + " and " + std::to_string(init.layout.maps2) +
                                        " maps"));
    }
    std::printf("train-cnn: net %d/%d maps, %zu parameters\n", init.layout.maps1, init.layout.maps2, init.params.size());
    if (o->evalOnly) {
      if (o->init.empty())
        return reportError(core::makeError(core::ErrorCode::Usage, "train-cnn: --eval-only needs --init WEIGHTS"));
      const auto ev = vision::evaluateCnn(init, test);
      std::printf("test accuracy %.4f (%zu/%zu), test loss %.6f\n", ev.accuracy(), ev.correct, ev.total,
                  vision::cnnLoss(init, test, o->train.loss));
      std::printf("test confusion matrix:\n%s", ev.table().c_str());
      return 0;
    }
    auto result = vision::trainCnn(train, init, o->train, [&](const vision::EpochReport& e) {
      std::printf("epoch %4d  loss %.6f  smoothed %.6f  %.2f s", e.epoch, e.loss, e.smoothedLoss, e.seconds);
      if (e.weights && (e.epoch % o->reportEvery == 0 || e.epoch == o->train.epochs)) {
        // Checkpoint: a stopped run keeps its last report's weights (with their test accuracy).
        vision::CnnWeights snapshot = *e.weights;
        if (test.size()) {
          snapshot.testAccuracy = static_cast<float>(vision::evaluateCnn(snapshot, test).accuracy());
          std::printf("  test accuracy %.4f", static_cast<double>(snapshot.testAccuracy));
        }
        if (o->checkpoint) (void)vision::saveCnnWeights(o->output, snapshot);
      }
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
                testEval.total, vision::cnnLoss(w, test, o->train.loss));
    std::printf("test confusion matrix:\n%s", testEval.table().c_str());
    if (auto st = vision::saveCnnWeights(o->output, w); !st) return reportError(st.error());
    if (!o->checkOut.empty()) {
      vision::PatchSet check;
      std::array<int, vision::kCnnClasses> taken{};
      core::Rng pick = seedRng.fork(4);
      std::vector<size_t> order(test.size());
      for (size_t i = 0; i < order.size(); ++i) order[i] = i;
      for (size_t i = order.size(); i > 1; --i)
        std::swap(order[i - 1], order[static_cast<size_t>(pick.uniformInt(0, static_cast<int64_t>(i - 1)))]);
      for (size_t i : order)
        if (taken[test.labels[i]]++ < 10) check.add(test.patch(i), test.labels[i], test.origins[i]);
      if (auto st = vision::savePatchSet(o->checkOut, check); !st) return reportError(st.error());
      std::printf("wrote %s (%zu held-out patches)\n", o->checkOut.c_str(), check.size());
    }
    std::printf("wrote %s\n", o->output.c_str());
    return 0;
  }});
}

}  // namespace saccade::host
