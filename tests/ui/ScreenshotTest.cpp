// End-to-end under Xvfb: `saccade --screenshot OUT.png --frames 120` starts, runs 120 frames and
// writes a screenshot that is not blank and has overlay colours near the runner's true position
// (the truth box in window coordinates comes from OUT.json, written by the same run); a .srec opened
// on the command line lands on the asked frame with the recorded pixels; a live `saccade-game` window
// played with --window shows the game's frame in the Frame view.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "core/Bytes.h"
#include "record/RecordingReader.h"
#include "rooftop/RooftopGame.h"
#include "vision/ImageFile.h"

using namespace saccade;

namespace {
nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  REQUIRE_MESSAGE(in, path);
  return nlohmann::json::parse(in);
}
}  // namespace

TEST_CASE("debugger: 120 frames under Xvfb, screenshot with overlays at the runner") {
  const std::string dir = SACCADE_BINARY_DIR "/tests/ui";
  std::filesystem::create_directories(dir);
  const std::string png = dir + "/shot.png", json = dir + "/shot.json";
  std::filesystem::remove(png);
  const std::string cmd = "XVFB_SCREEN=1600x900x24 " SACCADE_SOURCE_DIR "/tests/cli/xvfb.sh " SACCADE_BINARY_DIR "/saccade --screenshot " + png +
                          " --frames 120 --backend cpu --seed 2 --set vision.width=512 --set vision.height=128 > " + dir + "/shot.log 2>&1";
  REQUIRE_MESSAGE(std::system(cmd.c_str()) == 0, "see " << dir << "/shot.log");
  auto f = vision::loadFrame(png);
  REQUIRE(f.ok());
  CHECK(f->width == 1600);
  CHECK(f->height == 900);
  // Not blank: many distinct colours, and bright and dark pixels.
  std::set<uint32_t> colours;
  for (size_t i = 0; i < f->rgba.size(); i += 4 * 7)
    colours.insert(uint32_t{f->rgba[i]} << 16 | uint32_t{f->rgba[i + 1]} << 8 | f->rgba[i + 2]);
  CHECK(colours.size() > 200);
  std::ifstream in(json);
  REQUIRE(in);
  const auto j = nlohmann::json::parse(in);
  REQUIRE(j["truth_valid"].get<bool>());
  CHECK(j["processed_frames"].get<int>() > 10);
  const auto box = j["runner_window_box"];
  const float bx = box[0], by = box[1], bw = box[2], bh = box[3];
  // Overlay colours near the runner: the vision objects (ui/Widgets.h classColor), the gaze cyan, and
  // the rooftop agent's own runner mark (agent/rooftop/RooftopAgent.cpp kGreen). The screenshot's
  // frame depends on the wall clock (the game runs at 60 Hz real time), and the vision pipeline misses
  // the runner on some frames (seed 2, frames ~230-245), so the agent's mark is what makes this a
  // check of overlay placement rather than of one frame's detection.
  const uint8_t palette[][3] = {{40, 230, 60}, {40, 120, 255}, {255, 40, 40}, {255, 220, 0}, {0, 255, 255}, {48, 224, 48}};
  int hits = 0;
  const int margin = 48;
  for (int y = static_cast<int>(by) - margin; y < static_cast<int>(by + bh) + margin; ++y)
    for (int x = static_cast<int>(bx) - margin; x < static_cast<int>(bx + bw) + margin; ++x) {
      if (x < 0 || y < 0 || x >= f->width || y >= f->height) continue;
      const uint8_t* p = &f->rgba[(static_cast<size_t>(y) * static_cast<size_t>(f->width) + static_cast<size_t>(x)) * 4];
      for (const auto& c : palette)
        if (std::abs(p[0] - c[0]) <= 6 && std::abs(p[1] - c[1]) <= 6 && std::abs(p[2] - c[2]) <= 6) { ++hits; break; }
    }
  INFO("runner box in window px: " << bx << "," << by << " " << bw << "x" << bh);
  CHECK(hits >= 20);
  CHECK(j["ui_ms_mean"].get<double>() > 0);
}

