// Tests of app/record: RLE32 codec, .srec round trip (frames, keys, percepts exact), damage
// recovery (truncation at seeded random offsets, corrupted bytes), disk full, and the writer's cost.
#include <doctest/doctest.h>

#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/Clock.h"
#include "core/Rng.h"
#include "record/PixelCodec.h"
#include "record/RecordingReader.h"
#include "record/RecordingWriter.h"

using namespace saccade;
namespace fs = std::filesystem;

namespace {

constexpr uint64_t kSeed = 20261214;

// A game-like frame: flat sky, a rooftop band, a few noisy pixels, a moving block.
core::Frame makeFrame(int w, int h, int64_t index, core::Rng& rng) {
  core::Frame f;
  f.width = w;
  f.height = h;
  f.index = index;
  f.tCaptureNs = 1'000'000'000 + index * 11'904'762;
  f.rgba.resize(size_t(w) * size_t(h) * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = &f.rgba[(size_t(y) * size_t(w) + size_t(x)) * 4];
      const bool roof = y > h * 2 / 3 && ((x + index * 7) / 97) % 3 != 0;
      const bool block = std::abs(x - int(index * 5 % w)) < 12 && std::abs(y - h / 2) < 12;
      const uint8_t v = roof ? 30 : block ? 200 : 235;
      p[0] = v; p[1] = v; p[2] = static_cast<uint8_t>(v - (roof ? 0 : 10)); p[3] = 255;
    }
  for (int k = 0; k < 50; ++k) f.rgba[static_cast<size_t>(rng.uniformInt(0, int64_t(f.rgba.size()) - 1))] ^= 0x5A;
  return f;
}

std::string tempPath(const std::string& name) {
  return (fs::temp_directory_path() / ("saccade_rec_" + std::to_string(::getpid()) + "_" + name)).string();
}

struct Recorded {
  std::vector<core::Frame> frames;
  std::vector<core::KeyEvent> keys;
};

Recorded writeSample(const std::string& path, int nFrames, int w = 96, int h = 40) {
  core::Rng rng(kSeed);
  record::RecordingHeader header{"rooftop", kSeed, w, h, "[vision]\nwidth = 1024\n"};
  auto writer = record::RecordingWriter::create(path, header, {.queueFrames = 1 << 20});
  REQUIRE(writer.ok());
  Recorded r;
  for (int i = 0; i < nFrames; ++i) {
    r.frames.push_back(makeFrame(w, h, i, rng));
    core::Frame moved = r.frames.back();  // odd frames through the zero-copy variant
    REQUIRE((i % 2 ? writer.value()->addFrame(std::move(moved)) : writer.value()->addFrame(r.frames.back())));
    if (i % 3 == 0) {
      r.keys.push_back({r.frames.back().tCaptureNs + 5, core::Key::Jump, i % 2 == 0});
      writer.value()->addKey(r.keys.back());
    }
    writer.value()->addPercept(r.frames.back().tCaptureNs, i, "{\"speed\":" + std::to_string(i) + "}");
  }
  REQUIRE(writer.value()->close().ok());
  return r;
}

std::vector<char> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
void writeBytes(const std::string& path, const std::vector<char>& bytes, size_t n) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(n));
}

// Every frame the reader returns must equal the written one.
size_t checkPrefix(record::RecordingReader& reader, const Recorded& written) {
  REQUIRE(reader.frames().size() <= written.frames.size());
  core::Frame f;
  for (size_t i = 0; i < reader.frames().size(); ++i) {
    REQUIRE(reader.readFrame(i, f).ok());
    REQUIRE(f.rgba == written.frames[i].rgba);
    REQUIRE(f.tCaptureNs == written.frames[i].tCaptureNs);
  }
  return reader.frames().size();
}

}  // namespace

