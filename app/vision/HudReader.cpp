// HUD number reader (HudReader.h): components, grid features, nearest-template classification, and
// the font file.
#include "vision/HudReader.h"

#include "core/Assets.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace saccade::vision {

namespace {
constexpr int kCells = kHudGridW * kHudGridH;
constexpr float kAspectWeight = 0.5f;  // an aspect difference of 0.2 costs as much as 10% of the cells
constexpr int kMinPixels = 4;          // smaller specks are noise, not glyph strokes
}  // namespace

std::string defaultHudFontPath(const std::string& game) {
  return core::assetPath(game + "/hud_font.txt");
}

std::vector<HudComponent> hudComponents(const core::Frame& frame, const HudFont& font) {
  std::vector<HudComponent> out;
  if (!frame.valid()) return out;
  const int W = frame.width, H = frame.height;
  const int rx0 = std::clamp(static_cast<int>(std::floor(font.region[0] * static_cast<float>(W))), 0, W);
  const int ry0 = std::clamp(static_cast<int>(std::floor(font.region[1] * static_cast<float>(H))), 0, H);
  const int rx1 = std::clamp(static_cast<int>(std::ceil(font.region[2] * static_cast<float>(W))), rx0, W);
  const int ry1 = std::clamp(static_cast<int>(std::ceil(font.region[3] * static_cast<float>(H))), ry0, H);
  const int rw = rx1 - rx0, rh = ry1 - ry0;
  if (rw <= 0 || rh <= 0) return out;
  // Mask of the region: 1 = text pixel, then 8-connected labelling by flood fill.
  std::vector<int> label(static_cast<size_t>(rw) * static_cast<size_t>(rh), 0);
  const auto t = static_cast<uint8_t>(std::clamp(font.threshold, 0, 255));
  for (int y = 0; y < rh; ++y) {
    const uint8_t* p = frame.rgba.data() + (static_cast<size_t>(ry0 + y) * static_cast<size_t>(W) + static_cast<size_t>(rx0)) * 4;
    for (int x = 0; x < rw; ++x, p += 4) label[static_cast<size_t>(y * rw + x)] = (p[0] >= t && p[1] >= t && p[2] >= t) ? -1 : 0;
  }
  std::vector<int> stack;
  std::vector<std::pair<int, int>> members;
  int next = 0;
  for (int start = 0; start < rw * rh; ++start) {
    if (label[static_cast<size_t>(start)] != -1) continue;
    ++next;
    members.clear();
    stack.assign(1, start);
    label[static_cast<size_t>(start)] = next;
    HudComponent c;
    c.x0 = c.y0 = 1 << 30;
    c.x1 = c.y1 = -1;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      const int x = i % rw, y = i / rw;
      members.emplace_back(x, y);
      c.x0 = std::min(c.x0, x); c.x1 = std::max(c.x1, x);
      c.y0 = std::min(c.y0, y); c.y1 = std::max(c.y1, y);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= rw || ny >= rh) continue;
          int& l = label[static_cast<size_t>(ny * rw + nx)];
          if (l == -1) { l = next; stack.push_back(ny * rw + nx); }
        }
    }
    c.pixels = static_cast<int>(members.size());
    if (c.pixels < kMinPixels) continue;
    // Grid features: each member pixel adds to the cell its centre falls in; divided by cell area.
    const float bw = static_cast<float>(c.x1 - c.x0 + 1), bh = static_cast<float>(c.y1 - c.y0 + 1);
    for (const auto& [x, y] : members) {
      const int gx = std::min(kHudGridW - 1, static_cast<int>((static_cast<float>(x - c.x0) + 0.5f) / bw * kHudGridW));
      const int gy = std::min(kHudGridH - 1, static_cast<int>((static_cast<float>(y - c.y0) + 0.5f) / bh * kHudGridH));
      c.cells[gy * kHudGridW + gx] += 1.0f;
    }
    const float cellArea = bw * bh / static_cast<float>(kCells);
    for (float& v : c.cells) v = std::min(1.0f, v / cellArea);
    c.aspect = bw / bh;
    c.x0 += rx0; c.x1 += rx0; c.y0 += ry0; c.y1 += ry0;
    out.push_back(c);
  }
  std::sort(out.begin(), out.end(), [](const HudComponent& a, const HudComponent& b) { return a.x0 < b.x0; });
  return out;
}

HudMatch classifyHudComponent(const HudComponent& comp, const HudFont& font) {
  HudMatch best;
  for (const auto& g : font.glyphs) {
    float d = 0;
    for (int i = 0; i < kCells; ++i) d += std::fabs(comp.cells[i] - g.cells[i]);
    d = d / kCells + kAspectWeight * std::fabs(comp.aspect - g.aspect);
    if (d < best.distance) best = {g.c, d};
  }
  return best;
}

