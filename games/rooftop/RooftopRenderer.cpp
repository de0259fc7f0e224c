// rooftop software renderer: see RooftopRenderer.h. Coordinates: world px -> logical screen px by
// subtracting the camera (and the shake offset on y); the output is the logical image doubled.
// [SECTION] helpers  [SECTION] sprites  [SECTION] layers  [SECTION] HUD  [SECTION] render
#include "rooftop/RooftopRenderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "Game.h"

namespace saccade::games::rooftop {

namespace {

// [SECTION] helpers
constexpr uint32_t rgb(uint32_t hex) {  // 0xRRGGBB -> packed R,G,B,A bytes (little-endian)
  return ((hex >> 16) & 0xffu) | (((hex >> 8) & 0xffu) << 8) | ((hex & 0xffu) << 16) | 0xff000000u;
}
constexpr uint32_t kSky = rgb(0xb0b0bf);
constexpr uint32_t kMothership = rgb(0xa3a3b3);
constexpr uint32_t kMothershipDark = rgb(0x9a9aab);
constexpr uint32_t kSmoke = rgb(0xa5a5b3);
constexpr uint32_t kRobot = rgb(0x9999a7);
constexpr uint32_t kFarSkyline = rgb(0x868696);
constexpr uint32_t kMidSkyline = rgb(0x646a7d);
constexpr uint32_t kJet = rgb(0x585864);
constexpr uint32_t kContrail = rgb(0xc2c2ce);
constexpr uint32_t kBodies[3] = {rgb(0x4a4a56), rgb(0x50505a), rgb(0x45464f)};
constexpr uint32_t kWindowDark = rgb(0x3c3c46);
constexpr uint32_t kWindowLit = rgb(0x5d5d69);
constexpr uint32_t kRoofEdge = rgb(0x74747f);
constexpr uint32_t kInterior = rgb(0x2e2e37);
constexpr uint32_t kPillar = rgb(0x3a3a44);
constexpr uint32_t kGlass = rgb(0xeaeaf2);
constexpr uint32_t kCrack = rgb(0x2b2b33);
constexpr uint32_t kClutter = rgb(0x5c5c68);
constexpr uint32_t kClutterDark = rgb(0x3e3e48);
constexpr uint32_t kClutterLight = rgb(0x7a7a86);
constexpr uint32_t kCrane = rgb(0x3a3a44);
constexpr uint32_t kBomb = rgb(0x303039);
constexpr uint32_t kBombLight = rgb(0x6e6e7a);
constexpr uint32_t kCrateShades[3] = {rgb(0x6a6a76), rgb(0x4c4c58), rgb(0x8a8a96)};
constexpr uint32_t kRunnerShades[3] = {0, rgb(0x24242c), rgb(0x9c9ca8)};
constexpr uint32_t kBird = rgb(0x34343c);
constexpr uint32_t kShard = rgb(0xdcdce6);
constexpr uint32_t kDebris = rgb(0x42424c);
constexpr uint32_t kDust = rgb(0x8c8c98);
constexpr uint32_t kGirder = rgb(0x1d1d23);
constexpr uint32_t kWhite = rgb(0xffffff);
constexpr uint32_t kShadow = rgb(0x2a2a30);
constexpr uint32_t kBand = rgb(0x35353d);

uint64_t hash64(uint64_t x) {
  x ^= x >> 33; x *= 0xff51afd7ed558ccdull; x ^= x >> 33; x *= 0xc4ceb9fe1a85ec53ull; x ^= x >> 33;
  return x;
}
int ifloor(double v) { return static_cast<int>(std::floor(v)); }

// A tiny 5x7 bitmap font drawn for this project: each glyph is 7 rows of 5 bits (MSB = left).
struct Glyph { char c; uint8_t rows[7]; };
constexpr Glyph kFont[] = {
    {'0', {0x0e, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0e}}, {'1', {0x04, 0x0c, 0x04, 0x04, 0x04, 0x04, 0x0e}},
    {'2', {0x0e, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1f}}, {'3', {0x1e, 0x01, 0x01, 0x0e, 0x01, 0x01, 0x1e}},
    {'4', {0x02, 0x06, 0x0a, 0x12, 0x1f, 0x02, 0x02}}, {'5', {0x1f, 0x10, 0x1e, 0x01, 0x01, 0x11, 0x0e}},
    {'6', {0x06, 0x08, 0x10, 0x1e, 0x11, 0x11, 0x0e}}, {'7', {0x1f, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0e, 0x11, 0x11, 0x0e, 0x11, 0x11, 0x0e}}, {'9', {0x0e, 0x11, 0x11, 0x0f, 0x01, 0x02, 0x0c}},
    {'A', {0x0e, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11}}, {'B', {0x1e, 0x11, 0x11, 0x1e, 0x11, 0x11, 0x1e}},
    {'C', {0x0e, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0e}}, {'D', {0x1e, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1e}},
    {'E', {0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x1f}}, {'F', {0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x10}},
    {'G', {0x0e, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0f}}, {'H', {0x11, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11}},
    {'I', {0x0e, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0e}}, {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
    {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1f}}, {'M', {0x11, 0x1b, 0x15, 0x15, 0x11, 0x11, 0x11}},
    {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}}, {'O', {0x0e, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e}},
    {'P', {0x1e, 0x11, 0x11, 0x1e, 0x10, 0x10, 0x10}}, {'R', {0x1e, 0x11, 0x11, 0x1e, 0x14, 0x12, 0x11}},
    {'S', {0x0f, 0x10, 0x10, 0x0e, 0x01, 0x01, 0x1e}}, {'T', {0x1f, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e}}, {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0a, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0a}}, {'X', {0x11, 0x11, 0x0a, 0x04, 0x0a, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x0a, 0x04, 0x04, 0x04, 0x04}}, {'m', {0x00, 0x00, 0x1a, 0x15, 0x15, 0x15, 0x15}},
    {':', {0x00, 0x0c, 0x0c, 0x00, 0x0c, 0x0c, 0x00}}, {'-', {0x00, 0x00, 0x00, 0x1f, 0x00, 0x00, 0x00}},
};
const Glyph* glyph(char c) {
  for (const Glyph& g : kFont) if (g.c == c) return &g;
  return nullptr;
}

}  // namespace

