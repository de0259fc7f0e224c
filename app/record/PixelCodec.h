// Lossless RLE32 pixel coding for recorded frames (RecordingWriter -> FRAME chunk -> RecordingReader).
// The games' frames are nearly flat colour, so runs of identical RGBA pixels dominate. Tokens:
// varint v, n = (v >> 1) + 1 pixels; v & 1: a run (one pixel follows), else n literal pixels follow.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace saccade::record {

// Appends the coding of `pixels` (RGBA8, a multiple of 4 bytes) to `out`.
void encodeRle32(std::span<const uint8_t> pixels, std::vector<uint8_t>& out);
// Decodes exactly out.size()/4 pixels into `out`; false when the data is malformed.
bool decodeRle32(std::span<const uint8_t> data, std::span<uint8_t> out);

}  // namespace saccade::record
