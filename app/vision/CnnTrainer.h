// The in-tree CNN trainer (DeepLearnToolbox cnntrain semantics: MSE on sigmoid outputs, plain
// mini-batch SGD, alpha 1.0, batch 50, a fresh permutation each epoch; cross-entropy losses as a
// measured option) and the labelled patch set it learns from, with its file format (written by
// `saccade collect-patches`). CPU only.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "core/Result.h"
#include "vision/CnnWeights.h"

namespace saccade::vision {

// Where a patch came from (for inspection; the trainer ignores it).
struct PatchOrigin {
  uint32_t game = 0;   // game seed
  uint32_t frame = 0;  // frame index in that game
  uint32_t x = 0, y = 0;  // centre, working px
};

struct PatchSet {
  std::vector<float> pixels;     // size()*900, row-major patches back to back, gray in [0,1]
  std::vector<uint32_t> labels;  // CnnClass per patch
  std::vector<PatchOrigin> origins;
  size_t size() const { return labels.size(); }
  const float* patch(size_t i) const { return pixels.data() + i * kCnnPatchPixels; }
  void add(const float* patch, uint32_t label, PatchOrigin origin = {});
  std::array<size_t, kCnnClasses> classCounts() const;
  // Deterministic split: `testFraction` of each class (shuffled by `seed`) goes to the test set.
  void split(double testFraction, uint64_t seed, PatchSet& train, PatchSet& test) const;
  // Split by source game (origins[i].game): whole games, drawn in a seeded order, go to the test
  // set until it holds >= testFraction of the patches. Near-duplicate patches of consecutive
  // frames then never straddle the split. Falls back to split() if there is only one game.
  void splitByGame(double testFraction, uint64_t seed, PatchSet& train, PatchSet& test) const;
};

// Patch file, version 1 (little-endian): char magic[4] "SPAT", u32 version, u32 patch side (30),
// u32 classes (4), u32 count, then per patch: u32 label, u32 game, u32 frame, u32 x, u32 y,
// f32 pixels[900]; then u32 checksum (FNV-1a 32 of every byte before it).
core::Status savePatchSet(const std::string& path, const PatchSet& set);
core::Result<PatchSet> loadPatchSet(const std::string& path);

// Training loss on the 4 outputs. Inference is the same for all three (argmax of the sigmoid
// outputs equals argmax of the pre-activations, so softmax needs no change in any kernel).
enum class CnnLoss {
  Mse,       // 1/2 sum (sigm(z) - y)^2: DeepLearnToolbox, the thesis
  Logistic,  // -sum y ln sigm(z) + (1-y) ln(1-sigm(z)): cross-entropy per sigmoid output
  Softmax,   // -ln softmax(z)_label: cross-entropy over the 4 classes
};
const char* cnnLossName(CnnLoss loss);

struct CnnTrainOptions {
  int epochs = 400;       // thesis
  int batch = 50;         // thesis
  float alpha = 1.0f;     // thesis learning rate
  uint64_t seed = 1;      // initialisation and per-epoch permutations
  int threads = 2;        // a batch is split over this many threads; results depend on it, not on timing
  // Improvements over the thesis recipe (measured in app/vision/CNN.md):
  bool normalize = true;  // train on (x - mean) / std of the training pixels; folded into conv1 at the
                          // end, so the shipped weights still take raw gray in [0,1]
  float momentum = 0.0f;  // classical momentum on the SGD step (0 = plain SGD as the thesis)
  CnnLoss loss = CnnLoss::Mse;
  float alphaEnd = 0.0f;  // > 0: the learning rate decays geometrically from alpha to alphaEnd over the epochs
  // Adam (Kingma & Ba) instead of SGD: per-parameter steps alpha * m / (sqrt(v) + eps) from the
  // batch-mean gradient's running moments (beta1 0.9, beta2 0.999, eps 1e-8, bias-corrected);
  // alpha is then the step size (~1e-3), not the SGD rate. momentum is ignored.
  bool adam = false;
};

struct EpochReport {
  int epoch = 0;              // 1-based
  double loss = 0;            // mean over the epoch's batches of the training loss per sample
  double smoothedLoss = 0;    // DeepLearnToolbox rL: 0.99 rL + 0.01 L per batch
  double seconds = 0;         // wall time of the epoch
  const CnnWeights* weights = nullptr;  // the weights after this epoch (valid during the callback)
};

// Trains from `init` (use CnnWeights::randomInit). Each epoch draws a permutation of the training
// set and runs floor(m / batch) full batches (the remainder, different each epoch, is skipped:
// DeepLearnToolbox errors instead). `onEpoch` may return false to stop early.
core::Result<CnnWeights> trainCnn(const PatchSet& train, const CnnWeights& init, const CnnTrainOptions& options,
                                  const std::function<bool(const EpochReport&)>& onEpoch = {});

// Gradient of one sample's loss (added to `grad`, flat layout, w.layout.count() floats); returns the loss.
// Exposed for the finite-difference test.
float cnnGradient(const CnnWeights& w, const float* patch, uint32_t label, std::vector<float>& grad,
                  CnnLoss loss = CnnLoss::Mse);

// Mean loss per sample over the set (one-hot targets).
double cnnLoss(const CnnWeights& w, const PatchSet& set, CnnLoss loss = CnnLoss::Mse);

struct CnnEvaluation {
  std::array<std::array<uint32_t, kCnnClasses>, kCnnClasses> confusion{};  // [true][predicted]
  size_t correct = 0, total = 0;
  double accuracy() const { return total ? static_cast<double>(correct) / static_cast<double>(total) : 0.0; }
  std::string table() const;  // printable confusion matrix
};
CnnEvaluation evaluateCnn(const CnnWeights& w, const PatchSet& set);

}  // namespace saccade::vision