// [SECTION] sprites
RooftopRenderer::RooftopRenderer() : m_px(static_cast<size_t>(kScreenW) * kScreenH, kSky) { buildSprites(); }

void RooftopRenderer::buildSprites() {
  constexpr double kPi = 3.14159265358979;
  struct Pose {
    double hipX, hipY, shX, shY, headX, headY;
    double thigh[2], shin[2], arm[2], fore[2];  // radians from straight down, + = forward
  };
  auto drawPose = [](Sprite& s, const Pose& p) {
    s.w = s.h = 24;
    s.mask.assign(24 * 24, 0);
    auto dot = [&](double x, double y, uint8_t v) {
      const int ix = ifloor(x), iy = ifloor(y);
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const int px = ix + dx, py = iy + dy;
          if (px >= 0 && px < 24 && py >= 0 && py < 24) s.mask[static_cast<size_t>(py * 24 + px)] = v;
        }
    };
    auto seg = [&](double x0, double y0, double x1, double y1, uint8_t v) {
      for (int i = 0; i <= 12; ++i) {
        const double t = i / 12.0;
        dot(x0 + (x1 - x0) * t, y0 + (y1 - y0) * t, v);
      }
    };
    auto limb = [&](double x, double y, double a, double b, double l1, double l2) {
      const double kx = x + l1 * std::sin(a), ky = y + l1 * std::cos(a);
      seg(x, y, kx, ky, 1);
      seg(kx, ky, kx + l2 * std::sin(b), ky + l2 * std::cos(b), 1);
    };
    limb(p.hipX, p.hipY, p.thigh[1], p.shin[1], 5, 5);  // far leg
    limb(p.shX, p.shY, p.arm[1], p.fore[1], 4, 3.5);    // far arm
    seg(p.hipX, p.hipY, p.shX, p.shY, 1);
    seg(p.hipX + 0.8, p.hipY, p.shX + 0.8, p.shY, 1);  // torso 3 px thick
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx)
        if (dx * dx + dy * dy <= 5) {
          const int px = ifloor(p.headX) + dx, py = ifloor(p.headY) + dy;
          if (px >= 0 && px < 24 && py >= 0 && py < 24) s.mask[static_cast<size_t>(py * 24 + px)] = 1;
        }
    seg(p.shX, p.shY + 1, p.shX + 1.5, p.shY + 4, 2);   // the tie: a light stripe
    limb(p.hipX, p.hipY, p.thigh[0], p.shin[0], 5, 5);  // near leg
    limb(p.shX, p.shY, p.arm[0], p.fore[0], 4, 3.5);    // near arm
  };
  for (int i = 0; i < 16; ++i) {
    const double ph = 2 * kPi * i / 16.0;
    Pose p{11, 13, 13, 7, 14.5, 3.5, {}, {}, {}, {}};
    for (int leg = 0; leg < 2; ++leg) {
      const double q = ph + leg * kPi;
      p.thigh[leg] = 0.85 * std::sin(q);
      p.shin[leg] = p.thigh[leg] - 0.25 - 1.1 * std::max(0.0, std::sin(q + 1.4));
      p.arm[leg] = -0.9 * std::sin(q);
      p.fore[leg] = p.arm[leg] + 1.3;
    }
    drawPose(m_runner[static_cast<size_t>(i)], p);
  }
  drawPose(m_runner[16], Pose{11, 12, 13, 6, 14.5, 2.5, {1.3, 0.9}, {-0.2, -0.6}, {2.2, 1.6}, {2.6, 2.0}});
  drawPose(m_runner[17], Pose{11, 13, 12.5, 7, 13.5, 3.5, {0.3, -0.3}, {-0.1, -0.5}, {2.7, 2.3}, {3.0, 2.6}});
  drawPose(m_runner[18], Pose{10, 14, 15.5, 10, 18, 7.5, {0.6, -0.5}, {-0.6, -1.2}, {1.6, 0.8}, {2.0, 1.4}});
}

