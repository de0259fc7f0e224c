// RecordingWriter: the Recorder of the data flow. The frame loop hands it frames, key events and
// percept summaries; a background thread encodes them into .srec chunks (RecordingFormat.h) and
// writes each with one write() call, fdatasync'ing at most every syncIntervalNs. Producer calls
// never block on the disk: they copy into a pooled buffer and enqueue (bounded; a full queue drops
// the frame and counts it). Disk full (ENOSPC) stops the recording; what is on disk stays readable.
#pragma once

#include <memory>
#include <string>

#include "core/Frame.h"
#include "core/Key.h"
#include "core/Result.h"
#include "record/RecordingFormat.h"

namespace saccade::record {

struct WriterOptions {
  int queueFrames = 8;                    // frames waiting for the writer thread; more are dropped
  int64_t syncIntervalNs = 100'000'000;   // fdatasync at most this often (power-loss safety)
  int64_t maxFileBytes = 0;               // > 0: behave as if the disk were full past this size
  bool blockWhenFull = false;             // offline producers (dump-frames): addFrame waits for a free
                                          // slot instead of dropping (never set in a live loop)
};

struct WriterStats {
  int64_t frames = 0;         // FRAME chunks on disk
  int64_t keys = 0;
  int64_t percepts = 0;
  int64_t droppedFrames = 0;  // frames refused because the queue was full or the writer stopped
  int64_t bytes = 0;          // file size (complete chunks only)
  int64_t rawFrameBytes = 0;  // sum of width*height*4 of the frames on disk
  int64_t encodeNs = 0;       // writer thread: time spent encoding + CRC of frames
  int64_t writeNs = 0;        // writer thread: time spent in write()/fdatasync
};

class RecordingWriter {
 public:
  // Creates (truncates) `path` and writes the header; errors name the file.
  static core::Result<std::unique_ptr<RecordingWriter>> create(const std::string& path,
                                                               const RecordingHeader& header,
                                                               WriterOptions options = {});
  ~RecordingWriter();  // close()s if needed (errors are then only logged)
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // Frame loop side; thread-safe, never blocks on I/O. addFrame copies the pixels (~0.1 ms for
  // 960x320) and returns false when the frame was dropped (queue full or writer stopped).
  bool addFrame(const core::Frame& frame);
  // Zero-copy variant: takes frame.rgba and leaves a recycled buffer of the writer's in its place
  // (contents unspecified, typically the right size), ready for the next capture. On a drop the
  // frame keeps its pixels.
  bool addFrame(core::Frame&& frame);
  void addKey(const core::KeyEvent& event);
  void addPercept(int64_t tNs, int64_t frameIndex, std::string text);

  // True once the writer stopped on an error (disk full, I/O error); failure() says why in one line.
  bool failed() const;
  std::string failure() const;
  WriterStats stats() const;
  const std::string& path() const;

  // Drains the queue, writes END, syncs and closes. Returns the failure, if any. Idempotent.
  core::Status close();

 private:
  struct State;
  explicit RecordingWriter(std::unique_ptr<State> state);
  std::unique_ptr<State> m_state;
};

}  // namespace saccade::record
