// RLE32 lossless pixel coding (PixelCodec.h).
#include "record/PixelCodec.h"

#include <cstring>

namespace saccade::record {
namespace {

void putVarint(std::vector<uint8_t>& out, uint64_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<uint8_t>(v | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<uint8_t>(v));
}

void putBytes(std::vector<uint8_t>& out, const uint8_t* p, size_t n) {
  const size_t at = out.size();
  out.resize(at + n);
  std::memcpy(out.data() + at, p, n);
}

}  // namespace

void encodeRle32(std::span<const uint8_t> pixels, std::vector<uint8_t>& out) {
  const size_t n = pixels.size() / 4;
  const uint8_t* base = pixels.data();
  auto px = [&](size_t i) {
    uint32_t v;
    std::memcpy(&v, base + 4 * i, 4);
    return v;
  };
  out.reserve(out.size() + pixels.size() / 8 + 64);
  size_t literalStart = 0, i = 0;
  auto flushLiteral = [&](size_t end) {
    if (end > literalStart) {
      putVarint(out, static_cast<uint64_t>(end - literalStart - 1) << 1);
      putBytes(out, base + 4 * literalStart, 4 * (end - literalStart));
    }
  };
  while (i < n) {
    const uint32_t v = px(i);
    size_t j = i + 1;
    while (j < n && px(j) == v) ++j;
    if (j - i >= 3) {  // a run of 3+ pixels is cheaper as a run token
      flushLiteral(i);
      putVarint(out, (static_cast<uint64_t>(j - i - 1) << 1) | 1u);
      putBytes(out, base + 4 * i, 4);
      literalStart = j;
    }
    i = j;
  }
  flushLiteral(n);
}

bool decodeRle32(std::span<const uint8_t> data, std::span<uint8_t> out) {
  const size_t total = out.size() / 4;
  size_t pos = 0, done = 0;
  while (done < total) {
    uint64_t v = 0;
    for (int shift = 0;; shift += 7) {
      if (pos >= data.size() || shift > 63) return false;
      const uint8_t b = data[pos++];
      v |= static_cast<uint64_t>(b & 0x7F) << shift;
      if (!(b & 0x80)) break;
    }
    const uint64_t count = (v >> 1) + 1;
    if (count > total - done) return false;
    const size_t n = static_cast<size_t>(count);
    uint8_t* dst = out.data() + 4 * done;
    if (v & 1u) {
      if (data.size() - pos < 4) return false;
      uint32_t p;
      std::memcpy(&p, data.data() + pos, 4);
      pos += 4;
      for (size_t k = 0; k < n; ++k) std::memcpy(dst + 4 * k, &p, 4);
    } else {
      if ((data.size() - pos) / 4 < n) return false;
      std::memcpy(dst, data.data() + pos, 4 * n);
      pos += 4 * n;
    }
    done += n;
  }
  return pos == data.size();
}

}  // namespace saccade::record
