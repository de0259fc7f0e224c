// Logical game keys (the agent says JUMP; RESTART is the host's, pressed to leave a game-over screen;
// the per-game keymap says which keysym each is) and the timestamped key events that KeySinks
// report and recordings store (Agent -> KeySink -> Recorder).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace saccade::core {

enum class Key : uint8_t { Jump = 0, Dash = 1, Restart = 2 };
inline constexpr int kKeyCount = 3;

inline std::string_view keyName(Key key) {
  return key == Key::Jump ? "JUMP" : key == Key::Dash ? "DASH" : "RESTART";
}
inline std::optional<Key> parseKey(std::string_view name) {
  if (name == "JUMP") return Key::Jump;
  if (name == "DASH") return Key::Dash;
  if (name == "RESTART") return Key::Restart;
  return std::nullopt;
}

struct KeyEvent {
  int64_t tNs = 0;     // when the event was sent (core::monotonicNs)
  Key key = Key::Jump;
  bool down = false;   // true: press, false: release
};

}  // namespace saccade::core
