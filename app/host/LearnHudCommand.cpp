// `saccade learn-hud --game rooftop -o assets/rooftop/hud_font.txt`: learns the HUD glyph templates
// that `saccade live` reads the distance with (vision/HudReader.h). A training tool, so it may use
// the reference game: it renders frames of random-policy games (deaths included, so game-over frames
// too), labels the HUD's components with the true "<distance>m" text, and averages each character's
// grid features; the region is the box the labelled glyphs occupied, widened for longer numbers.
// Then it checks the learned font by reading fresh frames of other seeds against the truth.
#include <algorithm>
#include <array>
#include <cstdio>
#include <string>

#include "core/FileIO.h"
#include "host/Command.h"
#include "rooftop/RooftopBaselines.h"
#include "rooftop/RooftopGame.h"
#include "vision/HudReader.h"

namespace saccade::host {

namespace {

struct LearnHudOptions {
  std::string game = "rooftop", output;
  int games = 12, every = 9;
  uint64_t seed = 1;
};

// Calls visit(frame, distanceM) for every `every`-th tick of `games` random-policy games from `seed`,
// up to two seconds into each game-over screen.
template <class Visit>
void renderLabelled(uint64_t seed, int games, int every, Visit visit) {
  using namespace games::rooftop;
  core::Frame frame;
  frame.width = games::kFrameWidth;
  frame.height = games::kFrameHeight;
  frame.rgba.resize(games::kFrameBytes);
  RooftopGame game;
  RandomPolicy policy;
  for (int g = 0; g < games; ++g) {
    game.reset(seed + static_cast<uint64_t>(g));
    policy.reset(seed + static_cast<uint64_t>(g));
    for (int64_t tick = 0; tick < 60 * 120; ++tick) {
      game.step(policy.act(game.world()));
      if (game.world().dead() && game.world().runner().deadTime > 2.0) break;
      if (tick % every) continue;
      game.render(frame.rgba);
      visit(frame, game.world().distanceM());
    }
  }
}

int runLearnHud(const LearnHudOptions& o) {
  if (o.game != "rooftop")
    return reportError(core::makeError(core::ErrorCode::Usage, "learn-hud: --game must be rooftop (the one reference game)"));
  vision::HudFont font;
  font.game = o.game;
  font.region[0] = 0.5f; font.region[1] = 0.0f; font.region[2] = 1.0f; font.region[3] = 0.25f;  // search box for training
  struct Acc { std::array<double, vision::kHudGridW * vision::kHudGridH> cells{}; double aspect = 0; int n = 0; };
  std::array<Acc, 128> acc{};
  int frames = 0, labelled = 0;
  float bx0 = 1, by0 = 1, bx1 = 0, by1 = 0, glyphW = 0;
  renderLabelled(o.seed, o.games, o.every, [&](const core::Frame& frame, int distanceM) {
    ++frames;
    const std::string label = std::to_string(distanceM) + "m";
    // The HUD line: the components on the top text line (the game-over band lies lower).
    auto comps = vision::hudComponents(frame, font);
    if (comps.empty()) return;
    const int top = std::min_element(comps.begin(), comps.end(), [](auto& a, auto& b) { return a.y0 < b.y0; })->y0;
    std::erase_if(comps, [&](const vision::HudComponent& c) { return c.y0 > top + 20; });
    if (comps.size() != label.size()) return;  // a speck or a merged glyph: not a clean sample
    ++labelled;
    for (size_t i = 0; i < comps.size(); ++i) {
      Acc& a = acc[static_cast<unsigned char>(label[i])];
      for (size_t k = 0; k < a.cells.size(); ++k) a.cells[k] += comps[i].cells[k];
      a.aspect += comps[i].aspect;
      ++a.n;
      bx0 = std::min(bx0, static_cast<float>(comps[i].x0) / static_cast<float>(frame.width));
      by0 = std::min(by0, static_cast<float>(comps[i].y0) / static_cast<float>(frame.height));
      bx1 = std::max(bx1, static_cast<float>(comps[i].x1 + 1) / static_cast<float>(frame.width));
      by1 = std::max(by1, static_cast<float>(comps[i].y1 + 1) / static_cast<float>(frame.height));
      glyphW = std::max(glyphW, static_cast<float>(comps[i].x1 - comps[i].x0 + 1) / static_cast<float>(frame.width));
    }
  });
  for (char c : std::string("0123456789m")) {
    const Acc& a = acc[static_cast<unsigned char>(c)];
    if (a.n == 0)
      return reportError(core::makeError(core::ErrorCode::Runtime, std::string("learn-hud: no sample of '") + c +
                                                                       "' in " + std::to_string(frames) + " frames: play more games (--games)"));
    vision::HudGlyph g;
    g.c = c;
    g.samples = a.n;
    g.aspect = static_cast<float>(a.aspect / a.n);
    for (size_t k = 0; k < a.cells.size(); ++k) g.cells[k] = static_cast<float>(a.cells[k] / a.n);
    font.glyphs.push_back(g);
  }
  // Region: the glyph box seen, one glyph height of margin, and room for 8 more digits to the left.
  const float marginY = by1 - by0;
  font.region[0] = std::max(0.0f, bx0 - 8 * 1.2f * glyphW);
  font.region[1] = std::max(0.0f, by0 - marginY);
  font.region[2] = std::min(1.0f, bx1 + 2 * glyphW);
  font.region[3] = std::min(1.0f, by1 + marginY);

  // Check on other seeds: every reading must equal the truth.
  int checked = 0, right = 0, unread = 0;
  renderLabelled(o.seed + 1000, 4, 13, [&](const core::Frame& frame, int distanceM) {
    ++checked;
    const auto got = vision::readHudNumber(frame, font);
    if (!got) ++unread;
    else if (*got == distanceM) ++right;
  });
  if (auto st = core::writeFileAtomic(o.output, font.toText(), "HUD font file"); !st) return reportError(st.error());
  std::printf("learn-hud: %d frames rendered, %d labelled, %zu glyphs; check on 4 other games: %d/%d read right, %d unread\n",
              frames, labelled, font.glyphs.size(), right, checked, unread);
  std::printf("wrote %s\n", o.output.c_str());
  return right == checked ? 0 : 1;
}

}  // namespace

void addLearnHudCommand(CLI::App& root, CommandList& out) {
  auto o = std::make_shared<LearnHudOptions>();
  auto* cmd = root.add_subcommand("learn-hud", "Learn the HUD digit templates `live` reads the distance with");
  cmd->add_option("--game", o->game, "Reference game to render (rooftop)")->capture_default_str();
  cmd->add_option("-o,--output", o->output, "Font file to write (e.g. assets/rooftop/hud_font.txt)")->required();
  cmd->add_option("--games", o->games, "Random-policy games to render")->capture_default_str()->check(CLI::Range(1, 1000));
  cmd->add_option("--every", o->every, "Use every N-th game tick")->capture_default_str()->check(CLI::Range(1, 600));
  cmd->add_option("--seed", o->seed, "First game seed")->capture_default_str();
  out.push_back({cmd, [o]() -> int { return runLearnHud(*o); }});
}

}  // namespace saccade::host