void RooftopRenderer::fill(int x, int y, int w, int h, uint32_t c) {
  int x0 = std::max(x, 0), y0 = std::max(y, 0);
  const int x1 = std::min(x + w, kScreenW), y1 = std::min(y + h, kScreenH);
  if (x0 >= x1 || y0 >= y1) return;
  for (int yy = y0; yy < y1; ++yy)
    std::fill_n(m_px.data() + yy * kScreenW + x0, x1 - x0, c);
}

void RooftopRenderer::blendFill(int x, int y, int w, int h, uint32_t c, int a) {
  const int x0 = std::max(x, 0), y0 = std::max(y, 0);
  const int x1 = std::min(x + w, kScreenW), y1 = std::min(y + h, kScreenH);
  for (int yy = y0; yy < y1; ++yy)
    for (int xx = x0; xx < x1; ++xx) {
      uint32_t& p = m_px[static_cast<size_t>(yy * kScreenW + xx)];
      uint32_t out = 0xff000000u;
      for (int sh = 0; sh < 24; sh += 8) {
        const int d = static_cast<int>((p >> sh) & 0xffu), s = static_cast<int>((c >> sh) & 0xffu);
        out |= static_cast<uint32_t>(d + (((s - d) * a) >> 8)) << sh;
      }
      p = out;
    }
}

void RooftopRenderer::put(int x, int y, uint32_t c) {
  if (x >= 0 && x < kScreenW && y >= 0 && y < kScreenH) m_px[static_cast<size_t>(y * kScreenW + x)] = c;
}

void RooftopRenderer::line(int x0, int y0, int x1, int y1, uint32_t c) {
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (int guard = 0; guard < 2000; ++guard) {
    put(x0, y0, c);
    if (x0 == x1 && y0 == y1) return;
    const int e2 = 2 * err;
    if (e2 >= dy) { err += dy; x0 += sx; }
    if (e2 <= dx) { err += dx; y0 += sy; }
  }
}

void RooftopRenderer::sprite(const Sprite& s, int x, int y, const uint32_t* shades, bool flip) {
  for (int yy = 0; yy < s.h; ++yy)
    for (int xx = 0; xx < s.w; ++xx) {
      const uint8_t v = s.mask[static_cast<size_t>(yy * s.w + (flip ? s.w - 1 - xx : xx))];
      if (v) put(x + xx, y + yy, shades[v]);
    }
}

int RooftopRenderer::textWidth(const char* s, int scale) const {
  return static_cast<int>(std::strlen(s)) * 6 * scale - scale;
}

void RooftopRenderer::text(const char* s, int x, int y, int scale, uint32_t c) {
  for (; *s; ++s, x += 6 * scale) {
    const Glyph* g = glyph(*s);
    if (!g) continue;
    for (int r = 0; r < 7; ++r)
      for (int col = 0; col < 5; ++col)
        if (g->rows[r] & (0x10 >> col)) fill(x + col * scale, y + r * scale, scale, scale, c);
  }
}

