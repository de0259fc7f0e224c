// `saccade capture-bench --window NAME --frames N`: a benchmark (not a test) of X11 capture, XShm
// against XGetImage, split into the X request and the BGRX -> RGBA conversion, beside the floor on
// this machine: an X round trip with no pixels (XSync) and a plain memcpy of the frame's bytes (the
// server's copy into the SHM segment cannot be cheaper than one).
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <vector>

#include <nlohmann/json.hpp>

#include "capture/X11Connection.h"
#include "capture/X11WindowSource.h"
#include "core/Clock.h"
#include "host/CaptureTargetOptions.h"
#include "host/Command.h"

namespace saccade::host {

void addCaptureBenchCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("capture-bench", "Time X11 capture of a window: XShm vs XGetImage");
  struct Opts {
    CaptureTargetOptions target;
    int frames = 200;
    std::string json;
  };
  auto o = std::make_shared<Opts>();
  o->target.addTo(*cmd);
  cmd->add_option("--frames", o->frames, "Captures per method (default 200)")->check(CLI::Range(1, 100000));
  cmd->add_option("--json", o->json, "Also write the numbers as JSON");
  out.push_back({cmd, [o]() -> int {
    auto target = o->target.target();
    if (!target) return reportError(target.error());
    nlohmann::json j = nlohmann::json::object();
    int frameW = 0, frameH = 0;
    for (bool shm : {true, false}) {
      auto src = capture::X11WindowSource::open(target.value(), {o->target.display, shm});
      if (!src) return reportError(src.error());
      if (shm && !src.value()->usingShm()) continue;
      std::vector<double> total, request, convert;
      core::Frame frame;
      for (int i = 0; i < o->frames; ++i) {
        const int64_t t0 = core::monotonicNs();
        auto r = src.value()->next(frame);
        if (!r) return reportError(r.error());
        if (!r.value()) return reportError(core::makeError(core::ErrorCode::Runtime, src.value()->endReason()));
        total.push_back(double(core::monotonicNs() - t0) * 1e-6);
        request.push_back(double(src.value()->lastTiming().requestNs) * 1e-6);
        convert.push_back(double(src.value()->lastTiming().convertNs) * 1e-6);
      }
      frameW = frame.width;
      frameH = frame.height;
      for (auto* v : {&total, &request, &convert}) std::sort(v->begin(), v->end());
      auto med = [](const std::vector<double>& v) { return v[v.size() / 2]; };
      auto p90 = [](const std::vector<double>& v) { return v[v.size() * 9 / 10]; };
      const char* name = shm ? "xshm" : "xgetimage";
      std::printf("%-9s %dx%d: capture median %.3f ms, p90 %.3f ms (X request median %.3f ms, BGRX->RGBA %.3f ms), "
                  "%d frames\n",
                  name, frame.width, frame.height, med(total), p90(total), med(request), med(convert), o->frames);
      j[name] = {{"width", frame.width}, {"height", frame.height}, {"ms_median", med(total)}, {"ms_p90", p90(total)},
                 {"request_ms_median", med(request)}, {"convert_ms_median", med(convert)}, {"frames", o->frames}};
    }
    // The floor: what one XShmGetImage costs at least, a round trip plus a copy of the pixels.
    {
      auto conn = capture::X11Connection::open(o->target.display);
      if (!conn) return reportError(conn.error());
      const size_t bytes = static_cast<size_t>(frameW) * static_cast<size_t>(frameH) * 4u;
      std::vector<uint8_t> src(bytes, 1), dst(bytes);
      std::vector<double> roundTrip, copy;
      for (int i = 0; i < o->frames; ++i) {
        const int64_t t0 = core::monotonicNs();
        conn->sync();
        const int64_t t1 = core::monotonicNs();
        std::memcpy(dst.data(), src.data(), bytes);
        const int64_t t2 = core::monotonicNs();
        src[static_cast<size_t>(i) % bytes] = dst[(static_cast<size_t>(i) * 7u) % bytes];  // keep the copy observable
        roundTrip.push_back(double(t1 - t0) * 1e-6);
        copy.push_back(double(t2 - t1) * 1e-6);
      }
      std::sort(roundTrip.begin(), roundTrip.end());
      std::sort(copy.begin(), copy.end());
      char shm[64] = "";
      if (j.contains("xshm"))
        std::snprintf(shm, sizeof shm, ", xshm request %.3f ms", j["xshm"]["request_ms_median"].get<double>());
      std::printf("floor     X round trip (XSync) median %.3f ms, memcpy of the %zu bytes median %.3f ms: one capture "
                  ">= %.3f ms here%s (target 0.1 ms)\n",
                  roundTrip[roundTrip.size() / 2], bytes, copy[copy.size() / 2],
                  roundTrip[roundTrip.size() / 2] + copy[copy.size() / 2], shm);
      j["floor"] = {{"round_trip_ms_median", roundTrip[roundTrip.size() / 2]}, {"memcpy_ms_median", copy[copy.size() / 2]},
                    {"bytes", bytes}};
    }
    if (!o->json.empty())
      if (auto st = writeJsonFile(o->json, j.dump(2)); !st) return reportError(st.error());
    return 0;
  }});
}

}  // namespace saccade::host
