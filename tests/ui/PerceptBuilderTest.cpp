// PerceptBuilder (app/host/PerceptBuilder.h): the host's white-pixel count (vectorised; headless
// hosts count on every frame before the agent's tick) equals a per-pixel count.
#include <doctest/doctest.h>

#include "core/Rng.h"
#include "host/PerceptBuilder.h"

using namespace saccade;

TEST_CASE("countWhitePixels counts exactly the pixels with R, G and B >= 250") {
  core::Rng rng(1214);
  for (int w : {1, 3, 4, 5, 17, 960}) {
    core::Frame f;
    f.width = w;
    f.height = 3;
    f.rgba.resize(static_cast<size_t>(w) * 3 * 4);
    // Channels around the threshold (248..252) and random ones; alpha random (it does not count).
    for (auto& b : f.rgba)
      b = static_cast<uint8_t>(rng.uniformInt(0, 1) ? rng.uniformInt(248, 252) : rng.uniformInt(0, 255));
    uint32_t ref = 0;
    for (size_t i = 0; i < f.rgba.size(); i += 4)
      ref += f.rgba[i] >= 250 && f.rgba[i + 1] >= 250 && f.rgba[i + 2] >= 250;
    CAPTURE(w);
    CHECK(host::countWhitePixels(f) == ref);
  }
}
