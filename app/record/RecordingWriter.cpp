// Background-thread writer of .srec recordings (RecordingWriter.h).
#include "record/RecordingWriter.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>
#include <variant>

#include "core/Clock.h"
#include "core/Log.h"
#include "record/ChunkBytes.h"
#include "record/PixelCodec.h"

namespace saccade::record {

struct FrameItem {
  std::vector<uint8_t> rgba;
  int64_t index, tNs;
  int width, height;
};
struct PerceptItem {
  int64_t tNs, frameIndex;
  std::string text;
};
using Item = std::variant<FrameItem, core::KeyEvent, PerceptItem>;

struct RecordingWriter::State {
  std::string path;
  WriterOptions options;
  int fd = -1;

  mutable std::mutex mutex;
  std::condition_variable wake;
  std::condition_variable slotFree;        // a frame left the queue (blockWhenFull producers wait on it)
  std::deque<Item> queue;
  std::vector<std::vector<uint8_t>> pool;  // free frame buffers
  int framesQueued = 0;
  bool closing = false;
  bool failedFlag = false;
  std::string failureText;
  WriterStats stats;
  std::thread thread;

  // Writer thread only.
  std::vector<uint8_t> chunk;
  int64_t lastSyncNs = 0;

  // Writes one complete chunk (already in `chunk`) with one write() call. On failure truncates the
  // file back to the last complete chunk and records the reason.
  bool writeChunk() {
    const int64_t t0 = core::monotonicNs();
    const int64_t start = stats.bytes;
    size_t want = chunk.size(), done = 0;
    int err = 0;
    if (options.maxFileBytes > 0 && start + static_cast<int64_t>(want) > options.maxFileBytes) {
      want = static_cast<size_t>(std::max<int64_t>(0, options.maxFileBytes - start));  // partial, then "full"
      err = ENOSPC;
    }
    while (done < want) {
      const ssize_t n = ::write(fd, chunk.data() + done, want - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        err = errno;
        break;
      }
      done += static_cast<size_t>(n);
    }
    if (err == 0 && done < chunk.size()) err = EIO;
    if (err != 0) {
      if (::ftruncate(fd, start) != 0 || ::lseek(fd, start, SEEK_SET) < 0) {}  // best effort: clean tail
      std::lock_guard lock(mutex);
      failedFlag = true;
      failureText = path + (err == ENOSPC ? ": disk full" : std::string(": write failed (") + std::strerror(err) + ")") +
                    " after " + std::to_string(stats.frames) + " frames (" + std::to_string(stats.bytes) +
                    " bytes kept, readable): recording stopped";
      stats.writeNs += core::monotonicNs() - t0;
      return false;
    }
    const int64_t now = core::monotonicNs();
    if (now - lastSyncNs >= options.syncIntervalNs) {
      ::fdatasync(fd);
      lastSyncNs = core::monotonicNs();
    }
    std::lock_guard lock(mutex);
    stats.bytes += static_cast<int64_t>(chunk.size());
    stats.writeNs += core::monotonicNs() - t0;
    return true;
  }

  // Reserves a queue slot and hands out a pooled buffer; false when the frame must be dropped.
  bool takeSlot(std::vector<uint8_t>& buffer) {
    std::unique_lock lock(mutex);
    if (options.blockWhenFull)
      slotFree.wait(lock, [&] { return closing || failedFlag || framesQueued < options.queueFrames; });
    if (closing || failedFlag || framesQueued >= options.queueFrames) {
      ++stats.droppedFrames;
      return false;
    }
    ++framesQueued;
    if (!pool.empty()) {
      buffer = std::move(pool.back());
      pool.pop_back();
    }
    return true;
  }

  void encode(const FrameItem& f) {
    beginChunk(chunk, ChunkType::Frame);
    putU64(chunk, static_cast<uint64_t>(f.index));
    putU64(chunk, static_cast<uint64_t>(f.tNs));
    putU32(chunk, static_cast<uint32_t>(f.width));
    putU32(chunk, static_cast<uint32_t>(f.height));
    putU32(chunk, static_cast<uint32_t>(PixelCodec::Rle32));
    encodeRle32(f.rgba, chunk);
    endChunk(chunk);
  }

