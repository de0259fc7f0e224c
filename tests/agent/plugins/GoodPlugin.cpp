// A tiny valid plugin for the loader tests, written with the SDK wrapper: declares parameters,
// counts ticks, echoes a parameter as a HOLD duration, floods overlays to exercise the bounds
// checks, and throws on frame_index -1 to exercise the exception barrier. TEST_PLUGIN_VERSION
// distinguishes the two builds the reload test swaps.
#include <stdexcept>
#include <string>

#include "sdk/Agent.h"
#include "sdk/NotePad.h"
#include "sdk/SdkParams.h"

namespace {

class TestAgent final : public saccade::agent::sdk::Agent {
 public:
  void declareParams(saccade::agent::sdk::Host& host) override {
    host.declareFloat("press_ms", 120.0, 10.0, 350.0, "ms", "hold duration echoed back by the test plugin");
    host.declareInt("overlays", 300, 0, 1000, "", "overlays to try to emit per tick");
    host.declareBool("verbose", false, "log every tick");
    saccade::agent::sdk::declareSpeedParams(host);
    saccade::agent::sdk::declarePlannerParams(host);
    saccade::agent::sdk::declareScreenParams(host);
  }
  void reset() override { m_ticks = 0; ++m_resets; }
  void tick(const saccade::agent::sdk::Percept& p, saccade::agent::sdk::Action& a) override {
    if (p.frameIndex() == -1) throw std::runtime_error("asked to fail");
    ++m_ticks;
    saccade::agent::sdk::readPlannerParams(host(), m_planner);
    if (host().flag("verbose")) host().info("tick");
    a.holdSeconds(host().number("press_ms", -1.0) / 1000.0);
    a.gaze(static_cast<float>(p.frameIndex()), static_cast<float>(p.lines().size() + p.objects().size()));
    const int64_t n = host().integer("overlays", 0);
    for (int64_t i = 0; i < n; ++i) a.cross(1.0f, 2.0f, 3.0f, 0xff0000ffu, 0, "x");
    m_pad.set("ticks", static_cast<double>(m_ticks), 0);
    m_pad.set("resets", static_cast<double>(m_resets), 0);
    m_pad.set("version", static_cast<double>(TEST_PLUGIN_VERSION), 0);
    m_pad.set("dropped", static_cast<double>(a.dropped()), 0);
    m_pad.set("clearance", m_planner.clearancePx, 1);
    m_pad.appendTo(a.raw());
  }

 private:
  int m_ticks = 0;
  int m_resets = 0;
  saccade::agent::sdk::NotePad m_pad;
  saccade::agent::sdk::JumpPlannerParams m_planner;
};

}  // namespace

SACCADE_DEFINE_AGENT(TestAgent, "testgood", "rooftop")
