// ScreenDetector on real rendered rooftop frames (RooftopGame renders the game-over band and the
// pause overlay): playing, game-over and pause frames are classified; GameStats per game.
// Ground truth is used here only to drive and label the game.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/Rng.h"
#include "rooftop/RooftopGame.h"
#include "sdk/ScreenDetector.h"

using namespace saccade::agent::sdk;
using saccade::games::GameKeys;
using saccade::games::kFrameBytes;
using saccade::games::kFrameHeight;
using saccade::games::kFrameWidth;
using saccade::games::rooftop::RooftopGame;

namespace {
ScreenState classify(RooftopGame& g, std::vector<uint8_t>& px, const ScreenDetectorParams& p, ScreenCounts* out = nullptr) {
  g.render(px);
  const ScreenCounts c = countScreen(px.data(), kFrameWidth, kFrameHeight, p);
  if (out) *out = c;
  return classifyScreen(c, p);
}
}  // namespace

TEST_CASE("playing, game-over and pause frames of the rooftop game are told apart") {
  const ScreenDetectorParams p;
  std::vector<uint8_t> px(kFrameBytes);
  int playing = 0, over = 0, paused = 0, wrong = 0;
  double maxPlayWhite = 0, minOverWhite = 1, minPausePale = 1, maxPlayPale = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    RooftopGame g;
    g.reset(seed);
    // Run without jumping until the game-over band shows (every run dies at the first gap/wall).
    for (int i = 0; i < 60 * 60 && !g.gameOverShown(); ++i) {
      g.step(GameKeys{});
      if (i % 7 == 0) {
        ScreenCounts c;
        const ScreenState s = classify(g, px, p, &c);
        ++playing;
        wrong += s != ScreenState::Playing;
        maxPlayWhite = std::max(maxPlayWhite, c.whiteFraction());
        maxPlayPale = std::max(maxPlayPale, c.paleFraction());
      }
      if (i == 100 + static_cast<int>(seed) * 10) {  // pause for a few frames mid-run
        g.step(GameKeys{false, true});
        g.step(GameKeys{});
        REQUIRE(g.paused());
        ScreenCounts c;
        const ScreenState s = classify(g, px, p, &c);
        ++paused;
        wrong += s != ScreenState::Paused;
        minPausePale = std::min(minPausePale, c.paleFraction());
        g.step(GameKeys{false, true});
        g.step(GameKeys{});
        REQUIRE_FALSE(g.paused());
      }
    }
    REQUIRE(g.gameOverShown());
    for (int i = 0; i < 10; ++i) {
      ScreenCounts c;
      const ScreenState s = classify(g, px, p, &c);
      ++over;
      wrong += s != ScreenState::GameOver;
      minOverWhite = std::min(minOverWhite, c.whiteFraction());
      g.step(GameKeys{});
    }
  }
  MESSAGE("frames: " << playing << " playing, " << over << " game over, " << paused << " paused; white fraction: playing max "
                     << maxPlayWhite << ", game over min " << minOverWhite << "; pale fraction: playing max " << maxPlayPale
                     << ", paused min " << minPausePale);
  CHECK(playing > 100);
  CHECK(wrong == 0);
}

TEST_CASE("thresholds are fractions: every row and every 2nd row classify as the default (every 4th) does") {
  ScreenDetectorParams p;
  std::vector<uint8_t> px(kFrameBytes);
  RooftopGame g;
  g.reset(5);
  for (int i = 0; i < 60 * 60 && !g.gameOverShown(); ++i) g.step(GameKeys{});
  for (int step : {1, 2}) {
    p.step = step;
    ScreenCounts c;
    CHECK(std::string(toString(classify(g, px, p, &c))) == "game-over");
    CHECK(c.area == static_cast<uint64_t>(kFrameWidth) * static_cast<uint64_t>((kFrameHeight + step - 1) / step));
  }
}

