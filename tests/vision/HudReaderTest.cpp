// HudReader (vision/HudReader.h): the shipped rooftop HUD font reads the distance of rendered game
// frames exactly (playing and game-over screens, seeds the font was not learned on), refuses frames
// without a HUD, and the font file format round-trips and rejects damage with the line.
#include <doctest/doctest.h>

#include <cstring>

#include "rooftop/RooftopBaselines.h"
#include "rooftop/RooftopGame.h"
#include "vision/HudReader.h"

using namespace saccade;

namespace {
vision::HudFont shippedFont() {
  auto font = vision::HudFont::loadFile(SACCADE_SOURCE_DIR "/assets/rooftop/hud_font.txt");
  REQUIRE_MESSAGE(font.ok(), (font.ok() ? "" : font.error().message));
  return font.value();
}
core::Frame gameFrame() {
  core::Frame f;
  f.width = games::kFrameWidth;
  f.height = games::kFrameHeight;
  f.rgba.resize(games::kFrameBytes);
  return f;
}
}  // namespace

TEST_CASE("HUD reader: the distance of random-policy games, read from pixels, equals the truth") {
  const auto font = shippedFont();
  games::rooftop::RooftopGame game;
  games::rooftop::RandomPolicy policy;
  core::Frame frame = gameFrame();
  int checked = 0, wrong = 0, gameOverFrames = 0;
  for (uint64_t seed = 501; seed < 505; ++seed) {  // not the learning seeds (1..12)
    game.reset(seed);
    policy.reset(seed);
    for (int tick = 0; tick < 60 * 90; ++tick) {
      game.step(policy.act(game.world()));
      if (game.world().dead() && game.world().runner().deadTime > 1.5) break;
      if (tick % 11) continue;
      game.render(frame.rgba);
      const auto got = vision::readHudNumber(frame, font);
      ++checked;
      gameOverFrames += game.gameOverShown() ? 1 : 0;
      if (!got || *got != game.world().distanceM()) {
        ++wrong;
        MESSAGE("seed ", seed, " tick ", tick, ": truth ", game.world().distanceM(), " m, read ", got ? *got : -1);
      }
    }
  }
  CHECK(checked > 200);
  CHECK(gameOverFrames > 0);
  CHECK(wrong == 0);
}

TEST_CASE("HUD reader: no number without a HUD, and a damaged font file is one clear error") {
  const auto font = shippedFont();
  core::Frame sky = gameFrame();
  for (size_t i = 0; i < sky.rgba.size(); i += 4) { sky.rgba[i] = 90; sky.rgba[i + 1] = 120; sky.rgba[i + 2] = 200; sky.rgba[i + 3] = 255; }
  CHECK_FALSE(vision::readHudNumber(sky, font).has_value());
  // A white blob where the HUD is: a component, but no glyph.
  for (int y = 10; y < 40; ++y)
    for (int x = 880; x < 940; ++x) std::memset(&sky.rgba[(static_cast<size_t>(y) * 960 + static_cast<size_t>(x)) * 4], 255, 4);
  CHECK_FALSE(vision::readHudNumber(sky, font).has_value());

  auto again = vision::HudFont::parse(font.toText(), "round-trip");
  REQUIRE(again.ok());
  CHECK(again->glyphs.size() == font.glyphs.size());
  CHECK(again->region[2] == doctest::Approx(font.region[2]).epsilon(1e-3));
  auto bad = vision::HudFont::parse("saccade-hud-font 1\nglyph 7 3 0.5 0.1 0.2\n", "bad.txt");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message == "bad.txt:2: glyph 7: expected 35 cell values");
  auto notFont = vision::HudFont::parse("hello\n", "x.txt");
  REQUIRE_FALSE(notFont.ok());
  CHECK(notFont.error().message == "x.txt:1: not a HUD font file (expected 'saccade-hud-font 1')");
  CHECK_FALSE(vision::HudFont::loadFile("/nonexistent/hud_font.txt").ok());
}
