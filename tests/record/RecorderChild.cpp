// saccade_test_recorder OUT.srec: records synthetic 960x320 frames at 84 fps forever, printing each
// accepted frame's index on stdout; the kill -9 test kills it at a random moment.
#include <unistd.h>

#include <cstdio>
#include <thread>

#include "core/Clock.h"
#include "record/RecordingWriter.h"

int main(int argc, char** argv) {
  using namespace saccade;
  if (argc != 2) return 2;
  auto writer = record::RecordingWriter::create(argv[1], {"rooftop", 1, 960, 320, ""});
  if (!writer) return 2;
  core::Frame f;
  f.width = 960;
  f.height = 320;
  f.rgba.assign(960u * 320u * 4u, 200);
  const int64_t t0 = core::monotonicNs();
  for (int64_t i = 0;; ++i) {
    f.index = i;
    f.tCaptureNs = core::monotonicNs();
    for (size_t x = 0; x < 4000; ++x) f.rgba[(size_t(i) * 977 + x * 61) % f.rgba.size()] = static_cast<uint8_t>(i);
    if (writer.value()->addFrame(f)) std::printf("%lld\n", static_cast<long long>(i));
    std::fflush(stdout);
    writer.value()->addKey({f.tCaptureNs, core::Key::Jump, i % 2 == 0});
    std::this_thread::sleep_for(std::chrono::nanoseconds(t0 + (i + 1) * 11'904'762 - core::monotonicNs()));
  }
}
