// Implementation of the CNN weights file (CnnWeights.h).
#include "vision/CnnWeights.h"
#include "core/Bytes.h"
#include "core/FileIO.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace saccade::vision {

namespace {
constexpr char kMagic[4] = {'S', 'C', 'N', 'N'};
constexpr uint32_t kVersion = 1;
constexpr std::array<uint32_t, 8> kShape = {kCnnPatch, kCnnMaps1, kCnnK1, kCnnMaps2, kCnnK2, 2, kCnnClasses,
                                            CnnLayout::kCount};
constexpr size_t kHeaderBytes = 4 + 4 + 8 * 4 + 4 + 4;
constexpr size_t kFileBytes = kHeaderBytes + CnnLayout::kCount * 4 + 4;

using core::fnv1a32;
template <class T> void put(std::string& s, T v) { core::putBytes(s, v); }
template <class T> T get(std::string_view s, size_t& at) { return core::getBytes<T>(s, at); }
}  // namespace

const char* cnnClassName(uint32_t cls) {
  static const char* kNames[] = {"runner", "non-lethal", "lethal", "other"};
  return cls < 4 ? kNames[cls] : "?";
}


CnnWeights CnnWeights::randomInit(core::Rng& rng) {
  CnnWeights w;
  auto fill = [&](int offset, int count, double fanIn, double fanOut) {
    const double r = std::sqrt(6.0 / (fanIn + fanOut));
    for (int i = 0; i < count; ++i) w.params[static_cast<size_t>(offset + i)] = static_cast<float>(rng.uniform(-r, r));
  };
  fill(CnnLayout::kW1, CnnLayout::kB1 - CnnLayout::kW1, 1.0 * kCnnK1 * kCnnK1, 1.0 * kCnnMaps1 * kCnnK1 * kCnnK1);
  fill(CnnLayout::kW2, CnnLayout::kB2 - CnnLayout::kW2, 1.0 * kCnnMaps1 * kCnnK2 * kCnnK2,
       1.0 * kCnnMaps2 * kCnnK2 * kCnnK2);
  fill(CnnLayout::kWf, CnnLayout::kBf - CnnLayout::kWf, kCnnClasses, kCnnFeatures);
  return w;
}

std::string serializeCnnWeights(const CnnWeights& w) {
  std::string s;
  s.reserve(kFileBytes);
  s.append(kMagic, 4);
  put<uint32_t>(s, kVersion);
  for (uint32_t v : kShape) put<uint32_t>(s, v);
  put<float>(s, w.testAccuracy);
  put<uint32_t>(s, w.epochs);
  for (float p : w.params) put<float>(s, p);
  put<uint32_t>(s, fnv1a32(s));
  return s;
}

core::Result<CnnWeights> parseCnnWeights(std::string_view s, const std::string& name) {
  auto bad = [&](const std::string& why) {
    return core::makeError(core::ErrorCode::BadInput, name + ": not a usable CNN weights file: " + why);
  };
  if (s.size() < 8) return bad("truncated (" + std::to_string(s.size()) + " bytes)");
  if (std::memcmp(s.data(), kMagic, 4) != 0) return bad("bad magic (expected SCNN)");
  size_t at = 4;
  const auto version = get<uint32_t>(s, at);
  if (version != kVersion) return bad("unsupported version " + std::to_string(version) + " (expected 1)");
  if (s.size() < kHeaderBytes) return bad("truncated header");
  std::array<uint32_t, 8> shape{};
  for (auto& v : shape) v = get<uint32_t>(s, at);
  if (shape != kShape) {
    std::ostringstream o;
    o << "shape mismatch: file has patch " << shape[0] << ", conv1 " << shape[1] << "x" << shape[2] << "x"
      << shape[2] << ", conv2 " << shape[3] << "x" << shape[4] << "x" << shape[4] << ", pool " << shape[5]
      << ", classes " << shape[6] << ", params " << shape[7] << "; expected 30, 5x5x5, 4x4x4, 2, 4, 858";
    return bad(o.str());
  }
  if (s.size() != kFileBytes)
    return bad((s.size() < kFileBytes ? "truncated: " : "trailing data: ") + std::to_string(s.size()) +
               " bytes, expected " + std::to_string(kFileBytes));
  CnnWeights w;
  w.testAccuracy = get<float>(s, at);
  w.epochs = get<uint32_t>(s, at);
  for (auto& p : w.params) p = get<float>(s, at);
  const auto stored = get<uint32_t>(s, at);
  if (stored != fnv1a32(s.substr(0, kFileBytes - 4))) return bad("checksum mismatch (corrupt file)");
  for (float p : w.params)
    if (!std::isfinite(p)) return bad("non-finite parameter");
  return w;
}

core::Status saveCnnWeights(const std::string& path, const CnnWeights& w) {
  return core::writeFileAtomic(path, serializeCnnWeights(w), "CNN weights file");
}

core::Result<CnnWeights> loadCnnWeights(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::makeError(core::ErrorCode::BadInput, path + ": cannot open CNN weights file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseCnnWeights(ss.str(), path);
}

}  // namespace saccade::vision
