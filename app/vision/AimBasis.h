// AimBasis: the learned ICA unmixing matrix AIM projects patches onto (K rows of p*p*3), and its
// file format (assets/<game>/aim_basis.bin). Written by `saccade learn-aim`, read by the AIM stage
// and its CPU reference. Row n, column dy + p*dx + p*p*c is the weight of patch pixel (row dy,
// column dx, channel c = R,G,B): the column-major order of AIM.m (algorithms.md 1.1, 1.3).
//
// File layout (little-endian), version 1:
//   offset 0  char[8]  magic "SACAIMB\0"
//          8  u32      version (1)
//         12  u32      K, features (1..64)
//         16  u32      p, patch side (odd, 1..31)
//         20  u32      channels (3)
//         24  f32      scale the basis was learned at (aim.scale; informational)
//         28  u32      FNV-1a 32 of bytes 0..27 and of the data
//         32  f32[K][channels*p*p]  rows
// The size must be exactly 32 + 4*K*channels*p*p.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/Result.h"

namespace saccade::vision {

struct AimBasis {
  int features = 0;           // K
  int patch = 0;              // p
  int channels = 3;
  float learnedScale = 1.0f;  // aim.scale of the frames the basis was learned from
  std::vector<float> rows;    // K * dims(), row-major

  int dims() const { return channels * patch * patch; }
  float at(int n, int c, int dy, int dx) const {
    return rows[static_cast<size_t>(n) * static_cast<size_t>(dims()) +
                static_cast<size_t>(dy + patch * dx + patch * patch * c)];
  }
  // Shape and value checks (finite weights, odd p, K and p within the kernels' limits).
  core::Status validate() const;
};

inline constexpr uint32_t kAimBasisVersion = 1;

core::Result<AimBasis> loadAimBasis(const std::string& path);
core::Status saveAimBasis(const std::string& path, const AimBasis& basis);
// Parses a whole file's bytes; `name` is used in error messages.
core::Result<AimBasis> parseAimBasis(const std::vector<uint8_t>& bytes, const std::string& name);
std::vector<uint8_t> serializeAimBasis(const AimBasis& basis);

// The basis shipped for the reference game (assets/rooftop/aim_basis.bin in the source tree).
std::string defaultAimBasisPath();

}  // namespace saccade::vision

namespace saccade::vision {
// A synthetic basis for tests and benchmarks of shapes without a learned file: row 0 a luminance
// low-pass (DC), the others N(0, 1/dims) weights from core::Rng(seed).
AimBasis randomAimBasis(int features, int patch, uint64_t seed);
}  // namespace saccade::vision