std::optional<int> readHudNumber(const core::Frame& frame, const HudFont& font) {
  const auto comps = hudComponents(frame, font);
  // The rightmost unit glyph, then the digits to its left that sit on the same baseline with
  // glyph-sized gaps between them.
  for (size_t m = comps.size(); m-- > 0;) {
    const HudMatch unit = classifyHudComponent(comps[m], font);
    if (unit.c != 'm' || unit.distance > font.maxDistance) continue;
    const int glyphH = comps[m].y1 - comps[m].y0 + 1;  // 'm' is 5 of 7 rows tall
    const int bottom = comps[m].y1;
    std::string digits;
    int leftEdge = comps[m].x0;
    for (size_t i = m; i-- > 0;) {
      const HudComponent& c = comps[i];
      if (std::abs(c.y1 - bottom) > std::max(1, glyphH / 5)) continue;  // another line
      if (leftEdge - c.x1 > glyphH) break;                               // a word gap: the number ended
      const HudMatch h = classifyHudComponent(c, font);
      if (h.distance > font.maxDistance || h.c < '0' || h.c > '9') break;
      digits.insert(digits.begin(), h.c);
      leftEdge = c.x0;
    }
    if (digits.empty() || digits.size() > 9) return std::nullopt;
    return std::stoi(digits);
  }
  return std::nullopt;
}

core::Result<HudFont> HudFont::parse(const std::string& text, const std::string& sourceName) {
  HudFont f;
  std::istringstream in(text);
  std::string line;
  int lineNo = 0;
  bool sawMagic = false;
  auto bad = [&](const std::string& what) {
    return core::makeError(core::ErrorCode::BadInput, sourceName + ":" + std::to_string(lineNo) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++lineNo;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream ls(line);
    std::string word;
    if (!(ls >> word)) continue;
    if (!sawMagic) {
      int version = 0;
      if (word != "saccade-hud-font" || !(ls >> version) || version != 1) return bad("not a HUD font file (expected 'saccade-hud-font 1')");
      sawMagic = true;
    } else if (word == "game") {
      if (!(ls >> f.game)) return bad("game: expected a name");
    } else if (word == "region") {
      if (!(ls >> f.region[0] >> f.region[1] >> f.region[2] >> f.region[3]) || f.region[0] >= f.region[2] ||
          f.region[1] >= f.region[3])
        return bad("region: expected x0 y0 x1 y1 (fractions, x0 < x1, y0 < y1)");
    } else if (word == "threshold") {
      if (!(ls >> f.threshold) || f.threshold < 1 || f.threshold > 255) return bad("threshold: expected 1..255");
    } else if (word == "max_distance") {
      if (!(ls >> f.maxDistance) || !(f.maxDistance > 0)) return bad("max_distance: expected a number > 0");
    } else if (word == "glyph") {
      HudGlyph g;
      std::string c;
      if (!(ls >> c >> g.samples >> g.aspect) || c.size() != 1) return bad("glyph: expected CHAR SAMPLES ASPECT CELLS...");
      g.c = c[0];
      for (float& v : g.cells)
        if (!(ls >> v)) return bad("glyph " + c + ": expected " + std::to_string(kCells) + " cell values");
      f.glyphs.push_back(g);
    } else {
      return bad("unknown key '" + word + "'");
    }
  }
  if (!sawMagic) return core::makeError(core::ErrorCode::BadInput, sourceName + ": not a HUD font file (empty)");
  if (f.glyphs.empty()) return core::makeError(core::ErrorCode::BadInput, sourceName + ": no glyphs");
  return f;
}

core::Result<HudFont> HudFont::loadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return core::makeError(core::ErrorCode::BadInput, path + ": cannot open HUD font file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

std::string HudFont::toText() const {
  std::ostringstream o;
  o << "saccade-hud-font 1\n"
    << "# Glyph templates of the HUD number, learned by `saccade learn-hud` from labelled frames.\n"
    << "# glyph CHAR SAMPLES ASPECT then " << kHudGridW << "x" << kHudGridH << " cell fill fractions, row by row.\n";
  if (!game.empty()) o << "game " << game << "\n";
  char buf[64];
  std::snprintf(buf, sizeof buf, "region %.4f %.4f %.4f %.4f\n", region[0], region[1], region[2], region[3]);
  o << buf << "threshold " << threshold << "\n";
  std::snprintf(buf, sizeof buf, "max_distance %.3f\n", maxDistance);
  o << buf;
  for (const auto& g : glyphs) {
    std::snprintf(buf, sizeof buf, "glyph %c %d %.4f", g.c, g.samples, g.aspect);
    o << buf;
    for (int i = 0; i < kCells; ++i) {
      std::snprintf(buf, sizeof buf, "%s%.3f", i % kHudGridW == 0 ? "  " : " ", g.cells[i]);
      o << buf;
    }
    o << "\n";
  }
  return o.str();
}

}  // namespace saccade::vision
