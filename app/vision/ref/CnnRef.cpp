// Implementation of the CNN CPU reference (CnnRef.h).
#include "vision/ref/CnnRef.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

namespace saccade::vision::ref {

namespace {
inline float sigm(float x) { return 1.0f / (1.0f + std::exp(-x)); }
// Sigmoid over a row, vectorisable: exp(-z) by Cephes-style range reduction (2^n * e^r, |r| <= ln2/2)
// and a degree-6 polynomial, ~2 ulp; the per-patch oracle above keeps std::exp. Differences
// against it stay near 1e-7 (test: dense vs per-patch < 1e-5).
void sigmoidRow(const float* z, float bias, float* out, int n) {
  for (int i = 0; i < n; ++i) {
    float x = -(z[i] + bias);
    x = x < -87.0f ? -87.0f : (x > 87.0f ? 87.0f : x);
    const float t = x * 1.44269504088896341f + 0.5f;
    int k = static_cast<int>(t);
    k -= (static_cast<float>(k) > t) ? 1 : 0;  // floor
    const float fk = static_cast<float>(k);
    float r = x - fk * 0.693359375f;
    r -= fk * -2.12194440e-4f;
    float p = 1.9875691500e-4f;
    p = p * r + 1.3981999507e-3f;
    p = p * r + 8.3334519073e-3f;
    p = p * r + 4.1665795894e-2f;
    p = p * r + 1.6666665459e-1f;
    p = p * r + 5.0000001201e-1f;
    const float e = p * r * r + r + 1.0f;
    uint32_t bits = static_cast<uint32_t>(k + 127) << 23;
    float scale;
    std::memcpy(&scale, &bits, 4);
    out[i] = 1.0f / (1.0f + e * scale);
  }
}
inline int clampi(int v, int lo, int hi) { return v < lo ? lo : (v > hi ? hi : v); }
constexpr int kHalf = kCnnPatch / 2;  // 15: the patch spans [c-15, c+14]
}  // namespace

void extractPatch(const float* gray, int W, int H, CnnSample s, float* out) {
  const int cx = std::min(static_cast<int>(std::min<uint32_t>(s.x, 1u << 30)), W - 1);
  const int cy = std::min(static_cast<int>(std::min<uint32_t>(s.y, 1u << 30)), H - 1);
  for (int r = 0; r < kCnnPatch; ++r) {
    const float* row = gray + static_cast<size_t>(clampi(cy - kHalf + r, 0, H - 1)) * static_cast<size_t>(W);
    for (int c = 0; c < kCnnPatch; ++c) out[r * kCnnPatch + c] = row[clampi(cx - kHalf + c, 0, W - 1)];
  }
}

void extractPatch(const cv::Mat& gray, CnnSample s, float* out) {
  assert(gray.type() == CV_32FC1 && gray.isContinuous() && "gray must be a continuous CV_32FC1 image");
  extractPatch(gray.ptr<float>(0), gray.cols, gray.rows, s, out);
}

std::array<float, kCnnClasses> cnnForward(const CnnWeights& w, const float* x) {
  // conv1 + sigmoid, then 2x2 mean pool.
  float a1[kCnnMaps1][kCnnConv1][kCnnConv1];
  for (int m = 0; m < kCnnMaps1; ++m) {
    const float* k = w.w1() + m * kCnnK1 * kCnnK1;
    for (int y = 0; y < kCnnConv1; ++y)
      for (int xx = 0; xx < kCnnConv1; ++xx) {
        float z = 0.0f;
        for (int u = 0; u < kCnnK1; ++u)
          for (int v = 0; v < kCnnK1; ++v) z += x[(y + u) * kCnnPatch + xx + v] * k[u * kCnnK1 + v];
        a1[m][y][xx] = sigm(z + w.b1()[m]);
      }
  }
  float p1[kCnnMaps1][kCnnPool1][kCnnPool1];
  for (int m = 0; m < kCnnMaps1; ++m)
    for (int y = 0; y < kCnnPool1; ++y)
      for (int xx = 0; xx < kCnnPool1; ++xx)
        p1[m][y][xx] = 0.25f * (a1[m][2 * y][2 * xx] + a1[m][2 * y][2 * xx + 1] + a1[m][2 * y + 1][2 * xx] +
                                a1[m][2 * y + 1][2 * xx + 1]);
  // conv2 (every output map sums over all input maps) + sigmoid, then pool into the features.
  float fv[kCnnFeatures];
  for (int n = 0; n < kCnnMaps2; ++n) {
    float a2[kCnnConv2][kCnnConv2];
    for (int y = 0; y < kCnnConv2; ++y)
      for (int xx = 0; xx < kCnnConv2; ++xx) {
        float z = 0.0f;
        for (int m = 0; m < kCnnMaps1; ++m) {
          const float* k = w.w2() + (n * kCnnMaps1 + m) * kCnnK2 * kCnnK2;
          for (int u = 0; u < kCnnK2; ++u)
            for (int v = 0; v < kCnnK2; ++v) z += p1[m][y + u][xx + v] * k[u * kCnnK2 + v];
        }
        a2[y][xx] = sigm(z + w.b2()[n]);
      }
    for (int r = 0; r < kCnnPool2; ++r)
      for (int c = 0; c < kCnnPool2; ++c)
        fv[cnnFeatureIndex(n, r, c)] = 0.25f * (a2[2 * r][2 * c] + a2[2 * r][2 * c + 1] + a2[2 * r + 1][2 * c] +
                                                a2[2 * r + 1][2 * c + 1]);
  }
  std::array<float, kCnnClasses> o{};
  for (int j = 0; j < kCnnClasses; ++j) {
    float z = 0.0f;
    for (int f = 0; f < kCnnFeatures; ++f) z += w.wf()[j * kCnnFeatures + f] * fv[f];
    o[static_cast<size_t>(j)] = sigm(z + w.bf()[j]);
  }
  return o;
}

void cnnForwardBatch(const CnnWeights& w, std::span<const float> patches, std::span<float> scores) {
  const size_t n = patches.size() / kCnnPatchPixels;
  assert(scores.size() >= n * kCnnClasses && "scores too small");
  for (size_t i = 0; i < n; ++i) {
    const auto o = cnnForward(w, patches.data() + i * kCnnPatchPixels);
    std::copy(o.begin(), o.end(), scores.begin() + static_cast<std::ptrdiff_t>(i * kCnnClasses));
  }
}

uint32_t argmaxClass(const float* s) {
  uint32_t best = 0;
  for (uint32_t j = 1; j < kCnnClasses; ++j)
    if (s[j] > s[best]) best = j;
  return best;
}

CnnClassification classifyPoints(const CnnWeights& w, const cv::Mat& gray, std::span<const CnnSample> samples) {
  assert(gray.type() == CV_32FC1 && gray.isContinuous() && "gray must be a continuous CV_32FC1 image");
  CnnClassification out;
  const size_t N = samples.size();
  out.scores.assign(N * kCnnClasses, 0.0f);
  out.classes.assign(N, 0);
  if (N == 0) return out;
  const int W = gray.cols, H = gray.rows;
  const float* g = gray.ptr<float>(0);
  // Patch top-left corners in padded coordinates (the image padded by 15 px of replicated edge on
  // each side): the clamped centre itself.
  std::vector<int> px(N), py(N);
  int x0 = W, x1 = 0, y0 = H, y1 = 0;
  for (size_t i = 0; i < N; ++i) {
    px[i] = static_cast<int>(std::min<uint32_t>(samples[i].x, static_cast<uint32_t>(W - 1)));
    py[i] = static_cast<int>(std::min<uint32_t>(samples[i].y, static_cast<uint32_t>(H - 1)));
    x0 = std::min(x0, px[i]), x1 = std::max(x1, px[i]);
    y0 = std::min(y0, py[i]), y1 = std::max(y1, py[i]);
  }
  // Region of the padded image every patch lies in, origin (y0, x0) in padded coordinates.
  const int Rw = x1 - x0 + kCnnPatch, Rh = y1 - y0 + kCnnPatch;
  std::vector<float> region(static_cast<size_t>(Rw) * static_cast<size_t>(Rh));
  for (int y = 0; y < Rh; ++y) {
    const float* row = g + static_cast<size_t>(clampi(y0 + y - kHalf, 0, H - 1)) * static_cast<size_t>(W);
    for (int x = 0; x < Rw; ++x) region[static_cast<size_t>(y * Rw + x)] = row[clampi(x0 + x - kHalf, 0, W - 1)];
  }
  // Dense maps over the region; every map keeps the region's row stride Rw (unused columns at the
  // right are never read). conv1+sigmoid: Rh-4 rows; pool1 (2x2 box, stride 1): Rh-5 rows;
  // conv2 dilated by 2 + sigmoid: Rh-11 rows.
  const int Sh = Rh - kCnnK1 + 1, Sw = Rw - kCnnK1 + 1;
  const int Ph = Sh - 1, Pw = Sw - 1;
  const int Ch = Ph - 2 * (kCnnK2 - 1), Cw = Pw - 2 * (kCnnK2 - 1);
  const size_t plane = static_cast<size_t>(Rw) * static_cast<size_t>(Rh);
  std::vector<float> s1(plane), p1(plane * kCnnMaps1), t2(plane * kCnnMaps2);
  std::vector<float> acc(static_cast<size_t>(Rw));
  for (int m = 0; m < kCnnMaps1; ++m) {
    const float* k = w.w1() + m * kCnnK1 * kCnnK1;
    const float b = w.b1()[m];
    for (int y = 0; y < Sh; ++y) {
      std::fill(acc.begin(), acc.begin() + Sw, 0.0f);
      for (int u = 0; u < kCnnK1; ++u) {
        const float* src = region.data() + static_cast<size_t>((y + u) * Rw);
        for (int v = 0; v < kCnnK1; ++v) {
          const float kv = k[u * kCnnK1 + v];
          const float* sv = src + v;
          for (int x = 0; x < Sw; ++x) acc[static_cast<size_t>(x)] += sv[x] * kv;
        }
      }
      sigmoidRow(acc.data(), b, s1.data() + static_cast<size_t>(y * Rw), Sw);
    }
    float* pm = p1.data() + plane * static_cast<size_t>(m);
    for (int y = 0; y < Ph; ++y) {
      const float* a = s1.data() + static_cast<size_t>(y * Rw);
      const float* c = a + Rw;
      float* dst = pm + static_cast<size_t>(y * Rw);
      for (int x = 0; x < Pw; ++x) dst[x] = 0.25f * (a[x] + a[x + 1] + c[x] + c[x + 1]);
    }
  }
  for (int n = 0; n < kCnnMaps2; ++n) {
    const float b = w.b2()[n];
    float* tn = t2.data() + plane * static_cast<size_t>(n);
    for (int y = 0; y < Ch; ++y) {
      std::fill(acc.begin(), acc.begin() + Cw, 0.0f);
      for (int m = 0; m < kCnnMaps1; ++m) {
        const float* k = w.w2() + (n * kCnnMaps1 + m) * kCnnK2 * kCnnK2;
        const float* pm = p1.data() + plane * static_cast<size_t>(m);
        for (int u = 0; u < kCnnK2; ++u) {
          const float* src = pm + static_cast<size_t>((y + 2 * u) * Rw);
          for (int v = 0; v < kCnnK2; ++v) {
            const float kv = k[u * kCnnK2 + v];
            const float* sv = src + 2 * v;
            for (int x = 0; x < Cw; ++x) acc[static_cast<size_t>(x)] += sv[x] * kv;
          }
        }
      }
      sigmoidRow(acc.data(), b, tn + static_cast<size_t>(y * Rw), Cw);
    }
  }
  // Per sample: pool2 at stride 4 (taps 2 apart) into the features, then the FC layer.
  for (size_t i = 0; i < N; ++i) {
    const int ox = px[i] - x0, oy = py[i] - y0;
    float fv[kCnnFeatures];
    for (int n = 0; n < kCnnMaps2; ++n) {
      const float* tn = t2.data() + plane * static_cast<size_t>(n);
      for (int r = 0; r < kCnnPool2; ++r)
        for (int c = 0; c < kCnnPool2; ++c) {
          const float* a = tn + static_cast<size_t>((oy + 4 * r) * Rw + ox + 4 * c);
          fv[cnnFeatureIndex(n, r, c)] = 0.25f * (a[0] + a[2] + a[2 * Rw] + a[2 * Rw + 2]);
        }
    }
    float* o = out.scores.data() + i * kCnnClasses;
    for (int j = 0; j < kCnnClasses; ++j) {
      float z = 0.0f;
      for (int f = 0; f < kCnnFeatures; ++f) z += w.wf()[j * kCnnFeatures + f] * fv[f];
      o[j] = sigm(z + w.bf()[j]);
    }
    out.classes[i] = argmaxClass(o);
  }
  return out;
}

}  // namespace saccade::vision::ref