TEST_CASE("GameStatsTracker: one record per game, opened on play and closed on the first game-over frame") {
  GameStatsTracker t;
  int64_t now = 0;
  auto frame = [&](ScreenState s) { now += 12'000'000; return t.onFrame(now, s); };
  CHECK_FALSE(frame(ScreenState::GameOver));  // no game yet
  for (int i = 0; i < 100; ++i) CHECK_FALSE(frame(ScreenState::Playing));
  t.onJump(0.2);
  t.onJump(0.3);
  CHECK_FALSE(frame(ScreenState::Paused));
  CHECK(frame(ScreenState::GameOver));
  CHECK_FALSE(frame(ScreenState::GameOver));  // still on the screen: no second record
  for (int i = 0; i < 10; ++i) frame(ScreenState::Playing);
  CHECK(frame(ScreenState::GameOver));
  REQUIRE(t.finished().size() == 2);
  const GameStats& g0 = t.finished()[0];
  CHECK(g0.frames == 100);
  CHECK(g0.pausedFrames == 1);
  CHECK(g0.jumps == 2);
  CHECK(g0.meanPressS() == doctest::Approx(0.25));
  CHECK(g0.durationS() == doctest::Approx(1.212));
  CHECK(t.finished()[1].index == 1);
  CHECK(t.finished()[1].frames == 10);
  CHECK(g0.summary().find("2 jumps") != std::string::npos);
}

TEST_CASE("from a percept: the frame when attached, else the host's white count") {
  const ScreenDetectorParams p;
  std::vector<uint8_t> px(kFrameBytes);
  RooftopGame g;
  g.reset(2);
  for (int i = 0; i < 60 * 60 && !g.gameOverShown(); ++i) g.step(GameKeys{});
  g.render(px);
  saccade_percept per{};
  per.frame_width = kFrameWidth;
  per.frame_height = kFrameHeight;
  per.frame_rgba = px.data();
  const ScreenCounts full = countPercept(per, p);
  CHECK(full.colour);
  CHECK(std::string(toString(classifyScreen(full, p))) == "game-over");
  per.frame_rgba = nullptr;
  ScreenDetectorParams everyRow = p;  // the host counts the whole frame
  everyRow.step = 1;
  per.white_pixels = static_cast<uint32_t>(countScreen(px.data(), kFrameWidth, kFrameHeight, everyRow).white);
  const ScreenCounts whiteOnly = countPercept(per, p);
  CHECK_FALSE(whiteOnly.colour);
  CHECK(std::string(toString(classifyScreen(whiteOnly, p))) == "game-over");
  per.white_pixels = 10;
  CHECK(std::string(toString(classifyScreen(countPercept(per, p), p))) == "playing");
}

TEST_CASE("countScreen (vectorised) counts exactly what a per-pixel loop counts over the rows it samples") {
  // Pixels around each threshold (levels, band +- tolerance) and random ones; widths that are not
  // multiples of the 4-pixel vector; several parameter sets, tolerance and levels at the extremes;
  // every row (step 1) and every 3rd row.
  saccade::core::Rng rng(20261214);
  const int widths[] = {1, 3, 4, 7, 13, 960};
  std::vector<ScreenDetectorParams> sets(5);
  for (auto& p : sets) p.step = 1;
  sets[4].step = 3;
  sets[1].whiteLevel = 0; sets[1].paleLevel = 255; sets[1].bandTolerance = 0;
  sets[2].bandTolerance = 255; sets[2].bandRgb = 0xff00ff;
  sets[3].whiteLevel = 200; sets[3].paleLevel = 1; sets[3].bandRgb = 0x000000; sets[3].bandTolerance = 3;
  for (const auto& p : sets)
    for (int w : widths) {
      const int h = 5;
      std::vector<uint8_t> px(static_cast<size_t>(w) * h * 4);
      const int band[3] = {static_cast<int>((p.bandRgb >> 16) & 0xff), static_cast<int>((p.bandRgb >> 8) & 0xff),
                           static_cast<int>(p.bandRgb & 0xff)};
      for (size_t i = 0; i < px.size(); ++i) {
        const int ch = static_cast<int>(i % 4);
        const int kind = static_cast<int>(rng.uniformInt(0, 3));
        int v = static_cast<int>(rng.uniformInt(0, 255));
        if (ch < 3 && kind == 0) v = band[ch] + static_cast<int>(rng.uniformInt(-p.bandTolerance - 1, p.bandTolerance + 1));
        if (ch < 3 && kind == 1) v = p.whiteLevel + static_cast<int>(rng.uniformInt(-1, 1));
        px[i] = static_cast<uint8_t>(std::clamp(v, 0, 255));
      }
      ScreenCounts ref;
      for (size_t i = 0; i < px.size(); i += 4) {
        if ((i / 4 / static_cast<size_t>(w)) % static_cast<size_t>(p.step) != 0) continue;
        const int r = px[i], g = px[i + 1], b = px[i + 2], lo = std::min({r, g, b});
        ++ref.area;
        ref.white += lo >= p.whiteLevel;
        ref.pale += lo >= p.paleLevel;
        ref.band += std::abs(r - band[0]) <= p.bandTolerance && std::abs(g - band[1]) <= p.bandTolerance &&
                    std::abs(b - band[2]) <= p.bandTolerance;
      }
      const ScreenCounts c = countScreen(px.data(), w, h, p);
      CAPTURE(w);
      CAPTURE(p.step);
      CAPTURE(p.bandTolerance);
      CHECK(c.area == ref.area);
      CHECK(c.white == ref.white);
      CHECK(c.pale == ref.pale);
      CHECK(c.band == ref.band);
    }
}

