// The SDK's C++ wrapper without dlopen: the trampolines of makeAgentApi<T> (exceptions stop at the
// boundary, create failures return NULL), Percept views and the Action builder's bounds checks.
#include <doctest/doctest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "sdk/Agent.h"

using namespace saccade::agent::sdk;

namespace {

struct Calls {
  std::vector<std::string> logs;
  std::vector<std::string> declared;
};

int declareParam(void* h, const char* name, int32_t, double, double, double, const char*, const char*) {
  static_cast<Calls*>(h)->declared.push_back(name);
  return std::string(name) == "bad" ? 1 : 0;
}
double getParam(void*, const char* name) { return std::string(name) == "k" ? 2.5 : __builtin_nan(""); }
void logMessage(void* h, int32_t, const char* m) { static_cast<Calls*>(h)->logs.push_back(m); }

class Probe final : public Agent {
 public:
  void declareParams(Host& h) override {
    okDeclare = h.declareFloat("k", 1, 0, 10, "", "");
    badDeclare = h.declareInt("bad", 1, 0, 10, "", "");
  }
  void tick(const Percept& p, Action& a) override {
    if (p.frameIndex() == 13) throw std::runtime_error("unlucky frame");
    if (p.frameIndex() == 14) throw 42;
    lines = p.lines().size();
    objects = p.objects().size();
    k = host().number("k", -1);
    missing = host().number("missing", -1);
    for (int i = 0; i < 6; ++i) a.press();
    a.hold(0);           // refused: a hold needs a duration
    for (int i = 0; i < 60; ++i) {
      std::string key = "n";  // appended: GCC 12 warns falsely (-Wrestrict) on "n" + std::string
      key += std::to_string(i);
      a.note(key, static_cast<double>(i));
    }
    dropped = a.dropped();
  }
  bool okDeclare = false, badDeclare = true;
  size_t lines = 0, objects = 0;
  double k = 0, missing = 0;
  uint32_t dropped = 0;
};

struct Throws final : public Agent {
  Throws() { throw std::runtime_error("no memory for you"); }
  void tick(const Percept&, Action&) override {}
};

}  // namespace

TEST_CASE("trampolines: create declares, tick fills the action within bounds, exceptions return 1") {
  static const saccade_agent_api api = detail::makeAgentApi<Probe>("probe", "rooftop");
  CHECK(api.abi_version == SACCADE_AGENT_ABI_VERSION);
  CHECK(api.struct_size == sizeof(saccade_agent_api));
  Calls calls;
  const saccade_host host{sizeof(saccade_host), &calls, declareParam, getParam, logMessage};
  void* inst = api.create(&host, 3);
  REQUIRE(inst != nullptr);
  auto* probe = static_cast<Probe*>(inst);
  CHECK(probe->okDeclare);
  CHECK_FALSE(probe->badDeclare);
  CHECK(probe->seed() == 3);

  saccade_line lines[2]{};
  saccade_object objs[3]{};
  saccade_percept p{};
  p.struct_size = sizeof p;
  p.lines = lines;
  p.line_count = 2;
  p.objects = objs;
  p.object_count = 3;
  saccade_action a{};
  CHECK(api.tick(inst, &p, &a) == 3);  // struct_size not set: refused, not misread
  a.struct_size = sizeof a;
  CHECK(api.tick(inst, &p, &a) == 0);
  CHECK(probe->lines == 2);
  CHECK(probe->objects == 3);
  CHECK(probe->k == 2.5);
  CHECK(probe->missing == -1);  // NaN from the host -> the fallback
  CHECK(a.key_count == SACCADE_MAX_KEY_EVENTS);
  CHECK(a.note_count == SACCADE_MAX_NOTES);
  CHECK(probe->dropped == (6 - SACCADE_MAX_KEY_EVENTS) + (60 - SACCADE_MAX_NOTES));
  CHECK(std::string(a.notes[1].value) == "1.000");

  p.frame_index = 13;
  CHECK(api.tick(inst, &p, &a) == 1);
  REQUIRE_FALSE(calls.logs.empty());
  CHECK(calls.logs.back() == "tick: unlucky frame");
  p.frame_index = 14;
  CHECK(api.tick(inst, &p, &a) == 1);
  CHECK(calls.logs.back() == "tick: unknown exception");
  CHECK(api.tick(inst, nullptr, &a) != 0);
  api.reset(inst);
  api.destroy(inst);
}

TEST_CASE("a constructor that throws makes create() return NULL with a log line") {
  static const saccade_agent_api api = detail::makeAgentApi<Throws>("throws", "rooftop");
  Calls calls;
  const saccade_host host{sizeof(saccade_host), &calls, declareParam, getParam, logMessage};
  CHECK(api.create(&host, 1) == nullptr);
  REQUIRE(calls.logs.size() == 1);
  CHECK(calls.logs[0] == "create: no memory for you");
  CHECK(api.create(nullptr, 1) == nullptr);  // no host at all: still no crash
  const saccade_host small{8, &calls, declareParam, getParam, logMessage};
  CHECK(api.create(&small, 1) == nullptr);   // a host table shorter than this plugin needs
}
