// `saccade export REC.srec --png DIR [--video OUT.mp4]`: writes a recording's frames as numbered PNGs
// (lossless) plus frames.csv (index, capture time), keys.csv and percepts.jsonl; with --video also an
// MP4 through ffmpeg when it is installed; with --hashes one line per frame replayed through the
// RecordingSource (index, capture time, FNV-1a of the pixels: the format of `live --hash-log`, so a
// replay can be compared frame-exact). A damaged recording exports its intact part with a warning.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "capture/RecordingSource.h"
#include "core/Bytes.h"
#include "core/Log.h"
#include "host/Command.h"
#include "record/RecordingReader.h"
#include "vision/ImageFile.h"

namespace saccade::host {
namespace {

using core::ErrorCode;
using core::makeError;

bool onPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty() && ::access((dir + "/" + program).c_str(), X_OK) == 0) return true;
  return false;
}

core::Status writeTables(record::RecordingReader& rec, const std::filesystem::path& dir) {
  std::ofstream frames(dir / "frames.csv"), keys(dir / "keys.csv"), percepts(dir / "percepts.jsonl");
  frames << "frame,index,t_capture_ns,width,height,png\n";
  for (size_t i = 0; i < rec.frames().size(); ++i) {
    const auto& f = rec.frames()[i];
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06zu.png", i);
    frames << i << ',' << f.index << ',' << f.tCaptureNs << ',' << f.width << ',' << f.height << ',' << name << '\n';
  }
  keys << "t_ns,key,down\n";
  for (const auto& k : rec.keys()) keys << k.tNs << ',' << core::keyName(k.key) << ',' << (k.down ? 1 : 0) << '\n';
  for (const auto& p : rec.percepts())
    percepts << "{\"t_ns\":" << p.tNs << ",\"frame_index\":" << p.frameIndex << ",\"percept\":" << p.text << "}\n";
  if (!frames || !keys || !percepts) return makeError(ErrorCode::Runtime, dir.string() + ": cannot write tables");
  return {};
}

core::Status writeVideo(record::RecordingReader& rec, const std::string& output) {
  const auto& frames = rec.frames();
  if (frames.empty()) return makeError(ErrorCode::BadInput, rec.path() + ": no frames to put in a video");
  for (const auto& f : frames)
    if (f.width != frames[0].width || f.height != frames[0].height)
      return makeError(ErrorCode::BadInput, rec.path() + ": the frame size changes (window resized): a video needs one size");
  double fps = 60.0;
  if (frames.size() > 1)
    fps = double(frames.size() - 1) * 1e9 / double(frames.back().tCaptureNs - frames.front().tCaptureNs);
  char cmd[1024];
  std::snprintf(cmd, sizeof cmd,
                "ffmpeg -loglevel error -y -f rawvideo -pix_fmt rgba -s %dx%d -r %.3f -i - -c:v libx264 -crf 0 "
                "-pix_fmt yuv444p '%s'",
                frames[0].width, frames[0].height, fps, output.c_str());
  FILE* pipe = ::popen(cmd, "w");
  if (!pipe) return makeError(ErrorCode::Runtime, "cannot start ffmpeg");
  core::Frame frame;
  for (size_t i = 0; i < frames.size(); ++i) {
    SACCADE_TRY(rec.readFrame(i, frame));
    if (std::fwrite(frame.rgba.data(), 1, frame.rgba.size(), pipe) != frame.rgba.size()) break;
  }
  if (::pclose(pipe) != 0) return makeError(ErrorCode::Runtime, output + ": ffmpeg failed");
  return {};
}

// Replays the recording through a RecordingSource and writes "index t_capture_ns fnv1a32" per frame.
core::Status writeHashes(const std::string& input, const std::string& output) {
  auto source = capture::RecordingSource::open(input);
  if (!source) return source.error();
  std::ofstream out(output, std::ios::trunc);
  if (!out) return makeError(ErrorCode::BadInput, output + ": cannot write hash file");
  core::Frame frame;
  for (;;) {
    auto got = source.value()->next(frame);
    if (!got) return got.error();
    if (!got.value()) break;
    char line[64];
    std::snprintf(line, sizeof line, "%lld %lld %08x\n", static_cast<long long>(frame.index),
                  static_cast<long long>(frame.tCaptureNs), core::fnv1a32(frame.rgba.data(), frame.rgba.size()));
    out << line;
  }
  if (!out) return makeError(ErrorCode::Runtime, output + ": cannot write hash file");
  return {};
}

}  // namespace

void addExportCommand(CLI::App& root, CommandList& out) {
  auto* cmd = root.add_subcommand("export", "Export a .srec recording as PNG frames + CSV tables (and a video)");
  struct Opts {
    std::string input, png, video, hashes;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("recording", o->input, "Recording (.srec)")->required();
  cmd->add_option("--png", o->png, "Folder for frame_NNNNNN.png, frames.csv, keys.csv, percepts.jsonl");
  cmd->add_option("--video", o->video, "Also write a lossless H.264 video (needs ffmpeg)");
  cmd->add_option("--hashes", o->hashes, "Write 'index t_capture_ns fnv1a32' per replayed frame (as live --hash-log)");
  out.push_back({cmd, [o]() -> int {
    if (o->png.empty() && o->video.empty() && o->hashes.empty())
      return reportError(makeError(ErrorCode::Usage, "export: say what to write: --png DIR, --video OUT.mp4 and/or --hashes FILE"));
    if (!o->video.empty() && !onPath("ffmpeg"))
      return reportError(makeError(ErrorCode::BadInput, "--video: ffmpeg is not installed (apt-get install ffmpeg); "
                                                        "use --png to export frames"));
    auto reader = record::RecordingReader::open(o->input);
    if (!reader) return reportError(reader.error());
    record::RecordingReader& rec = *reader.value();
    if (!rec.damage().empty()) core::logWarn(rec.damage());
    size_t written = 0;
    if (!o->png.empty()) {
      const std::filesystem::path dir(o->png);
      std::error_code ec;
      std::filesystem::create_directories(dir, ec);
      if (ec) return reportError(makeError(ErrorCode::BadInput, o->png + ": cannot create folder (" + ec.message() + ")"));
      core::Frame frame;
      for (size_t i = 0; i < rec.frames().size(); ++i) {
        if (auto st = rec.readFrame(i, frame); !st) return reportError(st.error());
        char name[32];
        std::snprintf(name, sizeof name, "frame_%06zu.png", i);
        if (auto st = vision::saveFrame((dir / name).string(), frame); !st) return reportError(st.error());
        ++written;
      }
      if (auto st = writeTables(rec, dir); !st) return reportError(st.error());
    }
    if (!o->video.empty())
      if (auto st = writeVideo(rec, o->video); !st) return reportError(st.error());
    if (!o->hashes.empty())
      if (auto st = writeHashes(o->input, o->hashes); !st) return reportError(st.error());
    std::printf("exported %zu frames, %zu key events, %zu percepts from %s%s%s%s%s\n", rec.frames().size(),
                rec.keys().size(), rec.percepts().size(), o->input.c_str(), written ? " to " : "",
                written ? o->png.c_str() : "", o->video.empty() ? "" : " and ", o->video.c_str());
    return 0;
  }});
}

}  // namespace saccade::host