// [SECTION] layers
void RooftopRenderer::drawSkyline(double camX, double camY, double fx, double fy, int baseY, int seg,
                                  int minH, int maxH, uint32_t c, uint64_t salt) {
  const double off = camX * fx;
  const int base = baseY - ifloor(camY * fy);
  const int first = ifloor(off / seg);
  const int shift = ifloor(off) - first * seg;
  for (int k = 0; k * seg - shift < kScreenW; ++k) {
    const uint64_t h = hash64(static_cast<uint64_t>(first + k) * 0x9e37u + salt);
    const int x = k * seg - shift;
    const int height = minH + static_cast<int>(h % static_cast<uint64_t>(maxH - minH));
    const int inset = static_cast<int>((h >> 16) % 5);
    fill(x + inset, base - height, seg - inset, kScreenH, c);
    if ((h >> 24) % 3 == 0) fill(x + seg / 3, base - height - 6, seg / 3, 6, c);      // stepped top
    if ((h >> 28) % 4 == 0) fill(x + seg / 2, base - height - 18, 1, 18, c);          // mast
  }
  fill(0, base, kScreenW, kScreenH, c);  // solid below the skyline
}

void RooftopRenderer::drawSky(const RooftopWorld& w, const RooftopFx& fx, const RenderOptions& o) {
  std::fill(m_px.begin(), m_px.end(), kSky);
  const double camX = w.cameraX(), camY = m_oy;
  const double t = fx.time();
  if (o.mothership) {  // parallax (0.01, 0): a vast hull hanging in the sky
    const int cx = 300 - static_cast<int>(std::fmod(camX * 0.01, 900.0));
    for (int r = 0; r < 36; ++r) {
      const double q = (r - 18) / 18.0;
      const int hw = static_cast<int>(150 * std::sqrt(std::max(0.0, 1 - q * q)));
      fill(cx - hw, 6 + r, 2 * hw, 1, r > 22 ? kMothershipDark : kMothership);
    }
    fill(cx - 40, 42, 80, 6, kMothershipDark);
    for (int i = -5; i <= 5; ++i) fill(cx + i * 22, 30, 3, 2, ((i + static_cast<int>(t * 2)) & 1) ? kSky : kMothershipDark);
  }
  if (o.smoke) {  // parallax (0.1, 0.05): rising plumes
    for (int k = 0; k < 3; ++k) {
      const int px = static_cast<int>(std::fmod(k * 520.0 + 150 - camX * 0.1, 1560.0) + 1560) % 1560 - 200;
      const int base = 125 - ifloor(camY * 0.05);
      for (int i = 0; i < 10; ++i) {
        const double ph = std::fmod(t * 0.12 + i / 10.0 + k * 0.31, 1.0);
        const int cy = base - static_cast<int>(ph * 115);
        const int cx = px + static_cast<int>(ph * 36 + std::sin(i * 1.7 + k) * 4);
        const int rad = 4 + static_cast<int>(ph * 15);
        for (int dy = -rad; dy <= rad; ++dy) {
          const int hw = static_cast<int>(std::sqrt(static_cast<double>(rad * rad - dy * dy)));
          fill(cx - hw, cy + dy, 2 * hw + 1, 1, kSmoke);
        }
      }
    }
  }
  if (o.robots) {  // parallax (0.1, 0.05): two giant walkers, 96x64, that fire now and then
    for (int k = 0; k < 2; ++k) {
      const double walk = t * 6.0;
      const int rx = static_cast<int>(std::fmod(k * 900.0 + 380 + walk - camX * 0.1, 1800.0) + 1800) % 1800 - 200;
      const int ry = 58 - ifloor(camY * 0.05);  // top of the 96x64 box
      const double ph = t * 1.6 + k * 2.0;
      fill(rx + 22, ry + 6, 52, 22, kRobot);     // hull
      fill(rx + 36, ry, 20, 8, kRobot);          // head
      fill(rx + 42, ry + 2, 6, 2, kSky);         // eye slit
      fill(rx + 2, ry + 12, 24, 5, kRobot);      // cannon arm
      for (int leg = 0; leg < 4; ++leg) {
        const double q = ph + leg * 1.5708;
        const int hx = rx + 28 + leg * 13;
        const int kx = hx + static_cast<int>(8 * std::sin(q)), ky = ry + 42 - static_cast<int>(4 * std::max(0.0, std::cos(q)));
        const int fx2 = hx + static_cast<int>(10 * std::sin(q + 0.6));
        line(hx, ry + 28, kx, ky, kRobot); line(hx + 1, ry + 28, kx + 1, ky, kRobot);
        line(kx, ky, fx2, ry + 63, kRobot); line(kx + 1, ky, fx2 + 1, ry + 63, kRobot);
      }
      if (std::fmod(t + k * 2.3, 4.0) < 0.35) {  // firing: muzzle flash and a tracer
        fill(rx - 4, ry + 11, 6, 7, kContrail);
        line(rx - 4, ry + 14, rx - 90, ry + 40, kContrail);
      }
    }
  }
  if (o.farSkyline) drawSkyline(camX, camY, 0.15, 0.1, 118, 26, 12, 56, kFarSkyline, 0x1111);
  if (o.jets && fx.jet().active) {  // fly-by, far away: drawn behind the mid skyline
    const int jx = ifloor(fx.jet().x), jy = ifloor(fx.jet().y);
    fill(jx + 22, jy + 1, 70, 1, kContrail);
    fill(jx, jy, 24, 3, kJet);
    for (int i = 0; i < 8; ++i) fill(jx + 8 + i, jy + 3 + i / 2, 3, 1, kJet);  // swept wing
    fill(jx + 19, jy - 4, 3, 4, kJet);                                          // tail
  }
  if (o.midSkyline) drawSkyline(camX, camY, 0.4, 0.2, 150, 34, 14, 64, kMidSkyline, 0x2222);
}

