// The C++ side of the plugin contract: derive from sdk::Agent, implement tick(), and put
// SACCADE_DEFINE_AGENT(MyAgent, "name", "game") in one .cpp of the MODULE library. The macro defines
// saccade_agent_entry and the C trampolines (agent.h), which catch every exception at the boundary
// and return non-zero. Percept is a read-only view of saccade_percept; Action a bounds-checked
// builder over saccade_action. Header-only. Threading: the host calls one instance from one thread.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <span>
#include <string>
#include <string_view>

#include "saccade/agent.h"

namespace saccade::agent::sdk {

// [SECTION] Host services: parameter declaration and reads, logging
class Host {
 public:
  Host() = default;
  explicit Host(const saccade_host* host) { if (host) m_host = *host; }
  bool attached() const { return m_host.declare_param != nullptr; }
  // Declares "agent.<plugin>.<name>" in the host registry; false on a bad/conflicting declaration.
  bool declareFloat(const char* name, double def, double lo, double hi, const char* unit, const char* help) {
    return declare(name, SACCADE_PARAM_FLOAT, def, lo, hi, unit, help);
  }
  bool declareInt(const char* name, int64_t def, int64_t lo, int64_t hi, const char* unit, const char* help) {
    return declare(name, SACCADE_PARAM_INT, static_cast<double>(def), static_cast<double>(lo),
                   static_cast<double>(hi), unit, help);
  }
  bool declareBool(const char* name, bool def, const char* help) {
    return declare(name, SACCADE_PARAM_BOOL, def ? 1.0 : 0.0, 0.0, 1.0, "", help);
  }
  // Current value; `fallback` when the host has none (not declared, or no host).
  double number(const char* name, double fallback = 0.0) const {
    if (!m_host.get_param) return fallback;
    const double v = m_host.get_param(m_host.host, name);
    return std::isnan(v) ? fallback : v;
  }
  int64_t integer(const char* name, int64_t fallback = 0) const {
    return static_cast<int64_t>(std::llround(number(name, static_cast<double>(fallback))));
  }
  bool flag(const char* name, bool fallback = false) const { return number(name, fallback ? 1.0 : 0.0) != 0.0; }
  void log(int level, const char* message) const {
    if (m_host.log) m_host.log(m_host.host, level, message);
  }
  void debug(const char* m) const { log(0, m); }
  void info(const char* m) const { log(1, m); }
  void warn(const char* m) const { log(2, m); }
  void error(const char* m) const { log(3, m); }

 private:
  bool declare(const char* name, int32_t type, double def, double lo, double hi, const char* unit, const char* help) {
    if (!m_host.declare_param) return false;
    return m_host.declare_param(m_host.host, name, type, def, lo, hi, unit ? unit : "", help ? help : "") == 0;
  }
  saccade_host m_host{};
};

// [SECTION] Percept: a read-only view, valid during tick() only
class Percept {
 public:
  explicit Percept(const saccade_percept& p) : m_p(p) {}
  const saccade_percept& raw() const { return m_p; }
  int64_t frameIndex() const { return m_p.frame_index; }
  int64_t captureNs() const { return m_p.t_capture_ns; }
  int64_t nowNs() const { return m_p.t_now_ns; }
  int workWidth() const { return m_p.work_width; }
  int workHeight() const { return m_p.work_height; }
  float gazeX() const { return m_p.gaze_x; }
  float gazeY() const { return m_p.gaze_y; }
  std::span<const saccade_line> lines() const {
    return m_p.lines ? std::span<const saccade_line>(m_p.lines, m_p.line_count) : std::span<const saccade_line>();
  }
  std::span<const saccade_object> objects() const {
    return m_p.objects ? std::span<const saccade_object>(m_p.objects, m_p.object_count)
                       : std::span<const saccade_object>();
  }
  uint32_t edgeCount() const { return m_p.edge_count; }
  uint32_t whitePixels() const { return m_p.white_pixels; }
  int frameWidth() const { return m_p.frame_width; }
  int frameHeight() const { return m_p.frame_height; }
  // RGBA8 source frame, or nullptr when the host did not attach it.
  const uint8_t* frameRgba() const { return m_p.frame_rgba; }
  bool keyHeld(int action) const { return action >= 0 && action < 32 && ((m_p.keys_held >> action) & 1) != 0; }

