// Little helpers for the project's binary file formats (CNN weights, patch sets, AIM bases):
// the FNV-1a 32-bit checksum and native-endian put/get of plain values into byte strings.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace saccade::core {

inline constexpr uint32_t kFnv1a32Basis = 2166136261u;

// FNV-1a 32 of n bytes, continuing from h (kFnv1a32Basis to start).
inline uint32_t fnv1a32(const void* data, size_t n, uint32_t h = kFnv1a32Basis) {
  const auto* p = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 16777619u;
  }
  return h;
}
inline uint32_t fnv1a32(std::string_view bytes) { return fnv1a32(bytes.data(), bytes.size()); }

template <class T> void putBytes(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s.append(b, sizeof(T));
}
// Reads a T at `at` and advances it; the caller checks the size first.
template <class T> T getBytes(std::string_view s, size_t& at) {
  T v;
  std::memcpy(&v, s.data() + at, sizeof(T));
  at += sizeof(T);
  return v;
}

}  // namespace saccade::core