void RooftopRenderer::drawClutter(const Building& b) {
  core::Rng r = core::Rng(b.cosmeticSeed).fork(3);
  const int roof = ifloor(b.y - m_oy);
  double cx = b.x + r.uniform(8.0, 40.0);
  while (cx < b.right() - 34) {
    const int x = ifloor(cx - m_ox);
    const int kind = static_cast<int>(r.uniformInt(0, 6));
    int w = 20;
    switch (kind) {
      case 0:  // AC unit with fan grille
        w = 22; fill(x, roof - 11, w, 11, kClutter); fill(x + 3, roof - 8, 8, 5, kClutterDark);
        fill(x + 14, roof - 9, 5, 1, kClutterLight); fill(x + 14, roof - 6, 5, 1, kClutterLight); break;
      case 1:  // pipes along the roof
        w = static_cast<int>(r.uniformInt(30, 70)); fill(x, roof - 5, w, 2, kClutterLight);
        fill(x, roof - 5, 2, 5, kClutterLight); fill(x + w - 2, roof - 9, 2, 9, kClutterLight); break;
      case 2:  // antenna, 128 px tall
        w = 8; fill(x + 3, roof - 128, 1, 128, kClutterDark);
        for (int i = 1; i < 5; ++i) fill(x + 1, roof - 128 + i * 20, 5, 1, kClutterDark);
        fill(x + 1, roof - 4, 5, 4, kClutterDark); break;
      case 3:  // skylight
        w = 26; for (int i = 0; i < 6; ++i) fill(x + i, roof - 6 + i, w - 2 * i, 1, i < 2 ? kClutterLight : kClutter);
        break;
      case 4:  // stair hut with a door
        w = 30; fill(x, roof - 20, w, 20, kClutter); fill(x - 2, roof - 22, w + 4, 2, kClutterLight);
        fill(x + 10, roof - 14, 8, 14, kClutterDark); break;
      case 5:  // water tank on legs
        w = 22; fill(x + 2, roof - 34, 18, 20, kClutter); fill(x + 1, roof - 36, 20, 3, kClutterLight);
        fill(x + 3, roof - 14, 2, 14, kClutterDark); fill(x + 17, roof - 14, 2, 14, kClutterDark);
        line(x + 4, roof - 14, x + 17, roof - 1, kClutterDark); break;
      default:  // fence
        w = static_cast<int>(r.uniformInt(30, 90)); fill(x, roof - 9, w, 1, kClutterDark);
        for (int i = 0; i < w; i += 4) fill(x + i, roof - 9, 1, 9, kClutterDark);
        break;
    }
    cx += w + r.uniform(16.0, 110.0);
  }
}

