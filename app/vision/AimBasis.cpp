// Implementation of the AIM basis file format (AimBasis.h).
#include "vision/AimBasis.h"
#include "core/Assets.h"
#include "core/Bytes.h"
#include "core/FileIO.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/Rng.h"
#include "vision/AimParams.h"

namespace saccade::vision {

namespace {

constexpr char kMagic[8] = {'S', 'A', 'C', 'A', 'I', 'M', 'B', '\0'};
constexpr size_t kHeaderBytes = 32;


uint32_t readU32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 | static_cast<uint32_t>(p[2]) << 16 |
         static_cast<uint32_t>(p[3]) << 24;
}
void writeU32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
float bitsToFloat(uint32_t b) {
  float f;
  std::memcpy(&f, &b, 4);
  return f;
}
uint32_t floatToBits(float f) {
  uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}

core::Error bad(const std::string& name, const std::string& what) {
  return core::makeError(core::ErrorCode::BadInput, name + ": " + what);
}

}  // namespace

core::Status AimBasis::validate() const {
  if (channels != 3) return core::makeError(core::ErrorCode::BadInput, "AIM basis: channels must be 3");
  if (patch < 1 || patch > kAimMaxPatch || patch % 2 == 0)
    return core::makeError(core::ErrorCode::BadInput,
                           "AIM basis: patch side " + std::to_string(patch) + " is not odd in 1.." + std::to_string(kAimMaxPatch));
  if (features < 1 || features > kAimMaxFeatures)
    return core::makeError(core::ErrorCode::BadInput,
                           "AIM basis: " + std::to_string(features) + " features, expected 1.." + std::to_string(kAimMaxFeatures));
  if (rows.size() != static_cast<size_t>(features) * static_cast<size_t>(dims()))
    return core::makeError(core::ErrorCode::BadInput, "AIM basis: row data does not match K x 3p^2");
  for (float v : rows)
    if (!std::isfinite(v)) return core::makeError(core::ErrorCode::BadInput, "AIM basis: non-finite weight");
  return {};
}

std::vector<uint8_t> serializeAimBasis(const AimBasis& b) {
  std::vector<uint8_t> out(kHeaderBytes + b.rows.size() * 4);
  std::memcpy(out.data(), kMagic, 8);
  writeU32(&out[8], kAimBasisVersion);
  writeU32(&out[12], static_cast<uint32_t>(b.features));
  writeU32(&out[16], static_cast<uint32_t>(b.patch));
  writeU32(&out[20], static_cast<uint32_t>(b.channels));
  writeU32(&out[24], floatToBits(b.learnedScale));
  for (size_t i = 0; i < b.rows.size(); ++i) writeU32(&out[kHeaderBytes + 4 * i], floatToBits(b.rows[i]));
  uint32_t h = core::fnv1a32(out.data(), 28);
  h = core::fnv1a32(out.data() + kHeaderBytes, out.size() - kHeaderBytes, h);
  writeU32(&out[28], h);
  return out;
}

core::Result<AimBasis> parseAimBasis(const std::vector<uint8_t>& bytes, const std::string& name) {
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kMagic, 8) != 0) return bad(name, "not an AIM basis file (bad magic)");
  if (bytes.size() < kHeaderBytes)
    return bad(name, "truncated AIM basis file (" + std::to_string(bytes.size()) + " bytes, header needs 32)");
  const uint32_t version = readU32(&bytes[8]);
  if (version != kAimBasisVersion)
    return bad(name, "AIM basis file version " + std::to_string(version) + ", expected " + std::to_string(kAimBasisVersion));
  AimBasis b;
  const uint32_t K = readU32(&bytes[12]), p = readU32(&bytes[16]), C = readU32(&bytes[20]);
  if (K < 1 || K > static_cast<uint32_t>(kAimMaxFeatures) || p < 1 || p > static_cast<uint32_t>(kAimMaxPatch) ||
      p % 2 == 0 || C != 3)
    return bad(name, "AIM basis shape K=" + std::to_string(K) + " p=" + std::to_string(p) + " channels=" +
                         std::to_string(C) + " is not supported (K 1..64, p odd 1..31, 3 channels)");
  b.features = static_cast<int>(K);
  b.patch = static_cast<int>(p);
  b.channels = static_cast<int>(C);
  b.learnedScale = bitsToFloat(readU32(&bytes[24]));
  const size_t count = static_cast<size_t>(K) * C * p * p;
  const size_t want = kHeaderBytes + 4 * count;
  if (bytes.size() < want)
    return bad(name, "truncated AIM basis file (" + std::to_string(bytes.size()) + " bytes, K=" + std::to_string(K) +
                         " p=" + std::to_string(p) + " needs " + std::to_string(want) + ")");
  if (bytes.size() > want)
    return bad(name, "AIM basis file has " + std::to_string(bytes.size() - want) + " trailing bytes");
  uint32_t h = core::fnv1a32(bytes.data(), 28);
  h = core::fnv1a32(bytes.data() + kHeaderBytes, bytes.size() - kHeaderBytes, h);
  if (h != readU32(&bytes[28])) return bad(name, "AIM basis file is corrupt (checksum mismatch)");
  b.rows.resize(count);
  for (size_t i = 0; i < count; ++i) b.rows[i] = bitsToFloat(readU32(&bytes[kHeaderBytes + 4 * i]));
  if (auto st = b.validate(); !st) return bad(name, st.error().message);
  return b;
}

core::Result<AimBasis> loadAimBasis(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return bad(path, "cannot open AIM basis file");
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return bad(path, "cannot read AIM basis file");
  return parseAimBasis(bytes, path);
}

core::Status saveAimBasis(const std::string& path, const AimBasis& b) {
  SACCADE_TRY(b.validate());
  const auto bytes = serializeAimBasis(b);
  return core::writeFileAtomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
                               "AIM basis file");
}

AimBasis randomAimBasis(int features, int patch, uint64_t seed) {
  AimBasis b;
  b.features = features;
  b.patch = patch;
  b.rows.resize(static_cast<size_t>(features) * static_cast<size_t>(b.dims()));
  core::Rng rng(seed);
  const double sd = 1.0 / std::sqrt(static_cast<double>(b.dims()));
  for (int n = 0; n < features; ++n)
    for (int i = 0; i < b.dims(); ++i)
      b.rows[static_cast<size_t>(n) * static_cast<size_t>(b.dims()) + static_cast<size_t>(i)] =
          n == 0 ? static_cast<float>(1.0 / b.dims()) : static_cast<float>(rng.normal(0.0, sd));
  return b;
}

std::string defaultAimBasisPath() { return core::assetPath("rooftop/aim_basis.bin"); }

}  // namespace saccade::vision
