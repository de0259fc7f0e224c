// NotePad: the Active Script NotePad of the task working memory (tWM, thesis 3.3.3): ordered
// key -> value (text or number) entries the agent reads and writes, exported each frame as
// saccade_note entries for the host's inspector. Not thread-safe (the agent thread only).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "saccade/agent.h"

namespace saccade::agent::sdk {

class NotePad {
 public:
  void set(std::string_view key, std::string_view text);
  void set(std::string_view key, double number, int decimals = 3);
  bool has(std::string_view key) const { return find(key) != nullptr; }
  // The number stored under key (set as a number, or text that parses as one).
  std::optional<double> number(std::string_view key) const;
  std::optional<std::string> text(std::string_view key) const;
  void erase(std::string_view key);
  void clear() { m_entries.clear(); }
  size_t size() const { return m_entries.size(); }
  // Copies up to maxNotes entries (keys/values truncated to the fixed C arrays, NUL-terminated)
  // into notes; returns how many were written.
  uint32_t exportTo(saccade_note* notes, uint32_t maxNotes) const;
  // Appends to the action's notes after any already there (up to SACCADE_MAX_NOTES); returns the count added.
  uint32_t appendTo(saccade_action& action) const;

 private:
  struct Entry {
    std::string key, text;
    std::optional<double> number;
  };
  const Entry* find(std::string_view key) const;
  Entry& slot(std::string_view key);
  std::vector<Entry> m_entries;  // insertion order = inspector order
};

}  // namespace saccade::agent::sdk
