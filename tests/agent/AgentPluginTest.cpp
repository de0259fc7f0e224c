// The plugin loader (app/host/AgentPlugin) against tiny test plugins: a valid one (SDK wrapper),
// one with abi_version 999, one with a short API table, a library without the entry symbol, a file
// that is not a library; name resolution; parameters in the registry; reload of a rebuilt .so.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "host/AgentPlugin.h"

using saccade::host::AgentPlugin;
namespace fs = std::filesystem;

namespace {

std::string note(const saccade_action& a, const std::string& key) {
  for (uint32_t i = 0; i < a.note_count; ++i)
    if (key == a.notes[i].key) return a.notes[i].value;
  return "<missing>";
}

saccade_percept percept(int64_t frame) {
  saccade_percept p{};
  p.frame_index = frame;
  p.work_width = 1024;
  p.work_height = 256;
  return p;
}

fs::path scratchDir(const char* name) {
  const fs::path d = fs::path(SACCADE_BINARY_DIR) / "tests" / "scratch" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Replaces dst by src the way a build does (new file, then rename: the loaded mapping stays valid).
void installPlugin(const fs::path& src, const fs::path& dst) {
  const fs::path tmp = dst.string() + ".tmp";
  fs::copy_file(src, tmp, fs::copy_options::overwrite_existing);
  fs::rename(tmp, dst);
}

}  // namespace

TEST_CASE("a valid plugin loads, declares parameters, ticks and resets") {
  saccade::core::ParamRegistry reg;
  auto r = AgentPlugin::load(PLUGIN_GOOD_V1, reg, 7);
  REQUIRE_MESSAGE(r.ok(), (r.ok() ? "" : r.error().message));
  AgentPlugin& p = *r.value();
  CHECK(p.name() == "testgood");
  CHECK(p.game() == "rooftop");
  CHECK(reg.has("agent.testgood.press_ms"));
  CHECK(reg.has("agent.testgood.overlays"));
  CHECK(reg.has("agent.testgood.verbose"));
  CHECK(reg.has("agent.testgood.speed.mean_window"));   // the SDK's tunables (SdkParams.h)
  CHECK(reg.has("agent.testgood.jump.clearance_px"));
  CHECK(reg.has("agent.testgood.screen.pause_pale_fraction"));
  const size_t declared = p.declaredParams().size();
  CHECK(declared == 3 + 7 + 5 + 5);
  REQUIRE(reg.setNumber("agent.testgood.press_ms", 200.0).ok());
  REQUIRE(reg.applyOverride("agent.testgood.jump.clearance_px=9.5").ok());

  saccade_action a{};
  REQUIRE(p.tick(percept(5), a).ok());
  CHECK(a.struct_size == sizeof(saccade_action));
  REQUIRE(a.key_count == 1);
  CHECK(a.keys[0].op == SACCADE_KEY_HOLD);
  CHECK(a.keys[0].duration_ns == 200'000'000);  // the parameter, as set in the host registry
  CHECK(a.next_gaze_x == 5.0f);
  CHECK(a.overlay_count == SACCADE_MAX_OVERLAYS);  // 300 requested: the builder stopped at the array
  CHECK(note(a, "dropped") == std::to_string(300 - SACCADE_MAX_OVERLAYS));
  CHECK(note(a, "ticks") == "1");
  CHECK(note(a, "clearance") == "9.5");  // --set reaches the plugin's planner between frames
  REQUIRE(p.tick(percept(6), a).ok());
  CHECK(note(a, "ticks") == "2");
  REQUIRE(p.reset().ok());
  REQUIRE(p.tick(percept(7), a).ok());
  CHECK(note(a, "ticks") == "1");
  CHECK(note(a, "resets") == "1");
}

TEST_CASE("an exception inside the plugin stops at the boundary as a tick error") {
  saccade::core::ParamRegistry reg;
  auto r = AgentPlugin::load(PLUGIN_GOOD_V1, reg);
  REQUIRE(r.ok());
  saccade_action a{};
  const auto s = r.value()->tick(percept(-1), a);
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().message == "plugin testgood: tick failed (1)");
  CHECK(r.value()->tick(percept(1), a).ok());  // still usable afterwards
}