  void run() {
    for (;;) {
      Item item;
      {
        std::unique_lock lock(mutex);
        wake.wait(lock, [&] { return !queue.empty() || closing; });
        if (queue.empty()) return;
        item = std::move(queue.front());
        queue.pop_front();
        if (failedFlag) {  // stopped: discard, recycle buffers
          if (auto* f = std::get_if<FrameItem>(&item)) {
            --framesQueued;
            pool.push_back(std::move(f->rgba));
            slotFree.notify_one();
          }
          continue;
        }
      }
      if (auto* f = std::get_if<FrameItem>(&item)) {
        const int64_t t0 = core::monotonicNs();
        encode(*f);
        const int64_t encodeNs = core::monotonicNs() - t0;
        const bool ok = writeChunk();
        std::lock_guard lock(mutex);
        stats.encodeNs += encodeNs;
        if (ok) {
          ++stats.frames;
          stats.rawFrameBytes += static_cast<int64_t>(f->rgba.size());
        }
        --framesQueued;
        pool.push_back(std::move(f->rgba));
        slotFree.notify_one();
      } else if (auto* k = std::get_if<core::KeyEvent>(&item)) {
        beginChunk(chunk, ChunkType::Key);
        putU64(chunk, static_cast<uint64_t>(k->tNs));
        chunk.push_back(static_cast<uint8_t>(k->key));
        chunk.push_back(k->down ? 1 : 0);
        endChunk(chunk);
        if (writeChunk()) { std::lock_guard lock(mutex); ++stats.keys; }
      } else if (auto* p = std::get_if<PerceptItem>(&item)) {
        beginChunk(chunk, ChunkType::Percept);
        putU64(chunk, static_cast<uint64_t>(p->tNs));
        putU64(chunk, static_cast<uint64_t>(p->frameIndex));
        chunk.insert(chunk.end(), p->text.begin(), p->text.end());
        endChunk(chunk);
        if (writeChunk()) { std::lock_guard lock(mutex); ++stats.percepts; }
      }
    }
  }
};

RecordingWriter::RecordingWriter(std::unique_ptr<State> state) : m_state(std::move(state)) {}

core::Result<std::unique_ptr<RecordingWriter>> RecordingWriter::create(const std::string& path,
                                                                        const RecordingHeader& header,
                                                                        WriterOptions options) {
  auto s = std::make_unique<State>();
  s->path = path;
  s->options = options;
  s->fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (s->fd < 0)
    return core::makeError(core::ErrorCode::BadInput, path + ": cannot create recording (" + std::strerror(errno) + ")");
  s->chunk.assign(kMagic, kMagic + sizeof kMagic);
  std::vector<uint8_t> chunk;
  beginChunk(chunk, ChunkType::Header);
  putU32(chunk, kVersion);
  putU64(chunk, header.seed);
  putU32(chunk, static_cast<uint32_t>(header.width));
  putU32(chunk, static_cast<uint32_t>(header.height));
  putString(chunk, header.game);
  putString(chunk, header.paramsToml);
  endChunk(chunk);
  s->chunk.insert(s->chunk.end(), chunk.begin(), chunk.end());
  if (!s->writeChunk()) {
    const std::string why = s->failureText;
    ::close(s->fd);
    return core::makeError(core::ErrorCode::BadInput, why);
  }
  ::fdatasync(s->fd);
  s->lastSyncNs = core::monotonicNs();
  s->thread = std::thread([st = s.get()] { st->run(); });
  return std::unique_ptr<RecordingWriter>(new RecordingWriter(std::move(s)));
}

RecordingWriter::~RecordingWriter() {
  if (auto st = close(); !st) core::logWarn(st.error().message);
}

bool RecordingWriter::addFrame(const core::Frame& frame) {
  State& s = *m_state;
  std::vector<uint8_t> buffer;
  if (!s.takeSlot(buffer)) return false;
  buffer.assign(frame.rgba.begin(), frame.rgba.end());  // the copy runs outside the lock
  {
    std::lock_guard lock(s.mutex);
    s.queue.push_back(FrameItem{std::move(buffer), frame.index, frame.tCaptureNs, frame.width, frame.height});
  }
  s.wake.notify_one();
  return true;
}

bool RecordingWriter::addFrame(core::Frame&& frame) {
  State& s = *m_state;
  std::vector<uint8_t> buffer;
  if (!s.takeSlot(buffer)) return false;
  buffer.swap(frame.rgba);
  {
    std::lock_guard lock(s.mutex);
    s.queue.push_back(FrameItem{std::move(buffer), frame.index, frame.tCaptureNs, frame.width, frame.height});
  }
  s.wake.notify_one();
  return true;
}

void RecordingWriter::addKey(const core::KeyEvent& event) {
  {
    std::lock_guard lock(m_state->mutex);
    if (m_state->closing) return;
    m_state->queue.push_back(event);
  }
  m_state->wake.notify_one();
}

void RecordingWriter::addPercept(int64_t tNs, int64_t frameIndex, std::string text) {
  {
    std::lock_guard lock(m_state->mutex);
    if (m_state->closing) return;
    m_state->queue.push_back(PerceptItem{tNs, frameIndex, std::move(text)});
  }
  m_state->wake.notify_one();
}

bool RecordingWriter::failed() const {
  std::lock_guard lock(m_state->mutex);
  return m_state->failedFlag;
}

std::string RecordingWriter::failure() const {
  std::lock_guard lock(m_state->mutex);
  return m_state->failureText;
}

WriterStats RecordingWriter::stats() const {
  std::lock_guard lock(m_state->mutex);
  return m_state->stats;
}

const std::string& RecordingWriter::path() const { return m_state->path; }

core::Status RecordingWriter::close() {
  State& s = *m_state;
  if (s.fd < 0) return {};
  {
    std::lock_guard lock(s.mutex);
    s.closing = true;
  }
  s.wake.notify_one();
  s.slotFree.notify_all();
  if (s.thread.joinable()) s.thread.join();
  if (!s.failedFlag) {
    beginChunk(s.chunk, ChunkType::End);
    putU64(s.chunk, static_cast<uint64_t>(s.stats.frames));
    putU64(s.chunk, static_cast<uint64_t>(s.stats.keys));
    putU64(s.chunk, static_cast<uint64_t>(s.stats.percepts));
    putU64(s.chunk, static_cast<uint64_t>(s.stats.droppedFrames));
    endChunk(s.chunk);
    s.writeChunk();
  }
  ::fdatasync(s.fd);
  ::close(s.fd);
  s.fd = -1;
  if (s.failedFlag) return core::makeError(core::ErrorCode::Runtime, s.failureText);
  return {};
}

}  // namespace saccade::record
