// NotePad (tWM) and FixationHistory (vWM): small containers with exports to the C arrays.
#include <doctest/doctest.h>

#include <cstring>
#include <string>

#include "sdk/FixationHistory.h"
#include "sdk/NotePad.h"

using namespace saccade::agent::sdk;

TEST_CASE("NotePad stores text and numbers and exports truncated NUL-terminated notes") {
  NotePad pad;
  pad.set("speed", 412.345, 1);
  pad.set("state", "scan-right");
  pad.set("gap", "37");
  CHECK(pad.number("speed").value() == doctest::Approx(412.345));
  CHECK(pad.text("speed").value() == "412.3");
  CHECK(pad.number("gap").value() == 37);
  CHECK_FALSE(pad.number("state").has_value());
  CHECK_FALSE(pad.has("nope"));
  pad.set("speed", 500.0);  // overwrite keeps the order
  CHECK(pad.size() == 3);
  pad.set(std::string(40, 'k'), std::string(200, 'v'));
  saccade_note notes[3];
  const uint32_t n = pad.exportTo(notes, 3);
  CHECK(n == 3);
  CHECK(std::string(notes[0].key) == "speed");
  CHECK(std::string(notes[0].value) == "500.000");
  saccade_note all[8];
  CHECK(pad.exportTo(all, 8) == 4);
  CHECK(std::strlen(all[3].key) == sizeof all[3].key - 1);
  CHECK(std::strlen(all[3].value) == sizeof all[3].value - 1);
  pad.erase("state");
  CHECK(pad.size() == 3);
}

TEST_CASE("FixationHistory keeps the last N gazes, newest first") {
  FixationHistory h(4);
  for (int i = 0; i < 10; ++i)
    h.push(Fixation{i * 100, static_cast<float>(i), 0, i == 7 ? 1u : 0u, 0});
  CHECK(h.size() == 4);
  CHECK(h.recent(0).tNs == 900);
  CHECK(h.recent(3).tNs == 600);
  const auto seen = h.lastWith(1u);
  REQUIRE(seen.has_value());
  CHECK(seen->x == 7.0f);
  CHECK_FALSE(h.lastWith(2u).has_value());
  FixationHistory small(8);
  small.push(Fixation{1, 0, 0, 0, 0});
  small.push(Fixation{2, 0, 0, 0, 0});
  CHECK(small.recent(0).tNs == 2);
  CHECK(small.recent(1).tNs == 1);
}