TEST_CASE("a plugin with another ABI version is refused with one clear line") {
  saccade::core::ParamRegistry reg;
  auto r = AgentPlugin::load(PLUGIN_ABI999, reg);
  REQUIRE_FALSE(r.ok());
  const std::string file = fs::path(PLUGIN_ABI999).filename().string();
  CHECK(r.error().message == "plugin " + file + ": ABI version 999, host speaks " + std::to_string(SACCADE_AGENT_ABI_VERSION));
  CHECK(r.error().message.find('\n') == std::string::npos);
  CHECK(reg.params().empty());
}

TEST_CASE("a plugin whose API table is shorter than the host needs is refused") {
  saccade::core::ParamRegistry reg;
  auto r = AgentPlugin::load(PLUGIN_SMALLTABLE, reg);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("API table of 16 bytes, host needs") != std::string::npos);
}

TEST_CASE("a library without the entry symbol and a file that is not a library are refused") {
  saccade::core::ParamRegistry reg;
  auto noEntry = AgentPlugin::load(PLUGIN_NOENTRY, reg);
  REQUIRE_FALSE(noEntry.ok());
  CHECK(noEntry.error().message.find("no saccade_agent_entry symbol") != std::string::npos);

  const fs::path dir = scratchDir("notalib");
  const fs::path bogus = dir / "libsaccade_agent_bogus.so";
  std::ofstream(bogus) << "this is text, not an ELF file\n";
  auto notLib = AgentPlugin::load(bogus.string(), reg);
  REQUIRE_FALSE(notLib.ok());
  CHECK(notLib.error().message.rfind("plugin libsaccade_agent_bogus.so: cannot load: ", 0) == 0);
  CHECK(notLib.error().message.find('\n') == std::string::npos);

  auto missing = AgentPlugin::load((dir / "nope.so").string(), reg);
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message.find("no such file") != std::string::npos);
  auto badName = AgentPlugin::load("Bad Name!", reg);
  REQUIRE_FALSE(badName.ok());
}

TEST_CASE("names resolve through SACCADE_AGENT_PATH") {
  const fs::path dir = scratchDir("search");
  installPlugin(PLUGIN_GOOD_V1, dir / "libsaccade_agent_testgood.so");
  saccade::core::ParamRegistry reg;
  ::setenv("SACCADE_AGENT_PATH", ("/nonexistent:" + dir.string()).c_str(), 1);
  auto r = AgentPlugin::load("testgood", reg);
  auto none = AgentPlugin::load("nosuchagent", reg);
  ::unsetenv("SACCADE_AGENT_PATH");
  REQUIRE_MESSAGE(r.ok(), (r.ok() ? "" : r.error().message));
  CHECK(r.value()->path() == (dir / "libsaccade_agent_testgood.so").string());
  REQUIRE_FALSE(none.ok());
  CHECK(none.error().message.find("libsaccade_agent_nosuchagent.so not found in") != std::string::npos);
}

TEST_CASE("reload picks up a rebuilt plugin without restarting the host") {
  const fs::path dir = scratchDir("reload");
  const fs::path so = dir / "libsaccade_agent_testgood.so";
  installPlugin(PLUGIN_GOOD_V1, so);
  saccade::core::ParamRegistry reg;
  auto r = AgentPlugin::load(so.string(), reg);
  REQUIRE(r.ok());
  AgentPlugin& p = *r.value();
  REQUIRE(reg.setNumber("agent.testgood.press_ms", 50.0).ok());
  saccade_action a{};
  REQUIRE(p.tick(percept(1), a).ok());
  REQUIRE(p.tick(percept(2), a).ok());
  CHECK(note(a, "version") == "1");
  CHECK(note(a, "ticks") == "2");

  installPlugin(PLUGIN_GOOD_V2, so);  // "rebuilt"
  const auto s = p.reload();
  REQUIRE_MESSAGE(s.ok(), (s.ok() ? "" : s.error().message));
  CHECK(p.reloadCount() == 1);
  REQUIRE(p.tick(percept(3), a).ok());
  CHECK(note(a, "version") == "2");        // the new code runs
  CHECK(note(a, "ticks") == "1");          // a fresh instance
  CHECK(a.keys[0].duration_ns == 50'000'000);  // the registry value survived the reload
  CHECK(p.declaredParams().size() == 20);  // declared again (identical specs are accepted)

  // A reload that fails (the file became garbage) leaves the plugin unloaded, with one error line.
  std::ofstream(dir / "garbage.so") << "garbage\n";
  fs::rename(dir / "garbage.so", so);
  const auto bad = p.reload();
  REQUIRE_FALSE(bad.ok());
  CHECK_FALSE(p.loaded());
  CHECK_FALSE(p.tick(percept(4), a).ok());
}
