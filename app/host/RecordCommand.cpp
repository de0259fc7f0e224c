// `saccade record --window NAME -o FILE.srec`: captures a window (or rectangle) without playing and
// records it (capture -> RecordingWriter), e.g. to collect training data from a game the agent does
// not know yet. Ends after --seconds/--frames, on SIGINT/SIGTERM, or when the window closes.
#include <algorithm>
#include <cstdio>
#include <thread>

#include <nlohmann/json.hpp>

#include "capture/X11WindowSource.h"
#include "core/Clock.h"
#include "core/Log.h"
#include "host/CaptureTargetOptions.h"
#include "host/Command.h"
#include "input/KeyGuard.h"
#include "record/RecordingWriter.h"

namespace saccade::host {

void addRecordCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("record", "Record a window or screen rectangle to a .srec file (no playing)");
  struct Opts {
    CaptureTargetOptions target;
    std::string output, json, game;
    double seconds = 10.0, fps = 60.0;
    int64_t frames = 0;
    uint64_t seed = 0;
    bool noShm = false;
  };
  auto o = std::make_shared<Opts>();
  o->target.addTo(*cmd);
  cmd->add_option("-o,--output", o->output, "Recording to write (.srec)")->required();
  cmd->add_option("--seconds", o->seconds, "Stop after this many seconds (default 10)")->check(CLI::PositiveNumber);
  cmd->add_option("--frames", o->frames, "Stop after this many frames (default: no limit)")->check(CLI::PositiveNumber);
  cmd->add_option("--fps", o->fps, "Capture rate (default 60)")->check(CLI::Range(1.0, 1000.0));
  cmd->add_option("--game", o->game, "Game name stored in the header (default: none)");
  cmd->add_option("--seed", o->seed, "Seed stored in the header (default 0)");
  cmd->add_flag("--no-shm", o->noShm, "Capture with XGetImage instead of MIT-SHM");
  cmd->add_option("--json", o->json, "Also write the summary as JSON");
  out.push_back({cmd, [o]() -> int {
    auto target = o->target.target();
    if (!target) return reportError(target.error());
    auto source = capture::X11WindowSource::open(target.value(), {o->target.display, !o->noShm});
    if (!source) return reportError(source.error());
    capture::X11WindowSource& src = *source.value();
    // SIGINT/SIGTERM end the loop below; the recording is then closed normally.
    input::KeyGuard::install(o->target.display);
    input::KeyGuard::setCooperative(true);

    core::Frame frame;
    auto first = src.next(frame);
    if (!first) return reportError(first.error());
    if (!first.value()) return reportError(core::makeError(core::ErrorCode::BadInput, src.endReason()));
    auto writer = record::RecordingWriter::create(o->output, {o->game, o->seed, frame.width, frame.height, ""});
    if (!writer) return reportError(writer.error());
    record::RecordingWriter& rec = *writer.value();
    std::printf("recording %s to %s (Ctrl-C stops)\n", src.describe().c_str(), o->output.c_str());
    std::fflush(stdout);

    const auto period = static_cast<int64_t>(1e9 / o->fps);
    const int64_t t0 = core::monotonicNs();
    const int64_t tEnd = t0 + static_cast<int64_t>(o->seconds * 1e9);
    std::vector<double> captureMs;
    int64_t skipped = 0;
    std::string ended;
    for (int64_t i = 0;; ++i) {
      if (i > 0) {
        const int64_t due = t0 + i * period;
        if (due >= tEnd || (o->frames > 0 && i >= o->frames)) break;
        std::this_thread::sleep_for(std::chrono::nanoseconds(std::max<int64_t>(0, due - core::monotonicNs())));
        if (input::KeyGuard::stopRequested()) {
          ended = input::KeyGuard::stopReason();
          break;
        }
        const int64_t c0 = core::monotonicNs();
        auto r = src.next(frame);
        if (!r) {
          if (skipped++ == 0) core::logWarn(r.error().message, " (frames skipped until it recovers)");
          continue;
        }
        if (!r.value()) {
          ended = src.endReason();
          break;
        }
        captureMs.push_back(double(core::monotonicNs() - c0) * 1e-6);
      }
      rec.addFrame(std::move(frame));  // zero-copy: frame gets a recycled buffer for the next capture
      if (rec.failed()) break;
    }
    const auto closed = rec.close();
    if (!ended.empty()) core::logInfo(ended, ": recording ended, ", o->output, " is complete");
    if (!closed) return reportError(closed.error());
    const auto stats = rec.stats();
    std::sort(captureMs.begin(), captureMs.end());
    const double median = captureMs.empty() ? 0.0 : captureMs[captureMs.size() / 2];
    const double p90 = captureMs.empty() ? 0.0 : captureMs[captureMs.size() * 9 / 10];
    const double seconds = double(core::monotonicNs() - t0) * 1e-9;
    std::printf("recorded %lld frames of %s in %.1f s to %s: capture median %.3f ms, p90 %.3f ms; %lld bytes "
                "(%.1fx smaller than raw); %lld dropped, %lld skipped\n",
                static_cast<long long>(stats.frames), src.describe().c_str(), seconds, o->output.c_str(), median, p90,
                static_cast<long long>(stats.bytes),
                stats.bytes ? double(stats.rawFrameBytes) / double(stats.bytes) : 0.0,
                static_cast<long long>(stats.droppedFrames), static_cast<long long>(skipped));
    if (!o->json.empty()) {
      const nlohmann::json j = {{"output", o->output}, {"source", src.describe()}, {"frames", stats.frames},
                                {"dropped", stats.droppedFrames}, {"skipped", skipped}, {"seconds", seconds},
                                {"capture_ms_median", median}, {"capture_ms_p90", p90}, {"bytes", stats.bytes},
                                {"raw_bytes", stats.rawFrameBytes}, {"shm", src.usingShm()}, {"ended", ended}};
      if (auto st = writeJsonFile(o->json, j.dump(2)); !st) return reportError(st.error());
    }
    return 0;
  }});
}

}  // namespace saccade::host