TEST_CASE("debugger: --recording FILE.srec --seek K shows exactly the recording's frame K") {
  const std::string dir = SACCADE_BINARY_DIR "/tests/ui";
  std::filesystem::create_directories(dir);
  const std::string rec = dir + "/seek.srec", png = dir + "/seek.png";
  const std::string dump = SACCADE_BINARY_DIR "/saccade dump-frames --frames 40 --seed 4 -o " + rec + " > " + dir + "/seek.log 2>&1";
  REQUIRE(std::system(dump.c_str()) == 0);
  const std::string cmd = SACCADE_SOURCE_DIR "/tests/cli/xvfb.sh " SACCADE_BINARY_DIR "/saccade --recording " + rec +
                          " --seek 23 --screenshot " + png +
                          " --frames 6 --backend cpu --set vision.width=512 --set vision.height=128 >> " + dir + "/seek.log 2>&1";
  REQUIRE_MESSAGE(std::system(cmd.c_str()) == 0, "see " << dir << "/seek.log");
  const auto j = readJson(dir + "/seek.json");
  CHECK(j["source_kind"] == "recording");
  CHECK(j["source_index"].get<int64_t>() == 23);
  CHECK(j["frame_index"].get<int64_t>() == 23);
  auto reader = record::RecordingReader::open(rec);
  REQUIRE(reader.ok());
  core::Frame f;
  REQUIRE(reader.value()->readFrame(23, f).ok());
  CHECK(j["frame_fnv1a32"].get<uint32_t>() == core::fnv1a32(f.rgba.data(), f.rgba.size()));
  REQUIRE(reader.value()->readFrame(22, f).ok());
  CHECK(j["frame_fnv1a32"].get<uint32_t>() != core::fnv1a32(f.rgba.data(), f.rgba.size()));
  CHECK(j["truth_valid"].get<bool>());  // dump-frames records the truth with each frame
}

TEST_CASE("debugger: a missing recording is one error line and exit 2") {
  const std::string dir = SACCADE_BINARY_DIR "/tests/ui";
  std::filesystem::create_directories(dir);
  const std::string log = dir + "/missing.log";
  const std::string cmd = SACCADE_SOURCE_DIR "/tests/cli/xvfb.sh " SACCADE_BINARY_DIR
                          "/saccade --recording /nonexistent.srec --screenshot " + dir + "/missing.png --backend cpu > " + log + " 2>&1";
  const int rc = std::system(cmd.c_str());
  CHECK(WEXITSTATUS(rc) == 2);
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text.find("saccade: error: /nonexistent.srec: cannot open recording") != std::string::npos);
}

TEST_CASE("debugger: --window plays a live saccade-game window and shows its frame") {
  const std::string dir = SACCADE_BINARY_DIR "/tests/ui";
  std::filesystem::create_directories(dir);
  const std::string png = dir + "/window.png";
  std::filesystem::remove(png);
  const std::string cmd = "XVFB_SCREEN=1600x1240x24 " SACCADE_SOURCE_DIR "/tests/cli/xvfb.sh " SACCADE_SOURCE_DIR
                          "/tests/ui/with_game.sh " SACCADE_BINARY_DIR "/saccade-game " SACCADE_BINARY_DIR
                          "/saccade --window 'Saccade rooftop' --screenshot " + png +
                          " --frames 30 --backend cpu --set vision.width=512 --set vision.height=128 > " + dir + "/window.log 2>&1";
  REQUIRE_MESSAGE(std::system(cmd.c_str()) == 0, "see " << dir << "/window.log");
  const auto j = readJson(dir + "/window.json");
  CHECK(j["source_kind"] == "window");
  CHECK(j["source"].get<std::string>().find("Saccade rooftop") != std::string::npos);
  CHECK(j["processed_frames"].get<int>() >= 5);
  CHECK(j["frame_index"].get<int64_t>() > 0);
  // The game took the focus when mapped and the debugger did not take it: the autopilot engaged.
  CHECK(j["autopilot"] == "on");
  REQUIRE(j.contains("image_box"));
  const auto box = j["image_box"];
  const int bx = static_cast<int>(box[0].get<float>()), by = static_cast<int>(box[1].get<float>());
  const int bw = static_cast<int>(box[2].get<float>()), bh = static_cast<int>(box[3].get<float>());
  CHECK(bw == games::kFrameWidth);  // zoom 1: the captured 960x320 window, pixel for pixel
  CHECK(bh == games::kFrameHeight);
  // The game's palette ("nearly monochrome"): every colour of a few hundred rendered frames.
  std::set<uint32_t> palette;
  games::rooftop::RooftopGame game;
  game.reset(1);
  std::vector<uint8_t> rgba(games::kFrameBytes);
  for (int i = 0; i < 600; ++i) {
    game.step(games::GameKeys{i % 50 < 12, false});
    if (i % 5) continue;
    game.render(rgba);
    for (size_t k = 0; k < rgba.size(); k += 4) palette.insert(uint32_t{rgba[k]} << 16 | uint32_t{rgba[k + 1]} << 8 | rgba[k + 2]);
  }
  auto shot = vision::loadFrame(png);
  REQUIRE(shot.ok());
  int inPalette = 0, total = 0;
  for (int y = by; y < by + bh && y < shot->height; ++y)
    for (int x = bx; x < bx + bw && x < shot->width; ++x) {
      const uint8_t* p = &shot->rgba[(static_cast<size_t>(y) * static_cast<size_t>(shot->width) + static_cast<size_t>(x)) * 4];
      ++total;
      inPalette += palette.count(uint32_t{p[0]} << 16 | uint32_t{p[1]} << 8 | p[2]) ? 1 : 0;
    }
  INFO("palette " << palette.size() << " colours; " << inPalette << " of " << total << " frame-view pixels in it");
  REQUIRE(total > 100000);
  CHECK(inPalette > total * 6 / 10);  // the overlays cover the rest
}
