// CnnWeights: the parameters of the thesis recognition network (section 3.3.4) and their file
// format. Shapes: 30x30 gray patch -> conv 5 maps 5x5 + sigmoid -> mean-pool 2 -> conv 4 maps 4x4
// (each output map sees all 5 input maps) + sigmoid -> mean-pool 2 -> 100 -> FC 4 sigmoid outputs.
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

// [SECTION] Shapes (fixed by the thesis; the file records them and the loader checks them)
inline constexpr int kCnnPatch = 30;       // input patch side, working px
inline constexpr int kCnnMaps1 = 5;        // conv1 output maps
inline constexpr int kCnnK1 = 5;           // conv1 kernel side
inline constexpr int kCnnConv1 = kCnnPatch - kCnnK1 + 1;  // 26
inline constexpr int kCnnPool1 = kCnnConv1 / 2;           // 13
inline constexpr int kCnnMaps2 = 4;        // conv2 output maps
inline constexpr int kCnnK2 = 4;           // conv2 kernel side
inline constexpr int kCnnConv2 = kCnnPool1 - kCnnK2 + 1;  // 10
inline constexpr int kCnnPool2 = kCnnConv2 / 2;           // 5
inline constexpr int kCnnFeatures = kCnnMaps2 * kCnnPool2 * kCnnPool2;  // 100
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

// [SECTION] Flat parameter layout (858 floats), the same in memory, in the file and on the GPU.
// Kernels are CORRELATION kernels (out(y,x) = sum in(y+u, x+v) * k(u,v)): the DeepLearnToolbox
// `convn` kernel rotated by 180 degrees, so the shader needs no flipping.
//   conv1 w [map 5][u 5][v 5]            offset 0     (125)
//   conv1 b [5]                          offset 125
//   conv2 w [out 4][in 5][u 4][v 4]      offset 130   (320)
//   conv2 b [4]                          offset 450
//   fc    W [class 4][feature 100]       offset 454   (400)
//   fc    b [4]                          offset 854
// Feature index (DeepLearnToolbox order): f = map * 25 + col * 5 + row (column-major in a map).
struct CnnLayout {
  static constexpr int kW1 = 0;
  static constexpr int kB1 = kW1 + kCnnMaps1 * kCnnK1 * kCnnK1;
  static constexpr int kW2 = kB1 + kCnnMaps1;
  static constexpr int kB2 = kW2 + kCnnMaps2 * kCnnMaps1 * kCnnK2 * kCnnK2;
  static constexpr int kWf = kB2 + kCnnMaps2;
  static constexpr int kBf = kWf + kCnnClasses * kCnnFeatures;
  static constexpr int kCount = kBf + kCnnClasses;  // 858
};
inline constexpr int cnnFeatureIndex(int map, int row, int col) {
  return map * kCnnPool2 * kCnnPool2 + col * kCnnPool2 + row;
}

struct CnnWeights {
  std::vector<float> params = std::vector<float>(CnnLayout::kCount, 0.0f);  // the flat layout above
  float testAccuracy = -1.0f;  // recorded by the trainer (fraction), -1 if unknown
  uint32_t epochs = 0;         // epochs trained

  float* w1() { return params.data() + CnnLayout::kW1; }
  const float* w1() const { return params.data() + CnnLayout::kW1; }
  const float* b1() const { return params.data() + CnnLayout::kB1; }
  const float* w2() const { return params.data() + CnnLayout::kW2; }
  const float* b2() const { return params.data() + CnnLayout::kB2; }
  const float* wf() const { return params.data() + CnnLayout::kWf; }
  const float* bf() const { return params.data() + CnnLayout::kBf; }

  // DeepLearnToolbox cnnsetup initialisation: weights uniform in +-sqrt(6/(fan_in+fan_out)),
  // biases 0 (conv1 +-0.200, conv2 +-0.204, fc +-0.240).
  static CnnWeights randomInit(core::Rng& rng);
};

// [SECTION] File format (little-endian), version 1:
//   char magic[4] "SCNN", u32 version, u32 shape[8] = {30, 5, 5, 4, 4, 2, 4, 858}
//   (patch, maps1, k1, maps2, k2, pool, classes, param count), f32 testAccuracy, u32 epochs,
//   f32 params[858], u32 checksum (FNV-1a 32 of every byte before it).
core::Status saveCnnWeights(const std::string& path, const CnnWeights& weights);
// Errors (ErrorCode::BadInput, one line naming the file): missing, truncated, bad magic, unknown
// version, shape mismatch, checksum mismatch, non-finite parameters.
core::Result<CnnWeights> loadCnnWeights(const std::string& path);
core::Result<CnnWeights> parseCnnWeights(std::string_view bytes, const std::string& sourceName);
std::string serializeCnnWeights(const CnnWeights& weights);

}  // namespace saccade::vision
