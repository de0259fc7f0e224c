// Session (app/host/Session.h) without a window, cpu backend: a parameter edit changes the pipeline
// output on the next frame; a corrupt preset is an error value and the session keeps running;
// frame stepping in a .srec lands on the exact frame with the recorded pixels; a cut .srec plays.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "host/Session.h"
#include "record/RecordingReader.h"

using namespace saccade;

namespace {

std::unique_ptr<host::Session> makeSession(core::ParamRegistry& params) {
  setenv("SACCADE_AGENT_PATH", SACCADE_BINARY_DIR "/lib", 0);
  host::SessionOptions o;
  o.backend = vision::Backend::Cpu;
  o.seed = 3;
  o.realClock = false;  // each update() advances the game by one 60 Hz frame: reproducible
  auto s = host::Session::create(o, params, "", {"vision.width=512", "vision.height=128"});
  REQUIRE_MESSAGE(s.ok(), (s.ok() ? "" : s.error().message));
  return std::move(s.value());
}

std::string tempDir(const char* name) {
  const auto d = std::filesystem::temp_directory_path() / (std::string("saccade_ui_") + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

}  // namespace

TEST_CASE("session: a parameter edit changes the pipeline output on the next frame") {
  core::ParamRegistry params;
  auto s = makeSession(params);
  s->post(host::cmd::SetPaused{true});
  s->post(host::cmd::Rerun{});
  REQUIRE(s->update());
  const auto before = s->snapshot();
  REQUIRE(before);
  CHECK(before->bb.edgeCount > 100);
  s->post(host::cmd::SetParam{"edges.sobel_threshold", 7.5});
  CHECK(params.number("edges.sobel_threshold") == doctest::Approx(0.08));  // queued, not applied mid-frame
  s->post(host::cmd::Rerun{});
  REQUIRE(s->update());
  const auto after = s->snapshot();
  CHECK(after->serial == before->serial + 1);
  CHECK(params.number("edges.sobel_threshold") == doctest::Approx(7.5));
  CHECK(after->frame.index == before->frame.index);   // the same frame, re-run in place
  CHECK(after->bb.edgeCount < before->bb.edgeCount / 4);
  s->post(host::cmd::ResetParam{"edges.sobel_threshold"});
  s->post(host::cmd::Rerun{});
  REQUIRE(s->update());
  CHECK(s->snapshot()->bb.edgeCount == before->bb.edgeCount);
}

TEST_CASE("session: a corrupt preset is an error in the UI and the session keeps running") {
  core::ParamRegistry params;
  auto s = makeSession(params);
  const std::string dir = tempDir("preset");
  const std::string bad = dir + "/bad.toml";
  std::ofstream(bad) << "[edges]\nsobel_threshold = 0.5\n[[[ this is not toml\n";
  const uint64_t rev = params.revision();
  s->post(host::cmd::LoadPreset{bad});
  REQUIRE(s->update());
  CHECK(s->lastError().find("bad.toml") != std::string::npos);
  CHECK(params.revision() == rev);  // nothing of the corrupt file was applied
  CHECK(params.number("edges.sobel_threshold") == doctest::Approx(0.08));
  const auto serial = s->snapshot()->serial;
  REQUIRE(s->update());
  CHECK(s->snapshot()->serial == serial + 1);
  // A good preset round-trips through save and load.
  s->post(host::cmd::SetParam{"edges.sobel_threshold", 0.5});
  s->post(host::cmd::SavePreset{dir + "/good.toml"});
  REQUIRE(s->update());
  s->post(host::cmd::ResetAll{});
  s->post(host::cmd::LoadPreset{dir + "/good.toml"});
  REQUIRE(s->update());
  CHECK(s->lastError().empty());
  CHECK(params.number("edges.sobel_threshold") == doctest::Approx(0.5));
  std::filesystem::remove_all(dir);
}

TEST_CASE("session: frame stepping in a .srec lands on the exact frame index with the recorded pixels") {
  const std::string dir = tempDir("frames");
  const std::string rec = dir + "/game.srec";
  REQUIRE(host::dumpRooftopFrames(rec, 12, 5).ok());
  auto reader = record::RecordingReader::open(rec);
  REQUIRE(reader.ok());
  REQUIRE(reader.value()->frames().size() == 12);
  auto recorded = [&](size_t i) {
    core::Frame f;
    REQUIRE(reader.value()->readFrame(i, f).ok());
    return f.rgba;
  };
  core::ParamRegistry params;
  auto s = makeSession(params);
  s->post(host::cmd::OpenRecording{rec});
  REQUIRE(s->update());
  CHECK(s->lastError().empty());
  REQUIRE(s->recording());
  CHECK(s->sourceKind() == host::SourceKind::Recording);
  CHECK(s->recordingLength() == 12);
  CHECK(s->snapshot()->sourceIndex == 0);
  s->post(host::cmd::Seek{7});
  REQUIRE(s->update());
  CHECK(s->currentIndex() == 7);
  CHECK(s->snapshot()->sourceIndex == 7);
  CHECK(s->snapshot()->frame.index == 7);
  CHECK(s->snapshot()->frame.tCaptureNs == 7 * 1'000'000'000LL / 60);
  CHECK(s->snapshot()->frame.rgba == recorded(7));
  CHECK(s->snapshot()->frame.rgba != recorded(6));  // the game scrolls: neighbouring frames differ
  CHECK(s->snapshot()->truth.valid);                // the truth rides in the PERCEPT chunks
  CHECK(s->snapshot()->truth.speedPxS > 0);
  s->post(host::cmd::StepOnce{});
  REQUIRE(s->update());
  CHECK(s->snapshot()->frame.index == 8);
  CHECK(s->snapshot()->frame.rgba == recorded(8));
  s->post(host::cmd::StepBack{});
  s->post(host::cmd::StepBack{});
  REQUIRE(s->update());
  CHECK(s->snapshot()->frame.index == 6);
  CHECK(s->snapshot()->frame.rgba == recorded(6));
  // Re-run: the same frame again (same pixels, same gaze); only parameters could differ.
  const auto serial = s->snapshot()->serial;
  const auto gaze = s->snapshot()->bb.gaze;
  s->post(host::cmd::Rerun{});
  REQUIRE(s->update());
  CHECK(s->snapshot()->serial == serial + 1);
  CHECK(s->snapshot()->frame.index == 6);
  CHECK(s->snapshot()->bb.gaze.x == gaze.x);
  s->post(host::cmd::Seek{0});
  s->post(host::cmd::StepBack{});  // clamps at the first frame
  REQUIRE(s->update());
  CHECK(s->snapshot()->frame.index == 0);
  s->post(host::cmd::Seek{99});
  REQUIRE(s->update());
  CHECK(s->snapshot()->frame.index == 11);
  CHECK_FALSE(s->update());  // paused on a recording: nothing new until asked
  s->post(host::cmd::Seek{9});
  s->post(host::cmd::SetPaused{false});  // playing: one recorded frame per update, pausing at the end
  REQUIRE(s->update());
  CHECK(s->snapshot()->frame.index == 9);
  REQUIRE(s->update());
  CHECK(s->snapshot()->frame.index == 10);
  REQUIRE(s->update());
  CHECK(s->snapshot()->frame.index == 11);
  CHECK_FALSE(s->update());
  CHECK(s->paused());
  // A live game ticks once per step while paused.
  s->post(host::cmd::UseGame{5});
  s->post(host::cmd::SetPaused{true});
  s->post(host::cmd::StepOnce{});
  REQUIRE(s->update());
  CHECK(s->sourceKind() == host::SourceKind::Game);
  CHECK(s->snapshot()->sourceIndex == 1);
  std::filesystem::remove_all(dir);
}

TEST_CASE("session: a cut .srec plays its intact frames and says what was lost") {
  const std::string dir = tempDir("cut");
  const std::string rec = dir + "/game.srec", cut = dir + "/cut.srec";
  REQUIRE(host::dumpRooftopFrames(rec, 10, 2).ok());
  const auto size = std::filesystem::file_size(rec);
  std::filesystem::copy_file(rec, cut);
  std::filesystem::resize_file(cut, size * 6 / 10);
  core::ParamRegistry params;
  auto s = makeSession(params);
  s->post(host::cmd::OpenRecording{cut});
  REQUIRE(s->update());
  REQUIRE(s->recording());
  INFO(s->lastError());
  CHECK(s->lastError().find("truncated at byte") != std::string::npos);
  CHECK(s->recordingDamage() == s->lastError());
  CHECK(s->recordingLength() > 0);
  CHECK(s->recordingLength() < 10);
  s->post(host::cmd::Seek{99});
  REQUIRE(s->update());
  CHECK(s->snapshot()->sourceIndex == s->recordingLength() - 1);
  CHECK(s->snapshot()->error.empty());
  // Garbage is not a recording: an error value, the session stays on its source.
  std::ofstream(dir + "/junk.srec") << "not a recording at all";
  s->post(host::cmd::OpenRecording{dir + "/junk.srec"});
  s->update();
  CHECK(s->lastError().find("not a Saccade recording") != std::string::npos);
  CHECK(s->recording());
  std::filesystem::remove_all(dir);
}

TEST_CASE("session: a missing recording or window is an error value") {
  core::ParamRegistry params;
  auto s = makeSession(params);
  s->post(host::cmd::OpenRecording{"/nonexistent/frames.srec"});
  s->update();
  CHECK(s->lastError().find("cannot open recording") != std::string::npos);
  CHECK_FALSE(s->recording());
  s->post(host::cmd::OpenWindow{""});
  s->update();
  CHECK(s->lastError().find("window") != std::string::npos);
  CHECK(s->sourceKind() == host::SourceKind::Game);
}
