// The .srec recording format (Recorder -> file -> RecordingReader -> RecordingSource). Crash-safe by
// construction: the file is a magic followed by self-delimiting chunks, each
//   [type u32][length u32][payload: length bytes][crc32 u32 of type+length+payload]
// written with one write() call, so a kill -9 leaves at most one partial chunk at the end.
// All integers are little-endian. Payloads (offsets in bytes):
//   HEADER  version u32, seed u64, width u32, height u32, game (u32 n + n bytes), params TOML (u32 n + n)
//   FRAME   index i64, tCaptureNs i64, width u32, height u32, codec u32 (1 = RLE32), pixel data
//   KEY     tNs i64, key u8 (core::Key), down u8
//   PERCEPT tNs i64, frameIndex i64, text (the rest: a small JSON summary)
//   END     frames u64, keys u64, percepts u64, droppedFrames u64
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace saccade::record {

inline constexpr char kMagic[8] = {'S', 'A', 'C', 'C', 'R', 'E', 'C', '1'};
inline constexpr uint32_t kVersion = 1;
inline constexpr uint32_t kChunkOverhead = 12;               // type + length + crc
inline constexpr uint32_t kMaxChunkPayload = 256u << 20;     // larger lengths are damage, not data

enum class ChunkType : uint32_t { Header = 1, Frame = 2, Key = 3, Percept = 4, End = 5 };
enum class PixelCodec : uint32_t { Rle32 = 1 };

struct RecordingHeader {
  std::string game;        // "rooftop", "unicorn", or "" for an unknown game (saccade record)
  uint64_t seed = 0;       // the run seed (0 when nothing random ran)
  int width = 0;           // frame size when recording started (frames carry their own size)
  int height = 0;
  std::string paramsToml;  // ParamRegistry::toToml() of the run, or ""
};

// CRC-32 (IEEE 802.3, as zlib's crc32), continued from `crc` (0 to start).
uint32_t crc32(std::span<const uint8_t> bytes, uint32_t crc = 0);

}  // namespace saccade::record