TEST_CASE("GameStatsTracker: closeGame() ends a game the host restarted without a game-over screen") {
  GameStatsTracker t;
  for (int i = 0; i < 7; ++i) t.onFrame(i * 1'000'000, ScreenState::Playing);
  t.onJump(0.1);
  t.closeGame();
  t.closeGame();  // nothing open: no empty record
  for (int i = 0; i < 4; ++i) t.onFrame((10 + i) * 1'000'000, ScreenState::Playing);
  t.onFrame(20'000'000, ScreenState::GameOver);
  REQUIRE(t.finished().size() == 2);
  CHECK_FALSE(t.finished()[0].finished);
  CHECK(t.finished()[0].frames == 7);
  CHECK(t.finished()[0].jumps == 1);
  CHECK(t.finished()[1].finished);
  CHECK(t.finished()[1].index == 1);
  CHECK(t.finished()[1].frames == 4);
  CHECK(t.finished()[1].jumps == 0);
}

namespace {
int64_t frameWhite(const std::vector<uint8_t>& px) {  // saccade_percept::white_pixels's rule, whole frame
  int64_t n = 0;
  for (size_t i = 0; i < px.size(); i += 4) n += px[i] >= 250 && px[i + 1] >= 250 && px[i + 2] >= 250;
  return n;
}
}  // namespace

TEST_CASE("detectScreen (early exit on the host's white count) gives classifyScreen(countScreen(...))'s state") {
  std::vector<uint8_t> px(kFrameBytes);
  std::vector<ScreenDetectorParams> sets(3);
  sets[1].step = 1;
  sets[2].whiteLevel = 200;  // below the white count's level: the count bounds nothing, every row is counted
  int states[3] = {0, 0, 0};
  auto check = [&](const ScreenDetectorParams& p) {
    const ScreenState want = classifyScreen(countScreen(px.data(), kFrameWidth, kFrameHeight, p), p);
    CHECK(std::string(toString(detectScreen(px.data(), kFrameWidth, kFrameHeight, p, frameWhite(px)))) == toString(want));
    CHECK(std::string(toString(detectScreen(px.data(), kFrameWidth, kFrameHeight, p))) == toString(want));
    ++states[static_cast<int>(want)];
  };
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    RooftopGame g;
    g.reset(seed);
    for (int i = 0; i < 60 * 60 && !g.gameOverShown(); ++i) {
      g.step(GameKeys{});
      if (i % 11 == 0 || i == 150) {
        if (i == 150) {  // a paused frame, then on (the pause key toggles on its press)
          g.step(GameKeys{false, true});
          g.step(GameKeys{});
          REQUIRE(g.paused());
        }
        g.render(px);
        for (const auto& p : sets) check(p);
        if (i == 150) {
          g.step(GameKeys{false, true});
          g.step(GameKeys{});
          REQUIRE_FALSE(g.paused());
        }
      }
    }
    for (int i = 0; i < 5; ++i, g.step(GameKeys{})) {
      g.render(px);
      for (const auto& p : sets) check(p);
    }
  }
  // Synthetic frames around the pause threshold (3% of the sampled rows): pale everywhere but the
  // top `dark` rows, which the count from the bottom reaches last, and a little white text.
  for (int dark = 0; dark <= 24; dark += 2) {
    for (size_t i = 0; i < px.size(); i += 4) {
      const size_t row = i / 4 / static_cast<size_t>(kFrameWidth), col = i / 4 % static_cast<size_t>(kFrameWidth);
      const uint8_t v = row < static_cast<size_t>(dark) ? 20 : row == 100 && col < 300 ? 255 : 160;  // 300 white px: no game over
      px[i] = px[i + 1] = px[i + 2] = v;
      px[i + 3] = 255;
    }
    for (const auto& p : sets) check(p);
  }
  MESSAGE("states: " << states[0] << " playing, " << states[1] << " game over, " << states[2] << " paused");
  CHECK(states[0] > 50);
  CHECK(states[1] > 5);
  CHECK(states[2] > 5);
}