 private:
  const saccade_percept& m_p;
};

// [SECTION] Action: a builder with bounds checks against the fixed arrays of saccade_action
class Action {
 public:
  explicit Action(saccade_action& a) : m_a(a) {}
  saccade_action& raw() { return m_a; }
  // Keys. False when SACCADE_MAX_KEY_EVENTS are already queued (counted in dropped()).
  bool press(int action = SACCADE_ACTION_JUMP) { return key(action, SACCADE_KEY_PRESS, 0); }
  bool release(int action = SACCADE_ACTION_JUMP) { return key(action, SACCADE_KEY_RELEASE, 0); }
  // Press now; the host releases after exactly durationNs (> 0).
  bool hold(int64_t durationNs, int action = SACCADE_ACTION_JUMP) {
    return durationNs > 0 && key(action, SACCADE_KEY_HOLD, durationNs);
  }
  bool holdSeconds(double s, int action = SACCADE_ACTION_JUMP) {
    return std::isfinite(s) && hold(static_cast<int64_t>(std::llround(s * 1e9)), action);
  }
  void gaze(float x, float y) { m_a.next_gaze_x = x; m_a.next_gaze_y = y; }
  void requestRestart() { m_a.request_restart = 1; }
  void setGameOver(bool on) { m_a.game_over = on ? 1 : 0; }
  void setPaused(bool on) { m_a.paused = on ? 1 : 0; }
  // Overlays (working px, colour 0xRRGGBBAA). False when SACCADE_MAX_OVERLAYS are used.
  bool line(float x0, float y0, float x1, float y1, uint32_t rgba, int32_t group = 0, const char* label = nullptr) {
    return overlay(SACCADE_OVERLAY_LINE, x0, y0, x1, y1, 0, rgba, group, label);
  }
  bool cross(float x, float y, float halfSize, uint32_t rgba, int32_t group = 0, const char* label = nullptr) {
    return overlay(SACCADE_OVERLAY_CROSS, x, y, x, y, halfSize, rgba, group, label);
  }
  bool circle(float x, float y, float radius, uint32_t rgba, int32_t group = 0, const char* label = nullptr) {
    return overlay(SACCADE_OVERLAY_CIRCLE, x, y, x, y, radius, rgba, group, label);
  }
  bool rect(float x0, float y0, float x1, float y1, uint32_t rgba, int32_t group = 0, const char* label = nullptr) {
    return overlay(SACCADE_OVERLAY_RECT, x0, y0, x1, y1, 0, rgba, group, label);
  }
  bool polylinePoint(float x, float y, uint32_t rgba, int32_t group) {
    return overlay(SACCADE_OVERLAY_POLYLINE_POINT, x, y, x, y, 0, rgba, group, nullptr);
  }
  // tWM inspector entries (truncated to the C arrays). False when SACCADE_MAX_NOTES are used.
  bool note(std::string_view key, std::string_view value) {
    if (m_a.note_count >= SACCADE_MAX_NOTES) { ++m_dropped; return false; }
    saccade_note& n = m_a.notes[m_a.note_count++];
    std::memset(&n, 0, sizeof n);
    std::memcpy(n.key, key.data(), std::min(key.size(), sizeof n.key - 1));
    std::memcpy(n.value, value.data(), std::min(value.size(), sizeof n.value - 1));
    return true;
  }
  bool note(std::string_view key, double value, int decimals = 3) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", std::clamp(decimals, 0, 12), value);
    return note(key, std::string_view(buf));
  }
  // Entries refused because an array was full (since this builder was made).
  uint32_t dropped() const { return m_dropped; }

 private:
  bool key(int action, int op, int64_t durationNs) {
    if (m_a.key_count >= SACCADE_MAX_KEY_EVENTS) { ++m_dropped; return false; }
    m_a.keys[m_a.key_count++] = saccade_key_event{action, op, durationNs};
    return true;
  }
  bool overlay(int kind, float x0, float y0, float x1, float y1, float size, uint32_t rgba, int32_t group,
               const char* label) {
    if (m_a.overlay_count >= SACCADE_MAX_OVERLAYS) { ++m_dropped; return false; }
    saccade_overlay& o = m_a.overlays[m_a.overlay_count++];
    std::memset(&o, 0, sizeof o);
    o.kind = kind; o.x0 = x0; o.y0 = y0; o.x1 = x1; o.y1 = y1; o.size = size; o.rgba = rgba; o.group = group;
    if (label) std::strncpy(o.label, label, sizeof o.label - 1);
    return true;
  }
  saccade_action& m_a;
  uint32_t m_dropped = 0;
};

