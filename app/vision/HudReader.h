// HudReader: reads the game's on-screen number (the rooftop HUD's "1234m", top right) from the
// pixels of a frame, for live play where the screen is all a real game offers (thesis 3.4.4:
// connected components + a small classifier on the digits). Frame -> white-pixel mask inside the
// HUD region -> 8-connected components -> each component resampled to a 5x7 grid -> nearest learned
// glyph template -> the rightmost run of digits followed by the unit glyph 'm'.
// The templates (HudFont) are learned offline from labelled frames (`saccade learn-hud`, which renders
// the reference game); this file sees pixels and the font file only, never a game header.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/Frame.h"
#include "core/Result.h"

namespace saccade::vision {

inline constexpr int kHudGridW = 5, kHudGridH = 7;  // glyph cells, as the 5x7 bitmap fonts of the games

// One white connected component in frame px, and its shape features.
struct HudComponent {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // inclusive bounding box, frame px
  int pixels = 0;
  float cells[kHudGridW * kHudGridH] = {};  // fraction of each grid cell that is white, [0,1]
  float aspect = 0;                         // width / height
};

struct HudGlyph {
  char c = '?';
  float cells[kHudGridW * kHudGridH] = {};
  float aspect = 0;
  int samples = 0;  // training components averaged into it
};

struct HudFont {
  std::string game;
  float region[4] = {0.5f, 0.0f, 1.0f, 0.15f};  // x0, y0, x1, y1 as fractions of the frame size
  int threshold = 250;                          // a pixel is text when R, G and B are all >= this
  float maxDistance = 0.12f;                    // mean |cell difference| above which a component is no glyph
  std::vector<HudGlyph> glyphs;

  // Text format ("saccade-hud-font 1" ...); errors name the file and line.
  static core::Result<HudFont> parse(const std::string& text, const std::string& sourceName);
  static core::Result<HudFont> loadFile(const std::string& path);
  std::string toText() const;
};

// assets/<game>/hud_font.txt of the source tree.
std::string defaultHudFontPath(const std::string& game);

// The components of the font's region of `frame`, left to right (used by the reader and the learner).
std::vector<HudComponent> hudComponents(const core::Frame& frame, const HudFont& font);

// The best glyph for a component and its distance (mean |cell difference| + aspect difference).
struct HudMatch {
  char c = '?';
  float distance = 1e9f;
};
HudMatch classifyHudComponent(const HudComponent& comp, const HudFont& font);

// The number on the HUD ("1234m" -> 1234), or nothing when no digits followed by 'm' are found.
std::optional<int> readHudNumber(const core::Frame& frame, const HudFont& font);

}  // namespace saccade::vision
