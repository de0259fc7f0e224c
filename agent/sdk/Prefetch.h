// Prefetch (internal to the SDK's pixel scans): asks for the cache lines a scan reads next. In the
// live loop the vision pipeline runs between the capture and the agent's tick, so the frame is no
// longer in the cache when the tick reads it; rows far apart in memory (a column-wise scan, every
// other row) defeat the hardware prefetcher and each line then costs a full memory latency.
#pragma once

#include <cstddef>
#include <cstdint>

namespace saccade::agent::sdk {

inline constexpr size_t kCacheLine = 64;

// The lines holding bytes [p, p + bytes).
inline void prefetchSpan(const uint8_t* p, size_t bytes) {
  const uintptr_t first = reinterpret_cast<uintptr_t>(p) & ~(kCacheLine - 1), end = reinterpret_cast<uintptr_t>(p) + bytes;
  for (uintptr_t a = first; a < end; a += kCacheLine) __builtin_prefetch(reinterpret_cast<const void*>(a));
}

}  // namespace saccade::agent::sdk