void RooftopRenderer::drawCrate(const Crate& c) {
  const int x = ifloor(c.box.x - m_ox), y = ifloor(c.box.y - m_oy);
  const int w = static_cast<int>(c.box.w), h = static_cast<int>(c.box.h);
  const uint32_t base = kCrateShades[0], dark = kCrateShades[1], light = kCrateShades[2];
  switch (c.look) {
    case 0:  // wooden crate with a cross brace
      fill(x, y, w, h, base); fill(x, y, w, 2, light); fill(x, y + h - 2, w, 2, dark);
      fill(x, y, 2, h, dark); fill(x + w - 2, y, 2, h, dark);
      line(x + 2, y + 2, x + w - 3, y + h - 3, dark); line(x + w - 3, y + 2, x + 2, y + h - 3, dark); break;
    case 1:  // slatted wide crate
      fill(x, y, w, h, base); for (int i = 0; i < h; i += 4) fill(x, y + i, w, 1, dark);
      fill(x + 2, y, 2, h, light); fill(x + w - 4, y, 2, h, light); break;
    case 2:  // filing cabinet
      fill(x, y, w, h, light); for (int i = 0; i < 3; ++i) { fill(x + 1, y + 1 + i * 6, w - 2, 5, base); fill(x + 4, y + 3 + i * 6, 4, 1, dark); }
      break;
    case 3:  // bench
      fill(x, y, w, 3, light); fill(x, y + 3, w, 1, dark); fill(x + 2, y + 4, 2, h - 4, dark); fill(x + w - 4, y + 4, 2, h - 4, dark);
      fill(x + w / 2 - 1, y + 4, 2, h - 4, dark); break;
    case 4:  // barrel
      fill(x + 1, y, w - 2, h, base); fill(x, y + 2, w, h - 4, base); fill(x, y + 3, w, 1, dark);
      fill(x, y + h - 4, w, 1, dark); fill(x + 3, y + 1, 2, h - 2, light); break;
    case 5:  // two stacked boxes
      fill(x, y + h / 2, w, h - h / 2, base); fill(x + 3, y, w - 7, h / 2, light);
      fill(x + 3, y + h / 2 - 1, w - 7, 1, dark); fill(x, y + h - 1, w, 1, dark); fill(x + w / 2, y + h / 2, 1, h / 2, dark); break;
    default:  // sofa
      fill(x, y, w, h - 6, dark); fill(x, y + h - 8, w, 6, base); fill(x, y + 2, 3, h - 2, light);
      fill(x + w - 3, y + 2, 3, h - 2, light); fill(x + 1, y + h - 2, 2, 2, dark); fill(x + w - 3, y + h - 2, 2, 2, dark); break;
  }
}

