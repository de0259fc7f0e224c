// Implementation of the CNN weights file (CnnWeights.h).
#include "vision/CnnWeights.h"
#include "core/Bytes.h"
#include "core/FileIO.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace saccade::vision {

namespace {
constexpr char kMagic[4] = {'S', 'C', 'N', 'N'};
constexpr uint32_t kVersion = 2;  // 1: the thesis net only; 2: free map counts
constexpr std::array<uint32_t, 8> shapeOf(CnnLayout l) {
  return {kCnnPatch, static_cast<uint32_t>(l.maps1), kCnnK1, static_cast<uint32_t>(l.maps2), kCnnK2, 2, kCnnClasses,
          static_cast<uint32_t>(l.count())};
}
constexpr size_t kHeaderBytes = 4 + 4 + 8 * 4 + 4 + 4;
constexpr size_t fileBytes(CnnLayout l) { return kHeaderBytes + static_cast<size_t>(l.count()) * 4 + 4; }

using core::fnv1a32;
template <class T> void put(std::string& s, T v) { core::putBytes(s, v); }
template <class T> T get(std::string_view s, size_t& at) { return core::getBytes<T>(s, at); }
}  // namespace

const char* cnnClassName(uint32_t cls) {
  static const char* kNames[] = {"runner", "non-lethal", "lethal", "other"};
  return cls < 4 ? kNames[cls] : "?";
}


CnnWeights CnnWeights::randomInit(core::Rng& rng, CnnLayout l) {
  CnnWeights w(l);
  auto fill = [&](int offset, int count, double fanIn, double fanOut) {
    const double r = std::sqrt(6.0 / (fanIn + fanOut));
    for (int i = 0; i < count; ++i) w.params[static_cast<size_t>(offset + i)] = static_cast<float>(rng.uniform(-r, r));
  };
  fill(l.w1(), l.b1() - l.w1(), 1.0 * kCnnK1 * kCnnK1, 1.0 * l.maps1 * kCnnK1 * kCnnK1);
  fill(l.w2(), l.b2() - l.w2(), 1.0 * l.maps1 * kCnnK2 * kCnnK2, 1.0 * l.maps2 * kCnnK2 * kCnnK2);
  fill(l.wf(), l.bf() - l.wf(), kCnnClasses, l.features());
  return w;
}

std::string serializeCnnWeights(const CnnWeights& w) {
  std::string s;
  s.reserve(fileBytes(w.layout));
  s.append(kMagic, 4);
  put<uint32_t>(s, kVersion);
  for (uint32_t v : shapeOf(w.layout)) put<uint32_t>(s, v);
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
  if (version != 1 && version != kVersion)
    return bad("unsupported version " + std::to_string(version) + " (expected 1 or 2)");
  if (s.size() < kHeaderBytes) return bad("truncated header");
  std::array<uint32_t, 8> shape{};
  for (auto& v : shape) v = get<uint32_t>(s, at);
  // Map counts beyond the limit are clamped before building the layout (no overflow); the shape
  // comparison below still sees the file's values.
  const CnnLayout layout{static_cast<int>(std::min<uint32_t>(shape[1], kCnnMaxMaps + 1)),
                         static_cast<int>(std::min<uint32_t>(shape[3], kCnnMaxMaps + 1))};
  const bool shapeOk = version == 1 ? shape == shapeOf(CnnLayout{}) : layout.valid() && shape == shapeOf(layout);
  if (!shapeOk) {
    std::ostringstream o;
    o << "shape mismatch: file (version " << version << ") has patch " << shape[0] << ", conv1 " << shape[1] << "x"
      << shape[2] << "x" << shape[2] << ", conv2 " << shape[3] << "x" << shape[4] << "x" << shape[4] << ", pool "
      << shape[5] << ", classes " << shape[6] << ", params " << shape[7] << "; expected 30, "
      << (version == 1 ? "5x5x5, 4x4x4" : "Mx5x5 and Nx4x4 (M, N 1.." + std::to_string(kCnnMaxMaps) + ")")
      << ", 2, 4, " << (version == 1 ? "858" : "the parameter count of those maps");
    return bad(o.str());
  }
  const size_t expected = fileBytes(layout);
  if (s.size() != expected)
    return bad((s.size() < expected ? "truncated: " : "trailing data: ") + std::to_string(s.size()) +
               " bytes, expected " + std::to_string(expected));
  CnnWeights w(layout);
  w.testAccuracy = get<float>(s, at);
  w.epochs = get<uint32_t>(s, at);
  for (auto& p : w.params) p = get<float>(s, at);
  const auto stored = get<uint32_t>(s, at);
  if (stored != fnv1a32(s.substr(0, expected - 4))) return bad("checksum mismatch (corrupt file)");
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
