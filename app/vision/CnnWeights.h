// CnnWeights: the parameters of the thesis recognition network (section 3.3.4) and their file
// format. Shapes: 30x30 gray patch -> conv M1 maps 5x5 + sigmoid -> mean-pool 2 -> conv M2 maps 4x4
// (each output map sees all M1 input maps) + sigmoid -> mean-pool 2 -> M2*25 -> FC 4 sigmoid
// outputs. The thesis net has M1 = 5, M2 = 4 (100 features); the map counts are CnnLayout's.
// Used by the GPU stage (CnnStage), the CPU reference (ref/CnnRef) and the trainer (CnnTrainer).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/Result.h"
#include "core/Rng.h"

namespace saccade::vision {

// [SECTION] Shapes (fixed by the thesis but the map counts; the file records them, the loader checks them)
inline constexpr int kCnnPatch = 30;       // input patch side, working px
inline constexpr int kCnnMaps1 = 5;        // conv1 output maps of the thesis net (CnnLayout::maps1)
inline constexpr int kCnnK1 = 5;           // conv1 kernel side
inline constexpr int kCnnConv1 = kCnnPatch - kCnnK1 + 1;  // 26
inline constexpr int kCnnPool1 = kCnnConv1 / 2;           // 13
inline constexpr int kCnnMaps2 = 4;        // conv2 output maps of the thesis net (CnnLayout::maps2)
inline constexpr int kCnnK2 = 4;           // conv2 kernel side
inline constexpr int kCnnConv2 = kCnnPool1 - kCnnK2 + 1;  // 10
inline constexpr int kCnnPool2 = kCnnConv2 / 2;           // 5
inline constexpr int kCnnClasses = 4;
inline constexpr int kCnnPatchPixels = kCnnPatch * kCnnPatch;  // 900

// Same indices as core::ObjectClass.
enum class CnnClass : uint32_t { Runner = 0, NonLethal = 1, Lethal = 2, Other = 3 };
// "runner", "non-lethal", "lethal", "other".
const char* cnnClassName(uint32_t cls);

// One sample point (patch centre) in working-image px, as the GPU reads it (uvec2, 8 bytes).
// Border rule: a centre outside the image is first clamped into it; the patch spans
// [x-15, x+14] x [y-15, y+14] and pixels beyond the image edge replicate the edge (clamp-to-edge).
struct CnnSample {
  uint32_t x = 0, y = 0;
};

// [SECTION] Flat parameter layout, the same in memory, in the file and on the GPU. The map counts
// are the only free shape parameters (the thesis net: 5 and 4 maps, 858 floats; a wider net is
// trained with `train-cnn --maps1 N --maps2 M`); offsets for the thesis net in brackets.
// Kernels are CORRELATION kernels (out(y,x) = sum in(y+u, x+v) * k(u,v)): the DeepLearnToolbox
// `convn` kernel rotated by 180 degrees, so the shader needs no flipping.
//   conv1 w [map M1][u 5][v 5]           w1() [0]     (125)
//   conv1 b [M1]                         b1() [125]
//   conv2 w [out M2][in M1][u 4][v 4]    w2() [130]   (320)
//   conv2 b [M2]                         b2() [450]
//   fc    W [class 4][feature M2*25]     wf() [454]   (400)
//   fc    b [4]                          bf() [854]
// Feature index (DeepLearnToolbox order): f = map * 25 + col * 5 + row (column-major in a map).
inline constexpr int kCnnMaxMaps = 16;  // the largest map count (per layer) the code accepts
struct CnnLayout {
  int maps1 = kCnnMaps1, maps2 = kCnnMaps2;
  constexpr int w1() const { return 0; }
  constexpr int b1() const { return w1() + maps1 * kCnnK1 * kCnnK1; }
  constexpr int w2() const { return b1() + maps1; }
  constexpr int b2() const { return w2() + maps2 * maps1 * kCnnK2 * kCnnK2; }
  constexpr int wf() const { return b2() + maps2; }
  constexpr int bf() const { return wf() + kCnnClasses * features(); }
  constexpr int count() const { return bf() + kCnnClasses; }  // 858 for the thesis net
  constexpr int features() const { return maps2 * kCnnPool2 * kCnnPool2; }  // 100
  constexpr bool valid() const { return maps1 >= 1 && maps1 <= kCnnMaxMaps && maps2 >= 1 && maps2 <= kCnnMaxMaps; }
  constexpr bool operator==(const CnnLayout&) const = default;
};
static_assert(CnnLayout{}.count() == 858 && CnnLayout{10, 8}.count() == 2352);
inline constexpr int cnnFeatureIndex(int map, int row, int col) {
  return map * kCnnPool2 * kCnnPool2 + col * kCnnPool2 + row;
}

struct CnnWeights {
  CnnLayout layout;            // map counts (default: the thesis net)
  std::vector<float> params;   // layout.count() floats, the flat layout above
  float testAccuracy = -1.0f;  // recorded by the trainer (fraction), -1 if unknown
  uint32_t epochs = 0;         // epochs trained

  explicit CnnWeights(CnnLayout l = {}) : layout(l), params(static_cast<size_t>(l.count()), 0.0f) {}

  float* w1() { return params.data() + layout.w1(); }
  const float* w1() const { return params.data() + layout.w1(); }
  const float* b1() const { return params.data() + layout.b1(); }
  const float* w2() const { return params.data() + layout.w2(); }
  const float* b2() const { return params.data() + layout.b2(); }
  const float* wf() const { return params.data() + layout.wf(); }
  const float* bf() const { return params.data() + layout.bf(); }

  // DeepLearnToolbox cnnsetup initialisation: weights uniform in +-sqrt(6/(fan_in+fan_out)),
  // biases 0 (thesis net: conv1 +-0.200, conv2 +-0.204, fc +-0.240).
  static CnnWeights randomInit(core::Rng& rng, CnnLayout layout = {});
};

// [SECTION] File format (little-endian), version 2 (written) or 1 (still read):
//   char magic[4] "SCNN", u32 version, u32 shape[8] = {30, M1, 5, M2, 4, 2, 4, count}
//   (patch, maps1, k1, maps2, k2, pool, classes, param count), f32 testAccuracy, u32 epochs,
//   f32 params[count], u32 checksum (FNV-1a 32 of every byte before it).
//   Version 1 is the thesis net only (M1 = 5, M2 = 4, count 858); version 2 takes map counts
//   1..kCnnMaxMaps, the rest of the shape fixed and count = CnnLayout{M1, M2}.count().
core::Status saveCnnWeights(const std::string& path, const CnnWeights& weights);
// Errors (ErrorCode::BadInput, one line naming the file): missing, truncated, bad magic, unknown
// version, shape mismatch (v1 not the thesis net, v2 an unsupported shape), checksum mismatch, non-finite parameters.
core::Result<CnnWeights> loadCnnWeights(const std::string& path);
core::Result<CnnWeights> parseCnnWeights(std::string_view bytes, const std::string& sourceName);
std::string serializeCnnWeights(const CnnWeights& weights);

}  // namespace saccade::vision
