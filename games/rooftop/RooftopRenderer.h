// rooftop software renderer: draws the 480x160 logical screen (sky, parallax layers, buildings,
// specials, crates, clutter, birds, runner, particles, foreground girders, HUD, game-over band, pause
// overlay) and scales it 2x into a caller-owned 960x320 RGBA8 buffer. Nearly monochrome on purpose.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "rooftop/RooftopFx.h"
#include "rooftop/RooftopWorld.h"

namespace saccade::games::rooftop {

// Distractor families; all on by default. Switching one off never changes the level or physics.
struct RenderOptions {
  bool mothership = true;
  bool smoke = true;
  bool robots = true;
  bool farSkyline = true;
  bool midSkyline = true;
  bool jets = true;
  bool girders = true;   // foreground bars
  bool clutter = true;   // roof clutter
  bool birds = true;
  bool shards = true;    // glass shards
  bool debris = true;    // bomb/collapse/crate debris and dust
  bool shake = true;     // vertical screen shake
  static RenderOptions none() {
    return RenderOptions{false, false, false, false, false, false, false, false, false, false, false, false};
  }
};

struct Overlay {
  bool gameOver = false;
  bool paused = false;
};

class RooftopRenderer {
 public:
  RooftopRenderer();
  // out: 960*320*4 bytes, row-major RGBA8.
  void render(const RooftopWorld& world, const RooftopFx& fx, const RenderOptions& options,
              const Overlay& overlay, std::span<uint8_t> out);
  // The logical 480x160 image of the last render (packed RGBA8, one uint32 per pixel).
  const std::vector<uint32_t>& logical() const { return m_px; }

 private:
  struct Sprite {
    int w = 0, h = 0;
    std::vector<uint8_t> mask;  // 0 = transparent, else palette shade index
  };
  void buildSprites();
  void fill(int x, int y, int w, int h, uint32_t c);
  void blendFill(int x, int y, int w, int h, uint32_t c, int alpha256);
  void put(int x, int y, uint32_t c);
  void line(int x0, int y0, int x1, int y1, uint32_t c);
  void sprite(const Sprite& s, int x, int y, const uint32_t* shades, bool flip = false);
  void text(const char* s, int x, int y, int scale, uint32_t c);
  int textWidth(const char* s, int scale) const;

  void drawSky(const RooftopWorld& w, const RooftopFx& fx, const RenderOptions& o);
  void drawSkyline(double camX, double camY, double fx, double fy, int baseY, int seg, int minH,
                   int maxH, uint32_t c, uint64_t salt);
  void drawBuilding(const Building& b, int slot, const RooftopFx& fx, const RenderOptions& o);
  void drawClutter(const Building& b);
  void drawCrate(const Crate& c);
  void drawRunner(const Runner& r);
  void drawGirders(double camX);
  void drawHud(const RooftopWorld& w, const Overlay& ov);

  std::vector<uint32_t> m_px;  // 480x160 logical pixels
  double m_ox = 0, m_oy = 0;   // world px of the screen's top-left (camera + shake)
  std::array<Sprite, 19> m_runner;  // 0..15 run cycle, 16 jump, 17 fall, 18 stumble
};

}  // namespace saccade::games::rooftop