// [SECTION] Agent: the base class of a C++ plugin
class Agent {
 public:
  virtual ~Agent() = default;
  // Called once after construction: declare every parameter here (host().declareFloat...).
  virtual void declareParams(Host& host) { (void)host; }
  // A new game starts: forget the previous one.
  virtual void reset() {}
  // One processed frame. Throwing is allowed: the trampoline catches it, logs it and returns 1.
  virtual void tick(const Percept& percept, Action& action) = 0;

  Host& host() { return m_host; }
  const Host& host() const { return m_host; }
  uint64_t seed() const { return m_seed; }
  // Set by the trampolines before declareParams(); not for plugin code.
  void attach(const saccade_host* host, uint64_t seed) { m_host = Host(host); m_seed = seed; }

 private:
  Host m_host;
  uint64_t m_seed = 0;
};

namespace detail {

inline void logException(Agent* a, const char* where, const char* what) {
  if (!a) return;
  std::string m = std::string(where) + ": " + (what ? what : "unknown exception");
  a->host().error(m.c_str());
}

template <class T>
struct Trampolines {
  static void* create(const saccade_host* host, uint64_t seed) noexcept {
    if (host && host->struct_size < sizeof(saccade_host)) return nullptr;  // an older, smaller host table
    T* agent = nullptr;
    try {
      agent = new T();
      agent->attach(host, seed);
      agent->declareParams(agent->host());
      return agent;
    } catch (const std::exception& e) {
      Host(host).error((std::string("create: ") + e.what()).c_str());
    } catch (...) {
      Host(host).error("create: unknown exception");
    }
    delete agent;
    return nullptr;
  }
  static void destroy(void* p) noexcept {
    try { delete static_cast<T*>(p); } catch (...) {}
  }
  static void reset(void* p) noexcept {
    if (!p) return;
    T* a = static_cast<T*>(p);
    try { a->reset(); }
    catch (const std::exception& e) { logException(a, "reset", e.what()); }
    catch (...) { logException(a, "reset", nullptr); }
  }
  static int tick(void* p, const saccade_percept* percept, saccade_action* out) noexcept {
    if (!p || !percept || !out) return 2;
    // A host built against an older, shorter contract: fields this plugin reads would be missing.
    if (percept->struct_size < sizeof(saccade_percept) || out->struct_size < sizeof(saccade_action)) return 3;
    T* a = static_cast<T*>(p);
    try {
      Percept view(*percept);
      Action action(*out);
      a->tick(view, action);
      return 0;
    } catch (const std::exception& e) {
      logException(a, "tick", e.what());
    } catch (...) {
      logException(a, "tick", nullptr);
    }
    return 1;
  }
};

// The API table for T, by value: the macro stores it in a namespace-scope static of the plugin's
// own translation unit (no function-local or template static, which GCC would emit as a
// STB_GNU_UNIQUE symbol that keeps the library from ever unloading and so defeats reload()).
template <class T>
constexpr saccade_agent_api makeAgentApi(const char* name, const char* game) noexcept {
  return saccade_agent_api{SACCADE_AGENT_ABI_VERSION, static_cast<uint32_t>(sizeof(saccade_agent_api)), name, game,
                           &Trampolines<T>::create, &Trampolines<T>::destroy, &Trampolines<T>::reset,
                           &Trampolines<T>::tick};
}

}  // namespace detail
}  // namespace saccade::agent::sdk

// Defines the plugin's entry point for ClassName (default-constructible, derived from sdk::Agent).
// Use it once, at namespace scope, in one .cpp of the plugin.
#define SACCADE_DEFINE_AGENT(ClassName, NameLiteral, GameLiteral)                                       \
  static const saccade_agent_api saccadeAgentApiTable_ =                                                \
      ::saccade::agent::sdk::detail::makeAgentApi<ClassName>(NameLiteral, GameLiteral);                 \
  extern "C" SACCADE_AGENT_EXPORT const saccade_agent_api* saccade_agent_entry(void) { return &saccadeAgentApiTable_; }
