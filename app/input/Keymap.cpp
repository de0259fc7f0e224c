// TOML keymaps (Keymap.h). Debian's toml++ is built with exceptions: parse errors are caught here.
#include "input/Keymap.h"

#include <fstream>
#include <sstream>

#include <toml++/toml.h>

namespace saccade::input {

using core::ErrorCode;
using core::makeError;

core::Result<Keymap> Keymap::parse(std::string_view text, const std::string& sourceName) {
  toml::table table;
  try {
    table = toml::parse(text, sourceName);
  } catch (const toml::parse_error& err) {
    return makeError(ErrorCode::BadInput, sourceName + ":" + std::to_string(err.source().begin.line) + ": " +
                                              std::string(err.description()));
  }
  Keymap map;
  map.game = table["game"].value_or(std::string());
  const toml::table* keys = table["keys"].as_table();
  if (!keys) return makeError(ErrorCode::BadInput, sourceName + ": no [keys] table");
  for (auto&& [name, node] : *keys) {
    const std::string at = sourceName + ":" + std::to_string(node.source().begin.line);
    const auto key = core::parseKey(name.str());
    if (!key) return makeError(ErrorCode::BadInput, at + ": unknown action '" + std::string(name.str()) + "' (known: JUMP, DASH, RESTART)");
    const auto keysym = node.value<std::string>();
    if (!keysym || keysym->empty())
      return makeError(ErrorCode::BadInput, at + ": '" + std::string(name.str()) + "' must be a keysym name such as \"x\"");
    map.keysyms[static_cast<size_t>(*key)] = *keysym;
  }
  return map;
}

core::Result<Keymap> Keymap::loadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(ErrorCode::BadInput, path + ": cannot open keymap file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

}  // namespace saccade::input
