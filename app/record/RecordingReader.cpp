// .srec reader (RecordingReader.h): one validating scan at open, pread + decode per frame.
#include "record/RecordingReader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "record/ChunkBytes.h"
#include "record/PixelCodec.h"

namespace saccade::record {
namespace {

bool preadAll(int fd, uint8_t* dst, size_t n, uint64_t offset) {
  size_t done = 0;
  while (done < n) {
    const ssize_t r = ::pread(fd, dst + done, n - done, static_cast<off_t>(offset + done));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    done += static_cast<size_t>(r);
  }
  return true;
}

constexpr size_t kFrameFixed = 8 + 8 + 4 + 4 + 4;  // index, t, width, height, codec

}  // namespace

RecordingReader::~RecordingReader() {
  if (m_fd >= 0) ::close(m_fd);
}

core::Result<std::unique_ptr<RecordingReader>> RecordingReader::open(const std::string& path) {
  std::unique_ptr<RecordingReader> r(new RecordingReader());
  r->m_path = path;
  r->m_fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (r->m_fd < 0)
    return core::makeError(core::ErrorCode::BadInput, path + ": cannot open recording (" + std::strerror(errno) + ")");
  SACCADE_TRY(r->scan());
  return r;
}

core::Status RecordingReader::scan() {
  struct stat st {};
  if (::fstat(m_fd, &st) != 0 || !S_ISREG(st.st_mode))
    return core::makeError(core::ErrorCode::BadInput, m_path + ": not a regular file");
  const auto size = static_cast<uint64_t>(st.st_size);
  char magic[sizeof kMagic];
  if (size < sizeof kMagic || !preadAll(m_fd, reinterpret_cast<uint8_t*>(magic), sizeof magic, 0) ||
      std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    return core::makeError(core::ErrorCode::BadInput, m_path + ": not a Saccade recording (no SACCREC1 magic)");

  uint64_t offset = sizeof kMagic;
  bool sawHeader = false, sawEnd = false;
  std::string problem;  // why the scan stopped early
  while (offset < size && !sawEnd) {
    uint32_t head[2];
    if (size - offset < kChunkOverhead || !preadAll(m_fd, reinterpret_cast<uint8_t*>(head), 8, offset)) {
      problem = "truncated";
      break;
    }
    const uint32_t type = head[0], length = head[1];
    if (length > kMaxChunkPayload || type < 1 || type > 5) {
      problem = "damaged";
      break;
    }
    if (size - offset < kChunkOverhead + uint64_t{length}) {
      problem = "truncated";
      break;
    }
    m_buffer.resize(8 + size_t{length} + 4);
    if (!preadAll(m_fd, m_buffer.data(), m_buffer.size(), offset)) {
      problem = "unreadable";
      break;
    }
    uint32_t crc;
    std::memcpy(&crc, m_buffer.data() + 8 + length, 4);
    if (crc32(std::span<const uint8_t>(m_buffer.data(), 8 + size_t{length})) != crc) {
      problem = "damaged";
      break;
    }
    ByteReader in{m_buffer.data() + 8, length};
    const auto chunkType = static_cast<ChunkType>(type);
    if (!sawHeader && chunkType != ChunkType::Header) {
      problem = "damaged";
      break;
    }
    switch (chunkType) {
      case ChunkType::Header: {
        if (sawHeader) { in.ok = false; break; }
        const uint32_t version = in.get<uint32_t>();
        m_header.seed = in.get<uint64_t>();
        m_header.width = static_cast<int>(in.get<uint32_t>());
        m_header.height = static_cast<int>(in.get<uint32_t>());
        m_header.game = in.string();
        m_header.paramsToml = in.string();
        if (in.ok && version != kVersion)
          return core::makeError(core::ErrorCode::BadInput, m_path + ": recording format version " +
                                                                std::to_string(version) + " is not supported (this build reads " +
                                                                std::to_string(kVersion) + ")");
        sawHeader = in.ok;
        break;
      }
      case ChunkType::Frame: {
        FrameInfo f;
        f.index = static_cast<int64_t>(in.get<uint64_t>());
        f.tCaptureNs = static_cast<int64_t>(in.get<uint64_t>());
        f.width = static_cast<int>(in.get<uint32_t>());
        f.height = static_cast<int>(in.get<uint32_t>());
        const uint32_t codec = in.get<uint32_t>();
        f.offset = offset;
        f.length = length;
        if (codec != static_cast<uint32_t>(PixelCodec::Rle32) || f.width <= 0 || f.height <= 0 ||
            f.width > 65535 || f.height > 65535)
          in.ok = false;
        if (in.ok) m_frames.push_back(f);
        break;
      }
      case ChunkType::Key: {
        core::KeyEvent k;
        k.tNs = static_cast<int64_t>(in.get<uint64_t>());
        const auto key = in.get<uint8_t>();
        k.down = in.get<uint8_t>() != 0;
        if (key >= core::kKeyCount) in.ok = false;
        k.key = static_cast<core::Key>(key);
        if (in.ok) m_keys.push_back(k);
        break;
      }
      case ChunkType::Percept: {
        PerceptRecord p;
        p.tNs = static_cast<int64_t>(in.get<uint64_t>());
        p.frameIndex = static_cast<int64_t>(in.get<uint64_t>());
        if (in.ok) p.text.assign(reinterpret_cast<const char*>(in.p + in.pos), in.n - in.pos);
        if (in.ok) m_percepts.push_back(std::move(p));
        break;
      }
      case ChunkType::End:
        sawEnd = true;
        break;
    }
    if (!in.ok) {  // CRC was right but the content is not: written by something else
      problem = "damaged";
      break;
    }
    offset += kChunkOverhead + length;
  }
  if (!sawHeader)
    return core::makeError(core::ErrorCode::BadInput, m_path + ": damaged header at byte " + std::to_string(offset) +
                                                          ": not a readable Saccade recording");
  const std::string intact = "read " + std::to_string(m_frames.size()) + " intact frames";
  if (!problem.empty())
    m_damage = m_path + ": " + problem + " at byte " + std::to_string(offset) + " (frame " +
               std::to_string(m_frames.size() + 1) + "): " + intact;
  else if (!sawEnd)
    m_damage = m_path + ": no END chunk (the recorder was stopped before closing): " + intact;
  return {};
}

core::Status RecordingReader::readFrame(size_t i, core::Frame& out) {
  if (i >= m_frames.size())
    return core::makeError(core::ErrorCode::BadInput, m_path + ": no frame " + std::to_string(i));
  const FrameInfo& f = m_frames[i];
  m_buffer.resize(8 + size_t{f.length} + 4);
  uint32_t crc = 0;
  bool ok = preadAll(m_fd, m_buffer.data(), m_buffer.size(), f.offset);
  if (ok) {
    std::memcpy(&crc, m_buffer.data() + 8 + f.length, 4);
    ok = crc32(std::span<const uint8_t>(m_buffer.data(), 8 + size_t{f.length})) == crc;
  }
  out.width = f.width;
  out.height = f.height;
  out.index = f.index;
  out.tCaptureNs = f.tCaptureNs;
  out.rgba.resize(size_t(f.width) * size_t(f.height) * 4u);
  if (ok)
    ok = decodeRle32(std::span<const uint8_t>(m_buffer.data() + 8 + kFrameFixed, f.length - kFrameFixed), out.rgba);
  if (!ok)
    return core::makeError(core::ErrorCode::BadInput, m_path + ": frame " + std::to_string(i) + " at byte " +
                                                          std::to_string(f.offset) + " is damaged");
  return {};
}

}  // namespace saccade::record
