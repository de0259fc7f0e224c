// Keymap: a game's logical actions (core::Key: JUMP, DASH) -> X keysym names, read from
// assets/keymaps/<game>.toml. The agent presses logical keys; the KeySink looks them up here.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "core/Key.h"
#include "core/Result.h"

namespace saccade::input {

struct Keymap {
  std::string game;
  std::array<std::string, core::kKeyCount> keysyms;  // "" = the game has no such action

  const std::string& keysym(core::Key key) const { return keysyms[static_cast<size_t>(key)]; }

  // Errors (BadInput) name the file and line: "rooftop.toml:4: unknown action 'JUMPP' (known: JUMP, DASH, RESTART)".
  static core::Result<Keymap> parse(std::string_view text, const std::string& sourceName);
  static core::Result<Keymap> loadFile(const std::string& path);
};

}  // namespace saccade::input
