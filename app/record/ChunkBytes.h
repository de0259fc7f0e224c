// Little-endian byte packing for .srec chunks (RecordingWriter builds them, RecordingReader parses
// them). Internal to app/record.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "record/RecordingFormat.h"

namespace saccade::record {

static_assert(std::endian::native == std::endian::little, "the .srec code assumes a little-endian host");

inline void putU32(std::vector<uint8_t>& out, uint32_t v) {
  const size_t at = out.size();
  out.resize(at + 4);
  std::memcpy(out.data() + at, &v, 4);
}
inline void putU64(std::vector<uint8_t>& out, uint64_t v) {
  const size_t at = out.size();
  out.resize(at + 8);
  std::memcpy(out.data() + at, &v, 8);
}
inline void putString(std::vector<uint8_t>& out, const std::string& s) {
  putU32(out, static_cast<uint32_t>(s.size()));
  out.insert(out.end(), s.begin(), s.end());
}
// Starts a chunk in `out` (cleared): type and a length placeholder.
inline void beginChunk(std::vector<uint8_t>& out, ChunkType type) {
  out.clear();
  putU32(out, static_cast<uint32_t>(type));
  putU32(out, 0);
}
// Fills in the length and appends the CRC of type+length+payload.
inline void endChunk(std::vector<uint8_t>& out) {
  const auto length = static_cast<uint32_t>(out.size() - 8);
  std::memcpy(out.data() + 4, &length, 4);
  putU32(out, crc32(out));
}

// Bounds-checked reads from a payload; `ok` turns false on overrun.
struct ByteReader {
  const uint8_t* p;
  size_t n;
  size_t pos = 0;
  bool ok = true;
  template <class T> T get() {
    T v{};
    if (n - pos < sizeof(T)) { ok = false; return v; }
    std::memcpy(&v, p + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  std::string string() {
    const uint32_t len = get<uint32_t>();
    if (!ok || n - pos < len) { ok = false; return {}; }
    std::string s(reinterpret_cast<const char*>(p + pos), len);
    pos += len;
    return s;
  }
};

}  // namespace saccade::record