TEST_CASE("RLE32 round-trips flat, noisy and random pixels") {
  core::Rng rng(kSeed);
  for (int kind = 0; kind < 3; ++kind) {
    std::vector<uint8_t> px(4 * 1237);
    for (size_t i = 0; i < px.size(); ++i)
      px[i] = kind == 0 ? 7 : kind == 1 ? static_cast<uint8_t>((i / 40) % 3) : static_cast<uint8_t>(rng.next());
    std::vector<uint8_t> enc;
    record::encodeRle32(px, enc);
    std::vector<uint8_t> dec(px.size());
    CHECK(record::decodeRle32(enc, dec));
    CHECK(dec == px);
    if (kind == 0) CHECK(enc.size() < 16);
    if (!enc.empty()) {
      enc.pop_back();
      CHECK_FALSE(record::decodeRle32(enc, dec));  // truncated data is detected, not overrun
    }
  }
}

TEST_CASE("recording round trip is frame-exact with keys, percepts, header") {
  const std::string path = tempPath("roundtrip.srec");
  const Recorded written = writeSample(path, 40);
  auto reader = record::RecordingReader::open(path);
  REQUIRE(reader.ok());
  auto& r = *reader.value();
  CHECK(r.damage() == "");
  CHECK(r.header().game == "rooftop");
  CHECK(r.header().seed == kSeed);
  CHECK(r.header().paramsToml == "[vision]\nwidth = 1024\n");
  CHECK(checkPrefix(r, written) == 40);
  REQUIRE(r.keys().size() == written.keys.size());
  for (size_t i = 0; i < r.keys().size(); ++i) {
    CHECK(r.keys()[i].tNs == written.keys[i].tNs);
    CHECK(r.keys()[i].down == written.keys[i].down);
  }
  REQUIRE(r.percepts().size() == 40);
  CHECK(r.percepts()[7].text == "{\"speed\":7}");
  CHECK(r.frames()[39].index == 39);
  fs::remove(path);
}

TEST_CASE("a copy cut at random bytes is read up to the cut with a clear message") {
  const std::string path = tempPath("cut_src.srec"), cut = tempPath("cut.srec");
  const Recorded written = writeSample(path, 30);
  const auto bytes = readBytes(path);
  core::Rng rng(kSeed + 1);
  size_t lastIntact = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const auto at = static_cast<size_t>(rng.uniformInt(0, int64_t(bytes.size()) - 1));
    writeBytes(cut, bytes, at);
    auto reader = record::RecordingReader::open(cut);
    if (!reader.ok()) {  // cut inside the magic or header: a clear error, nothing to play
      CHECK(reader.error().message.find(cut) == 0);
      CHECK(at < 200);
      continue;
    }
    const size_t n = checkPrefix(*reader.value(), written);
    const std::string& msg = reader.value()->damage();
    CHECK(msg.find(cut + ": ") == 0);
    CHECK(msg.find("read " + std::to_string(n) + " intact frames") != std::string::npos);
    // At most the frame being written when the file was cut is lost.
    size_t complete = 0;
    for (const auto& f : reader.value()->frames()) complete += f.offset + f.length + 12 <= at;
    CHECK(n == complete);
    lastIntact = std::max(lastIntact, n);
  }
  CHECK(lastIntact > 20);
  fs::remove(path);
  fs::remove(cut);
}

TEST_CASE("corrupted bytes stop the reader at the damaged chunk") {
  const std::string path = tempPath("bad_src.srec"), bad = tempPath("bad.srec");
  const Recorded written = writeSample(path, 30);
  const auto bytes = readBytes(path);
  auto good = record::RecordingReader::open(path);
  REQUIRE(good.ok());
  const auto& frames = good.value()->frames();
  core::Rng rng(kSeed + 2);
  for (int trial = 0; trial < 100; ++trial) {
    const auto target = static_cast<size_t>(rng.uniformInt(1, 29));
    const record::FrameInfo& fi = frames[target];
    auto copy = bytes;
    const auto at = static_cast<size_t>(rng.uniformInt(int64_t(fi.offset), int64_t(fi.offset + fi.length + 11)));
    copy[at] = static_cast<char>(copy[at] ^ static_cast<char>(1 + rng.uniformInt(0, 254)));
    writeBytes(bad, copy, copy.size());
    auto reader = record::RecordingReader::open(bad);
    REQUIRE(reader.ok());
    // Keys and percepts between frames may also be read, but no frame at or after the damage.
    CHECK(checkPrefix(*reader.value(), written) == target);
    CHECK(reader.value()->damage().find("damaged at byte " + std::to_string(fi.offset) + " (frame " +
                                        std::to_string(target + 1) + "): read " + std::to_string(target) +
                                        " intact frames") != std::string::npos);
  }
  writeBytes(bad, {'n', 'o', 'p', 'e'}, 4);
  auto notRec = record::RecordingReader::open(bad);
  REQUIRE_FALSE(notRec.ok());
  CHECK(notRec.error().message == bad + ": not a Saccade recording (no SACCREC1 magic)");
  auto missing = record::RecordingReader::open("/nonexistent/x.srec");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message.find("/nonexistent/x.srec: cannot open recording") == 0);
  fs::remove(path);
  fs::remove(bad);
}

