// End-to-end under Xvfb: `saccade --screenshot OUT.png --frames 120` starts, runs 120 frames and
// writes a screenshot that is not blank and has overlay colours near the runner's true position
// (the truth box in window coordinates comes from OUT.json, written by the same run).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "vision/ImageFile.h"

using namespace saccade;

TEST_CASE("debugger: 120 frames under Xvfb, screenshot with overlays at the runner") {
  const std::string dir = SACCADE_BINARY_DIR "/tests/ui";
  std::filesystem::create_directories(dir);
  const std::string png = dir + "/shot.png", json = dir + "/shot.json";
  std::filesystem::remove(png);
  const std::string cmd = "xvfb-run -a -s '-screen 0 1600x900x24' " SACCADE_BINARY_DIR "/saccade --screenshot " + png +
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
  // Overlay colours (ui/Widgets.h classColor, the gaze cyan): count exact matches near the runner.
  const uint8_t palette[][3] = {{40, 230, 60}, {40, 120, 255}, {255, 40, 40}, {255, 220, 0}, {0, 255, 255}};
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