void RooftopRenderer::drawBuilding(const Building& b, int slot, const RooftopFx& fx, const RenderOptions& o) {
  const int x0 = ifloor(b.x - m_ox), w = static_cast<int>(b.w);
  if (x0 >= kScreenW || x0 + w + 130 < 0) return;
  const int roof = ifloor(b.y - m_oy);
  const uint64_t h = b.cosmeticSeed;
  const uint32_t body = kBodies[h % 3];
  const int style = static_cast<int>((h >> 8) % 3);

  if (b.kind == BuildingKind::Crane) {
    const int beamB = roof + static_cast<int>(kCraneBeamH);
    fill(x0, roof, w, 3, kCrane); fill(x0, beamB - 3, w, 3, kCrane);
    for (int i = 0; i + 16 <= w; i += 16) { line(x0 + i, beamB - 3, x0 + i + 16, roof + 2, kCrane); fill(x0 + i, roof, 2, 32, kCrane); }
    const int post = x0 + w * 2 / 3;  // decoration: post, cabin, counterweight
    fill(post, beamB, 3, kScreenH, kCrane); fill(post + 11, beamB, 3, kScreenH, kCrane);
    for (int y = beamB; y < kScreenH; y += 14) line(post, y, post + 13, y + 14, kCrane);
    fill(post - 26, beamB, 24, 16, kCrane); fill(post - 22, beamB + 3, 14, 6, kWindowLit);
    fill(x0 + w - 28, roof - 18, 26, 18, kCrane);
    line(post + 6, roof - 40, x0 + 4, roof, kCrane); line(post + 6, roof - 40, x0 + w - 4, roof, kCrane);
    fill(post + 5, roof - 40, 3, 40, kCrane);
    return;
  }
  // Body and windows.
  fill(x0, roof, w, kScreenH - roof, body);
  for (int wy = roof + 8; wy < kScreenH; wy += 12) {
    const int rowSeed = (wy - roof) / 12;
    if (style == 2) { fill(x0 + 4, wy, w - 8, 4, kWindowDark); continue; }
    for (int wx = 4; wx + 8 <= w - 4; wx += 16) {
      const uint64_t cell = hash64(h + static_cast<uint64_t>(rowSeed * 131 + wx));
      const uint32_t c = (cell & 7) == 0 ? kWindowLit : kWindowDark;
      if (style == 0) fill(x0 + wx, wy, 8, 6, c);
      else fill(x0 + wx + 2, wy - 2, 4, 10, c);
    }
  }
  fill(x0, roof, w, 2, kRoofEdge);
  fill(x0 + w - 2, roof, 2, kScreenH - roof, kWindowDark);  // shaded right side

  if (b.kind == BuildingKind::Hallway) {
    const int ceil = ifloor(b.y - b.hallTiles * kTile - m_oy);
    fill(x0, -200, w, ceil + 200, body);
    for (int wy = ceil - 14; wy > -20; wy -= 12)
      for (int wx = 4; wx + 8 <= w - 4; wx += 16) fill(x0 + wx, wy, 8, 6, kWindowDark);
    fill(x0, ceil, w, roof - ceil, kInterior);
    for (int px = 40; px < w - 20; px += 64) fill(x0 + px, ceil, 4, roof - ceil, kPillar);
    fill(x0, ceil, w, 2, kPillar);
    for (int end = 0; end < 2; ++end)
      if (!fx.windowBroken(slot, end)) fill(end == 0 ? x0 : x0 + w - 2, ceil, 2, roof - ceil, kGlass);
  } else if (b.kind == BuildingKind::Collapse) {
    for (int k = 1; k <= 3; ++k) {
      int cx = x0 + w * k / 4, cy = roof;
      for (int s = 0; s < 8; ++s) {
        const int nx = cx + ((s & 1) ? 5 : -4), ny = cy + 9;
        line(cx, cy, nx, ny, kCrack); line(cx + 1, cy, nx + 1, ny, kCrack);
        cx = nx; cy = ny;
      }
    }
  }
  if (o.clutter && b.kind != BuildingKind::Hallway) drawClutter(b);
  if (b.kind == BuildingKind::Bomb && b.bombState != BombState::Waiting) {
    const Box bb = b.bombBox();
    const int wob = b.bombState == BombState::Landed ? static_cast<int>(std::lround(std::sin(b.bombWobble * 18.0))) : 0;
    const int bx = ifloor(bb.x - m_ox) + wob, by = ifloor(bb.y - m_oy);
    fill(bx + 3, by, 14, 30, kBomb);                  // casing
    fill(bx, by, 20, 4, kBomb);                       // fins
    fill(bx + 5, by + 8, 3, 14, kBombLight);          // highlight
    for (int i = 0; i < 12; ++i) fill(bx + 3 + i / 2, by + 30 + i, 14 - i, 1, (i & 2) ? kBombLight : kBomb);  // drill
    fill(bx + 9, by - 6, 2, 6, kBomb);                // antenna
  }
  for (int i = 0; i < b.crateCount; ++i) drawCrate(b.crates[static_cast<size_t>(i)]);
}

void RooftopRenderer::drawRunner(const Runner& r) {
  int frame = static_cast<int>(r.runPhase) & 15;
  const RunnerState s = r.state();
  if (s == RunnerState::Stumbling || s == RunnerState::Dead) frame = 18;
  else if (s == RunnerState::Jumping) frame = 16;
  else if (s == RunnerState::Falling) frame = 17;
  sprite(m_runner[static_cast<size_t>(frame)], ifloor(r.x - m_ox) - 6, ifloor(r.y - m_oy) - 10, kRunnerShades);
}

void RooftopRenderer::drawGirders(double camX) {
  // Foreground girders at scroll factors 3 and 5: dark lattice columns and solid bars that occlude.
  static constexpr double kFactors[2] = {3.0, 5.0};
  for (int layer = 0; layer < 2; ++layer) {
    const double off = camX * kFactors[layer];
    const int seg = 1400;
    const int first = ifloor(off / seg);
    for (int k = 0; k < 2; ++k) {
      const uint64_t hh = hash64(static_cast<uint64_t>(first + k) * 7919u + static_cast<uint64_t>(layer));
      if (hh % 5 >= 3) continue;
      const int x = static_cast<int>((first + k) * static_cast<double>(seg) - off + static_cast<double>(hh >> 40) / 16777216.0 * 800);
      if (layer == 0) {
        const int gw = 26;
        fill(x, 0, 4, kScreenH, kGirder); fill(x + gw - 4, 0, 4, kScreenH, kGirder);
        for (int y = 0; y < kScreenH; y += 20) { line(x, y, x + gw - 1, y + 20, kGirder); line(x + 1, y, x + gw, y + 20, kGirder); }
      } else {
        fill(x, 0, 18, kScreenH, kGirder);
        fill(x - 6, 20, 30, 4, kGirder);
      }
    }
  }
}