namespace {
using record::FrameInfo;

// Writes frames until the writer reports failure; the file must stay readable.
void fillUntilFull(const std::string& path, record::WriterOptions options) {
  core::Rng rng(kSeed + 3);
  auto writer = record::RecordingWriter::create(path, {"rooftop", kSeed, 160, 90, ""}, options);
  REQUIRE(writer.ok());
  int sent = 0;
  for (; sent < 5000 && !writer.value()->failed(); ++sent) {
    core::Frame f = makeFrame(160, 90, sent, rng);
    f.rgba[static_cast<size_t>(sent) % f.rgba.size()] ^= 1;
    for (size_t k = 0; k < 4000; ++k) f.rgba[static_cast<size_t>(rng.uniformInt(0, int64_t(f.rgba.size()) - 1))] = 9;
    while (!writer.value()->addFrame(f) && !writer.value()->failed()) usleep(100);
  }
  const auto closed = writer.value()->close();
  REQUIRE_FALSE(closed.ok());
  MESSAGE(closed.error().message);
  CHECK(closed.error().message.find(path + ": disk full after ") == 0);
  const auto kept = writer.value()->stats().frames;
  auto reader = record::RecordingReader::open(path);
  REQUIRE(reader.ok());
  CHECK(int64_t(reader.value()->frames().size()) == kept);
  CHECK(kept > 3);
  core::Frame f;
  for (size_t i = 0; i < reader.value()->frames().size(); ++i) REQUIRE(reader.value()->readFrame(i, f).ok());
  CHECK(reader.value()->damage().find("no END chunk") != std::string::npos);
}
}  // namespace

