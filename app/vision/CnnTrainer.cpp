// Implementation of the CNN trainer and the patch file (CnnTrainer.h). Forward and backward passes
// follow DeepLearnToolbox cnnff/cnnbp (algorithms.md section 2) in correlation form.
#include "vision/CnnTrainer.h"
#include "core/Bytes.h"
#include "core/FileIO.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numeric>
#include <sstream>
#include <thread>

#include "core/Rng.h"
#include "vision/ref/CnnRef.h"

namespace saccade::vision {

namespace {

inline float sigm(float x) { return 1.0f / (1.0f + std::exp(-x)); }

// Activations of one forward pass, kept for the backward pass.
struct Activations {
  float a1[kCnnMaxMaps][kCnnConv1][kCnnConv1];
  float p1[kCnnMaxMaps][kCnnPool1][kCnnPool1];
  float a2[kCnnMaxMaps][kCnnConv2][kCnnConv2];
  float fv[kCnnMaxMaps * kCnnPool2 * kCnnPool2];
  float z[kCnnClasses];  // output pre-activations
  float o[kCnnClasses];  // sigm(z)
};

void forward(const CnnWeights& w, const float* x, Activations& A) {
  const int M1 = w.layout.maps1, M2 = w.layout.maps2, NF = w.layout.features();
  for (int m = 0; m < M1; ++m) {
    const float* k = w.w1() + m * kCnnK1 * kCnnK1;
    for (int y = 0; y < kCnnConv1; ++y) {
      // Row-wise accumulation: the inner loop runs along x and vectorises.
      float z[kCnnConv1];
      for (float& v : z) v = w.b1()[m];
      for (int u = 0; u < kCnnK1; ++u)
        for (int v = 0; v < kCnnK1; ++v) {
          const float kv = k[u * kCnnK1 + v];
          const float* xr = x + (y + u) * kCnnPatch + v;
          for (int xx = 0; xx < kCnnConv1; ++xx) z[xx] += xr[xx] * kv;
        }
      for (int xx = 0; xx < kCnnConv1; ++xx) A.a1[m][y][xx] = sigm(z[xx]);
    }
    for (int y = 0; y < kCnnPool1; ++y)
      for (int xx = 0; xx < kCnnPool1; ++xx)
        A.p1[m][y][xx] = 0.25f * (A.a1[m][2 * y][2 * xx] + A.a1[m][2 * y][2 * xx + 1] + A.a1[m][2 * y + 1][2 * xx] +
                                  A.a1[m][2 * y + 1][2 * xx + 1]);
  }
  for (int n = 0; n < M2; ++n) {
    float z2[kCnnConv2][kCnnConv2];
    for (auto& row : z2)
      for (float& v : row) v = w.b2()[n];
    for (int m = 0; m < M1; ++m) {
      const float* k = w.w2() + (n * M1 + m) * kCnnK2 * kCnnK2;
      for (int u = 0; u < kCnnK2; ++u)
        for (int v = 0; v < kCnnK2; ++v) {
          const float kv = k[u * kCnnK2 + v];
          for (int y = 0; y < kCnnConv2; ++y)
            for (int xx = 0; xx < kCnnConv2; ++xx) z2[y][xx] += A.p1[m][y + u][xx + v] * kv;
        }
    }
    for (int y = 0; y < kCnnConv2; ++y)
      for (int xx = 0; xx < kCnnConv2; ++xx) A.a2[n][y][xx] = sigm(z2[y][xx]);
    for (int r = 0; r < kCnnPool2; ++r)
      for (int c = 0; c < kCnnPool2; ++c)
        A.fv[cnnFeatureIndex(n, r, c)] = 0.25f * (A.a2[n][2 * r][2 * c] + A.a2[n][2 * r][2 * c + 1] +
                                                  A.a2[n][2 * r + 1][2 * c] + A.a2[n][2 * r + 1][2 * c + 1]);
  }
  for (int j = 0; j < kCnnClasses; ++j) {
    float z = w.bf()[j];
    for (int f = 0; f < NF; ++f) z += w.wf()[j * NF + f] * A.fv[f];
    A.z[j] = z;
    A.o[j] = sigm(z);
  }
}

// Loss of one sample and its derivative by the output pre-activations z.
float outputDelta(const Activations& A, uint32_t label, CnnLoss loss, float od[kCnnClasses]) {
  float L = 0.0f;
  if (loss == CnnLoss::Softmax) {
    float zmax = A.z[0];
    for (int j = 1; j < kCnnClasses; ++j) zmax = std::max(zmax, A.z[j]);
    float e[kCnnClasses], sum = 0.0f;
    for (int j = 0; j < kCnnClasses; ++j) sum += e[j] = std::exp(A.z[j] - zmax);
    for (int j = 0; j < kCnnClasses; ++j) od[j] = e[j] / sum - (static_cast<uint32_t>(j) == label ? 1.0f : 0.0f);
    return std::log(sum) - (A.z[label] - zmax);
  }
  for (int j = 0; j < kCnnClasses; ++j) {
    const float y = static_cast<uint32_t>(j) == label ? 1.0f : 0.0f;
    const float e = A.o[j] - y;
    if (loss == CnnLoss::Mse) {
      L += 0.5f * e * e;
      od[j] = e * A.o[j] * (1.0f - A.o[j]);
    } else {
      // ln(1 + exp(-z)) for y = 1, ln(1 + exp(z)) for y = 0, in a form that cannot overflow.
      const float s = y > 0.5f ? -A.z[j] : A.z[j];
      L += std::max(s, 0.0f) + std::log1p(std::exp(-std::abs(s)));
      od[j] = e;
    }
  }
  return L;
}

// Adds the gradient of one sample's loss to `g` (flat layout); returns its loss.
float backward(const CnnWeights& w, const float* x, uint32_t label, CnnLoss lossKind, Activations& A,
               std::vector<float>& g) {
  forward(w, x, A);
  float od[kCnnClasses];
  const float loss = outputDelta(A, label, lossKind, od);
  const CnnLayout& L = w.layout;
  const int M1 = L.maps1, M2 = L.maps2, NF = L.features();
  float* gWf = g.data() + L.wf();
  float* gBf = g.data() + L.bf();
  float fvd[kCnnMaxMaps * kCnnPool2 * kCnnPool2] = {};
  for (int j = 0; j < kCnnClasses; ++j) {
    gBf[j] += od[j];
    for (int f = 0; f < NF; ++f) {
      gWf[j * NF + f] += od[j] * A.fv[f];
      fvd[f] += w.wf()[j * NF + f] * od[j];
    }
  }
  // conv2 deltas: sigmoid derivative times the pooled delta spread over its 2x2 block / 4.
  float d2[kCnnMaxMaps][kCnnConv2][kCnnConv2];
  for (int n = 0; n < M2; ++n) {
    float db = 0.0f;
    for (int y = 0; y < kCnnConv2; ++y)
      for (int xx = 0; xx < kCnnConv2; ++xx) {
        const float a = A.a2[n][y][xx];
        d2[n][y][xx] = a * (1.0f - a) * fvd[cnnFeatureIndex(n, y / 2, xx / 2)] * 0.25f;
        db += d2[n][y][xx];
      }
    g[static_cast<size_t>(L.b2() + n)] += db;
  }
  float dp1[kCnnMaxMaps][kCnnPool1][kCnnPool1] = {};
  for (int n = 0; n < M2; ++n)
    for (int m = 0; m < M1; ++m) {
      const float* k = w.w2() + (n * M1 + m) * kCnnK2 * kCnnK2;
      float* gk = g.data() + L.w2() + (n * M1 + m) * kCnnK2 * kCnnK2;
      for (int u = 0; u < kCnnK2; ++u)
        for (int v = 0; v < kCnnK2; ++v) {
          const float kv = k[u * kCnnK2 + v];
          float acc[kCnnConv2] = {};
          for (int y = 0; y < kCnnConv2; ++y)
            for (int xx = 0; xx < kCnnConv2; ++xx) {
              acc[xx] += d2[n][y][xx] * A.p1[m][y + u][xx + v];
              dp1[m][y + u][xx + v] += d2[n][y][xx] * kv;
            }
          float sum = 0.0f;
          for (float a : acc) sum += a;
          gk[u * kCnnK2 + v] += sum;
        }
    }
  for (int m = 0; m < M1; ++m) {
    float d1[kCnnConv1][kCnnConv1];
    float db = 0.0f;
    for (int y = 0; y < kCnnConv1; ++y)
      for (int xx = 0; xx < kCnnConv1; ++xx) {
        const float a = A.a1[m][y][xx];
        d1[y][xx] = a * (1.0f - a) * dp1[m][y / 2][xx / 2] * 0.25f;
        db += d1[y][xx];
      }
    g[static_cast<size_t>(L.b1() + m)] += db;
    float* gk = g.data() + L.w1() + m * kCnnK1 * kCnnK1;
    for (int u = 0; u < kCnnK1; ++u)
      for (int v = 0; v < kCnnK1; ++v) {
        float acc[kCnnConv1] = {};  // one partial sum per column: vectorises without reassociation
        for (int y = 0; y < kCnnConv1; ++y) {
          const float* xr = x + (y + u) * kCnnPatch + v;
          for (int xx = 0; xx < kCnnConv1; ++xx) acc[xx] += d1[y][xx] * xr[xx];
        }
        float sum = 0.0f;
        for (float a : acc) sum += a;
        gk[u * kCnnK1 + v] += sum;
      }
  }
  return loss;
}

using core::fnv1a32;
template <class T> void put(std::string& s, T v) { core::putBytes(s, v); }
template <class T> T get(std::string_view s, size_t& at) { return core::getBytes<T>(s, at); }
constexpr char kPatchMagic[4] = {'S', 'P', 'A', 'T'};
constexpr size_t kPatchHeader = 4 + 4 * 4;
constexpr size_t kPatchRecord = 5 * 4 + kCnnPatchPixels * 4;

}  // namespace

const char* cnnLossName(CnnLoss loss) {
  switch (loss) {
    case CnnLoss::Mse: return "mse";
    case CnnLoss::Logistic: return "logistic";
    case CnnLoss::Softmax: return "softmax";
  }
  return "?";
}

float cnnGradient(const CnnWeights& w, const float* patch, uint32_t label, std::vector<float>& grad, CnnLoss loss) {
  grad.resize(static_cast<size_t>(w.layout.count()));
  auto A = std::make_unique<Activations>();
  return backward(w, patch, label, loss, *A, grad);
}

void PatchSet::add(const float* p, uint32_t label, PatchOrigin origin) {
  pixels.insert(pixels.end(), p, p + kCnnPatchPixels);
  labels.push_back(label);
  origins.push_back(origin);
}

std::array<size_t, kCnnClasses> PatchSet::classCounts() const {
  std::array<size_t, kCnnClasses> c{};
  for (uint32_t l : labels)
    if (l < kCnnClasses) ++c[l];
  return c;
}

void PatchSet::split(double testFraction, uint64_t seed, PatchSet& train, PatchSet& test) const {
  train = {};
  test = {};
  core::Rng rng(seed);
  for (uint32_t cls = 0; cls < kCnnClasses; ++cls) {
    std::vector<size_t> idx;
    for (size_t i = 0; i < size(); ++i)
      if (labels[i] == cls) idx.push_back(i);
    for (size_t i = idx.size(); i > 1; --i)
      std::swap(idx[i - 1], idx[static_cast<size_t>(rng.uniformInt(0, static_cast<int64_t>(i - 1)))]);
    const size_t nTest = static_cast<size_t>(std::llround(testFraction * static_cast<double>(idx.size())));
    for (size_t k = 0; k < idx.size(); ++k) (k < nTest ? test : train).add(patch(idx[k]), cls, origins[idx[k]]);
  }
}

void PatchSet::splitByGame(double testFraction, uint64_t seed, PatchSet& train, PatchSet& test) const {
  std::vector<uint32_t> games;
  for (const auto& o : origins) games.push_back(o.game);
  std::sort(games.begin(), games.end());
  games.erase(std::unique(games.begin(), games.end()), games.end());
  if (games.size() < 2) return split(testFraction, seed, train, test);
  core::Rng rng(seed);
  for (size_t i = games.size(); i > 1; --i)
    std::swap(games[i - 1], games[static_cast<size_t>(rng.uniformInt(0, static_cast<int64_t>(i - 1)))]);
  std::vector<uint32_t> testGames;
  size_t nTest = 0;
  for (uint32_t g : games) {
    if (static_cast<double>(nTest) >= testFraction * static_cast<double>(size()) || testGames.size() + 1 == games.size()) break;
    testGames.push_back(g);
    for (const auto& o : origins) nTest += o.game == g ? 1u : 0u;
  }
  train = {};
  test = {};
  for (size_t i = 0; i < size(); ++i) {
    const bool isTest = std::find(testGames.begin(), testGames.end(), origins[i].game) != testGames.end();
    (isTest ? test : train).add(patch(i), labels[i], origins[i]);
  }
}

core::Status savePatchSet(const std::string& path, const PatchSet& set) {
  std::string s;
  s.reserve(kPatchHeader + set.size() * kPatchRecord + 4);
  s.append(kPatchMagic, 4);
  put<uint32_t>(s, 1);
  put<uint32_t>(s, kCnnPatch);
  put<uint32_t>(s, kCnnClasses);
  put<uint32_t>(s, static_cast<uint32_t>(set.size()));
  for (size_t i = 0; i < set.size(); ++i) {
    const PatchOrigin& o = set.origins[i];
    put<uint32_t>(s, set.labels[i]);
    put<uint32_t>(s, o.game);
    put<uint32_t>(s, o.frame);
    put<uint32_t>(s, o.x);
    put<uint32_t>(s, o.y);
    s.append(reinterpret_cast<const char*>(set.patch(i)), kCnnPatchPixels * 4);
  }
  put<uint32_t>(s, fnv1a32(s));
  return core::writeFileAtomic(path, s, "patch file");
}

core::Result<PatchSet> loadPatchSet(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::makeError(core::ErrorCode::BadInput, path + ": cannot open patch file");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  auto bad = [&](const std::string& why) {
    return core::makeError(core::ErrorCode::BadInput, path + ": not a usable patch file: " + why);
  };
  if (s.size() < kPatchHeader + 4) return bad("truncated (" + std::to_string(s.size()) + " bytes)");
  if (std::memcmp(s.data(), kPatchMagic, 4) != 0) return bad("bad magic (expected SPAT)");
  size_t at = 4;
  const auto version = get<uint32_t>(s, at);
  const auto side = get<uint32_t>(s, at);
  const auto classes = get<uint32_t>(s, at);
  const auto count = get<uint32_t>(s, at);
  if (version != 1) return bad("unsupported version " + std::to_string(version));
  if (side != kCnnPatch || classes != kCnnClasses)
    return bad("shape mismatch: patch " + std::to_string(side) + ", classes " + std::to_string(classes) +
               "; expected 30, 4");
  const size_t want = kPatchHeader + static_cast<size_t>(count) * kPatchRecord + 4;
  if (s.size() != want)
    return bad(std::to_string(s.size()) + " bytes, expected " + std::to_string(want) + " for " +
               std::to_string(count) + " patches");
  size_t sumAt = want - 4;
  if (get<uint32_t>(s, sumAt) != fnv1a32(std::string_view(s).substr(0, want - 4)))
    return bad("checksum mismatch (corrupt file)");
  PatchSet set;
  set.pixels.resize(static_cast<size_t>(count) * kCnnPatchPixels);
  for (uint32_t i = 0; i < count; ++i) {
    const uint32_t label = get<uint32_t>(s, at);
    if (label >= kCnnClasses) return bad("label " + std::to_string(label) + " out of range");
    PatchOrigin o;
    o.game = get<uint32_t>(s, at);
    o.frame = get<uint32_t>(s, at);
    o.x = get<uint32_t>(s, at);
    o.y = get<uint32_t>(s, at);
    std::memcpy(set.pixels.data() + static_cast<size_t>(i) * kCnnPatchPixels, s.data() + at, kCnnPatchPixels * 4);
    at += kCnnPatchPixels * 4;
    set.labels.push_back(label);
    set.origins.push_back(o);
  }
  return set;
}

core::Result<CnnWeights> trainCnn(const PatchSet& train, const CnnWeights& init, const CnnTrainOptions& opt,
                                  const std::function<bool(const EpochReport&)>& onEpoch) {
  if (opt.batch < 1 || opt.epochs < 0 || opt.threads < 1 || !(opt.alpha > 0.0f) || opt.alphaEnd < 0.0f)
    return core::makeError(core::ErrorCode::BadInput, "train-cnn: epochs >= 0, batch >= 1, alpha > 0, alpha-end >= 0 required");
  const size_t m = train.size();
  const size_t batch = static_cast<size_t>(opt.batch);
  if (m < batch)
    return core::makeError(core::ErrorCode::BadInput, "train-cnn: " + std::to_string(m) +
                                                          " training patches, fewer than one batch of " +
                                                          std::to_string(batch));
  // Input standardisation, folded into conv1: k' = k / s, b' = b - (m / s) sum k.
  double mean = 0.0, stddev = 1.0;
  PatchSet normalized;
  const PatchSet* data = &train;
  if (opt.normalize) {
    double s1 = 0.0, s2 = 0.0;
    for (float v : train.pixels) s1 += v, s2 += static_cast<double>(v) * v;
    const double n = static_cast<double>(train.pixels.size());
    mean = s1 / n;
    stddev = std::sqrt(std::max(s2 / n - mean * mean, 1e-12));
    normalized = train;
    for (float& v : normalized.pixels) v = static_cast<float>((v - mean) / stddev);
    data = &normalized;
  }
  auto fold = [&](const CnnWeights& in, bool toRaw) {
    CnnWeights out = in;
    const CnnLayout& L = in.layout;
    for (int m2 = 0; m2 < L.maps1; ++m2) {
      double sumK = 0.0;
      for (int i = 0; i < kCnnK1 * kCnnK1; ++i) sumK += in.params[static_cast<size_t>(L.w1() + m2 * kCnnK1 * kCnnK1 + i)];
      float& b = out.params[static_cast<size_t>(L.b1() + m2)];
      for (int i = 0; i < kCnnK1 * kCnnK1; ++i) {
        float& k = out.params[static_cast<size_t>(L.w1() + m2 * kCnnK1 * kCnnK1 + i)];
        k = static_cast<float>(toRaw ? k / stddev : k * stddev);
      }
      // toRaw: b - (mean/std) sum k_norm; from raw: b + mean sum k_raw.
      b = static_cast<float>(toRaw ? b - mean / stddev * sumK : b + mean * sumK);
    }
    return out;
  };
  CnnWeights w = opt.normalize ? fold(init, false) : init;
  const size_t nParams = w.params.size();
  std::vector<float> velocity(nParams, 0.0f);  // SGD momentum, or Adam's first moment
  std::vector<float> second(nParams, 0.0f);    // Adam's second moment
  constexpr double kBeta1 = 0.9, kBeta2 = 0.999;
  uint64_t step = 0;
  core::Rng rng = core::Rng(opt.seed).fork(0x7261696eull);  // "rain": the permutation stream
  const size_t nThreads = static_cast<size_t>(opt.threads);
  std::vector<std::vector<float>> grads(nThreads, std::vector<float>(nParams));
  std::vector<float> losses(nThreads);
  std::vector<size_t> perm(m);
  double rL = -1.0;
  for (int epoch = 1; epoch <= opt.epochs; ++epoch) {
    const auto t0 = std::chrono::steady_clock::now();
    std::iota(perm.begin(), perm.end(), size_t{0});
    for (size_t i = m; i > 1; --i)
      std::swap(perm[i - 1], perm[static_cast<size_t>(rng.uniformInt(0, static_cast<int64_t>(i - 1)))]);
    double lossSum = 0.0;
    const size_t batches = m / batch;
    // Geometric decay alpha -> alphaEnd: epoch 1 runs at alpha, the last at alphaEnd.
    const double progress = opt.epochs > 1 ? static_cast<double>(epoch - 1) / (opt.epochs - 1) : 0.0;
    const float alpha = opt.alphaEnd > 0.0f
                            ? static_cast<float>(opt.alpha * std::pow(static_cast<double>(opt.alphaEnd) / opt.alpha, progress))
                            : opt.alpha;
    for (size_t b = 0; b < batches; ++b) {
      auto work = [&](size_t t) {
        std::fill(grads[t].begin(), grads[t].end(), 0.0f);
        auto A = std::make_unique<Activations>();
        float l = 0.0f;
        const size_t lo = b * batch + t * batch / nThreads, hi = b * batch + (t + 1) * batch / nThreads;
        for (size_t k = lo; k < hi; ++k) l += backward(w, data->patch(perm[k]), data->labels[perm[k]], opt.loss, *A, grads[t]);
        losses[t] = l;
      };
      if (nThreads == 1) {
        work(0);
      } else {
        std::vector<std::thread> pool;
        for (size_t t = 1; t < nThreads; ++t) pool.emplace_back(work, t);
        work(0);
        for (auto& th : pool) th.join();
      }
      float L = 0.0f;
      for (size_t t = 0; t < nThreads; ++t) L += losses[t];
      L /= static_cast<float>(batch);
      const float scale = alpha / static_cast<float>(batch);
      ++step;
      const double c1 = 1.0 - std::pow(kBeta1, static_cast<double>(step)), c2 = 1.0 - std::pow(kBeta2, static_cast<double>(step));
      for (size_t i = 0; i < nParams; ++i) {
        float gsum = 0.0f;
        for (size_t t = 0; t < nThreads; ++t) gsum += grads[t][i];
        if (opt.adam) {
          const float g = gsum / static_cast<float>(batch);
          velocity[i] = static_cast<float>(kBeta1 * velocity[i] + (1.0 - kBeta1) * g);
          second[i] = static_cast<float>(kBeta2 * second[i] + (1.0 - kBeta2) * g * g);
          w.params[i] -= static_cast<float>(alpha * (velocity[i] / c1) / (std::sqrt(second[i] / c2) + 1e-8));
        } else {
          velocity[i] = opt.momentum * velocity[i] - scale * gsum;
          w.params[i] += velocity[i];
        }
      }
      lossSum += L;
      rL = rL < 0.0 ? L : 0.99 * rL + 0.01 * L;
    }
    w.epochs = init.epochs + static_cast<uint32_t>(epoch);
    EpochReport rep;
    rep.epoch = epoch;
    rep.loss = lossSum / static_cast<double>(batches);
    rep.smoothedLoss = rL;
    const CnnWeights raw = opt.normalize ? fold(w, true) : w;
    rep.weights = &raw;
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (float p : w.params)
      if (!std::isfinite(p)) return core::makeError(core::ErrorCode::Runtime, "train-cnn: parameters diverged (non-finite)");
    if (onEpoch && !onEpoch(rep)) break;
  }
  CnnWeights result = opt.normalize ? fold(w, true) : w;
  result.epochs = w.epochs;
  return result;
}

double cnnLoss(const CnnWeights& w, const PatchSet& set, CnnLoss loss) {
  if (set.size() == 0) return 0.0;
  double L = 0.0;
  auto A = std::make_unique<Activations>();
  float od[kCnnClasses];
  for (size_t i = 0; i < set.size(); ++i) {
    forward(w, set.patch(i), *A);
    L += outputDelta(*A, set.labels[i], loss, od);
  }
  return L / static_cast<double>(set.size());
}

CnnEvaluation evaluateCnn(const CnnWeights& w, const PatchSet& set) {
  CnnEvaluation ev;
  for (size_t i = 0; i < set.size(); ++i) {
    const auto o = ref::cnnForward(w, set.patch(i));
    const uint32_t p = ref::argmaxClass(o.data());
    ++ev.confusion[set.labels[i]][p];
    ev.correct += p == set.labels[i] ? 1u : 0u;
    ++ev.total;
  }
  return ev;
}

std::string CnnEvaluation::table() const {
  std::ostringstream o;
  o << "true \\ predicted   runner non-lethal   lethal    other\n";
  for (uint32_t t = 0; t < kCnnClasses; ++t) {
    char line[128];
    std::snprintf(line, sizeof line, "%-16s %8u %10u %8u %8u\n", cnnClassName(t), confusion[t][0], confusion[t][1],
                  confusion[t][2], confusion[t][3]);
    o << line;
  }
  return o.str();
}

}  // namespace saccade::vision