// [SECTION] HUD
void RooftopRenderer::drawHud(const RooftopWorld& w, const Overlay& ov) {
  const std::string dist = std::to_string(w.distanceM()) + "m";
  const int tx = kScreenW - textWidth(dist.c_str(), 1) - 6;
  text(dist.c_str(), tx + 1, 7, 1, kShadow);
  text(dist.c_str(), tx, 6, 1, kWhite);
  if (ov.gameOver) {
    fill(0, 48, kScreenW, 64, kBand);
    const char* over = "GAME OVER";
    text(over, (kScreenW - textWidth(over, 3)) / 2, 56, 3, kWhite);
    const char* cause = w.runner().cause == DeathCause::Bomb   ? "HIT A BOMB"
                        : w.runner().cause == DeathCause::Fall ? "FELL TO DEATH"
                                                               : "HIT A WALL";
    const std::string line2 = std::to_string(w.distanceM()) + "m - " + cause;
    text(line2.c_str(), (kScreenW - textWidth(line2.c_str(), 1)) / 2, 86, 1, kWhite);
    const char* again = "PRESS X TO RUN AGAIN";
    text(again, (kScreenW - textWidth(again, 1)) / 2, 98, 1, kWhite);
  }
  if (ov.paused) {
    blendFill(0, 0, kScreenW, kScreenH, kWhite, 140);
    const char* p = "PAUSED";
    text(p, (kScreenW - textWidth(p, 3)) / 2, 68, 3, kBand);
  }
}

// [SECTION] render
void RooftopRenderer::render(const RooftopWorld& w, const RooftopFx& fx, const RenderOptions& o,
                             const Overlay& ov, std::span<uint8_t> out) {
  m_ox = std::floor(w.cameraX());
  m_oy = std::floor(w.cameraY() + (o.shake ? fx.shakeOffset() : 0.0));
  drawSky(w, fx, o);
  const int older = w.olderSlot();
  drawBuilding(w.buildings()[static_cast<size_t>(older)], older, fx, o);
  drawBuilding(w.buildings()[static_cast<size_t>(1 - older)], 1 - older, fx, o);
  if (o.birds) {
    for (const Bird& b : fx.birds()) {
      if (!b.alive) continue;
      const int x = ifloor(b.x - m_ox), y = ifloor(b.y - m_oy);
      if (!b.flying) { fill(x, y, 3, 2, kBird); put(x + 3, y - 1, kBird); }
      else {
        const int up = std::sin(b.flap) > 0 ? -1 : 1;
        put(x - 2, y + up, kBird); put(x - 1, y, kBird); fill(x, y, 2, 1, kBird); put(x + 2, y, kBird); put(x + 3, y + up, kBird);
      }
    }
  }
  drawRunner(w.runner());
  for (const Particle& p : fx.particles()) {
    if (p.life <= 0) continue;
    if (p.kind == ParticleKind::Shard ? !o.shards : !o.debris) continue;
    const uint32_t c = p.kind == ParticleKind::Shard ? kShard : p.kind == ParticleKind::Dust ? kDust : kDebris;
    fill(ifloor(p.x - m_ox), ifloor(p.y - m_oy), p.size, p.size, c);
  }
  if (o.girders) drawGirders(w.cameraX());
  drawHud(w, ov);

  // 2x scale into the caller's buffer: each logical pixel becomes a 2x2 block.
  uint32_t row[kFrameWidth];
  for (int y = 0; y < kScreenH; ++y) {
    const uint32_t* src = m_px.data() + y * kScreenW;
    for (int x = 0; x < kScreenW; ++x) row[2 * x] = row[2 * x + 1] = src[x];
    uint8_t* dst = out.data() + static_cast<size_t>(2 * y) * kFrameWidth * 4;
    std::memcpy(dst, row, sizeof row);
    std::memcpy(dst + kFrameWidth * 4, row, sizeof row);
  }
}

}  // namespace saccade::games::rooftop