TEST_CASE("disk full (simulated by a size cap) stops the recording and keeps it readable") {
  const std::string path = tempPath("full.srec");
  fillUntilFull(path, {.queueFrames = 4, .maxFileBytes = 200'000});
  CHECK(fs::file_size(path) <= 200'000);
  fs::remove(path);
}

TEST_CASE("disk full on a real 1 MiB tmpfs (needs root to mount: skipped otherwise)") {
  const fs::path dir = fs::temp_directory_path() / ("saccade_full_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=1m") != 0) {
    MESSAGE("cannot mount tmpfs here (", std::strerror(errno), "): real ENOSPC path not exercised");
    fs::remove(dir);
    return;
  }
  fillUntilFull((dir / "full.srec").string(), {.queueFrames = 4});
  ::umount(dir.c_str());
  fs::remove(dir);
}

TEST_CASE("writer cost at 960x320: enqueue on the producer, throughput of the writer thread (printed)") {
  for (const bool zeroCopy : {false, true}) {
    const std::string path = tempPath("speed.srec");
    core::Rng rng(kSeed + 4);
    std::vector<core::Frame> frames;
    for (int i = 0; i < 8; ++i) frames.push_back(makeFrame(960, 320, i, rng));
    auto writer = record::RecordingWriter::create(path, {"rooftop", kSeed, 960, 320, ""}, {.queueFrames = 8});
    REQUIRE(writer.ok());
    constexpr int kFrames = 400;
    std::vector<double> enqueueMs;
    const int64_t t0 = core::monotonicNs();
    for (int i = 0; i < kFrames; ++i) {
      core::Frame& f = frames[size_t(i) % frames.size()];
      if (f.rgba.size() != 960u * 320u * 4u) f = makeFrame(960, 320, i, rng);  // a fresh pool buffer was empty
      f.index = i;
      const int64_t a = core::monotonicNs();
      const bool accepted = zeroCopy ? writer.value()->addFrame(std::move(f)) : writer.value()->addFrame(f);
      enqueueMs.push_back(double(core::monotonicNs() - a) * 1e-6);
      if (!accepted) usleep(1000);
      const int64_t due = t0 + int64_t(i + 1) * 11'904'762;  // paced at 84 fps like the live loop
      while (core::monotonicNs() < due) usleep(500);
    }
    REQUIRE(writer.value()->close().ok());
    const auto s = writer.value()->stats();
    std::sort(enqueueMs.begin(), enqueueMs.end());
    const double fps = double(s.frames) / (double(s.encodeNs + s.writeNs) * 1e-9);
    std::printf("recorder 960x320 at 84 fps (%s): %lld frames, %lld dropped, enqueue median %.3f ms p99 %.3f ms; "
                "writer thread %.2f ms/frame (%.0f fps capacity), %.1f KiB/frame (raw 1200 KiB)\n",
                zeroCopy ? "addFrame(Frame&&)" : "addFrame(const Frame&)", static_cast<long long>(s.frames),
                static_cast<long long>(s.droppedFrames), enqueueMs[enqueueMs.size() / 2],
                enqueueMs[enqueueMs.size() * 99 / 100], double(s.encodeNs + s.writeNs) * 1e-6 / double(s.frames), fps,
                double(s.bytes) / double(s.frames) / 1024.0);
    CHECK(s.frames + s.droppedFrames == kFrames);
    auto reader = record::RecordingReader::open(path);
    REQUIRE(reader.ok());
    CHECK(reader.value()->damage() == "");
    core::Frame back;
    for (size_t i = 0; i < reader.value()->frames().size(); ++i) REQUIRE(reader.value()->readFrame(i, back).ok());
    fs::remove(path);
  }
}

TEST_CASE("after kill -9 of a recording process the reader recovers every frame that reached the writer") {
  core::Rng rng(kSeed + 5);
  std::vector<int64_t> lost;
  for (int trial = 0; trial < 5; ++trial) {
    const std::string path = tempPath("killed.srec");
    int out[2];
    REQUIRE(pipe(out) == 0);
    const pid_t pid = fork();
    if (pid == 0) {
      dup2(out[1], 1);
      close(out[0]);
      execl(SACCADE_RECORDER_CHILD, SACCADE_RECORDER_CHILD, path.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    close(out[1]);
    FILE* in = fdopen(out[0], "r");
    const int64_t killAfter = rng.uniformInt(20, 60);  // frames
    std::vector<int64_t> accepted;                     // indices the writer took (a full queue drops)
    long long index = 0;
    while ((accepted.empty() || accepted.back() < killAfter) && std::fscanf(in, "%lld", &index) == 1)
      accepted.push_back(index);
    kill(pid, SIGKILL);
    while (std::fscanf(in, "%lld", &index) == 1) accepted.push_back(index);  // accepted before the kill landed
    std::fclose(in);
    waitpid(pid, nullptr, 0);
    auto reader = record::RecordingReader::open(path);
    REQUIRE(reader.ok());
    const auto& frames = reader.value()->frames();
    REQUIRE(!frames.empty());
    REQUIRE(frames.size() <= accepted.size());
    for (size_t i = 0; i < frames.size(); ++i) CHECK(frames[i].index == accepted[i]);  // an exact prefix
    core::Frame f;
    for (size_t i = 0; i < frames.size(); ++i) REQUIRE(reader.value()->readFrame(i, f).ok());
    CHECK_FALSE(reader.value()->damage().empty());  // no END chunk: the message says so
    lost.push_back(int64_t(accepted.size()) - int64_t(frames.size()));
    CHECK(lost.back() <= 8);  // bounded by the queue (WriterOptions::queueFrames); 1 when the writer keeps up
    fs::remove(path);
  }
  std::printf("kill -9 while recording 960x320 at 84 fps: frames accepted but not on disk per trial:");
  for (auto n : lost) std::printf(" %lld", static_cast<long long>(n));
  std::printf("\n");
}
