// NotePad implementation (see NotePad.h).
#include "sdk/NotePad.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstring>

namespace saccade::agent::sdk {

const NotePad::Entry* NotePad::find(std::string_view key) const {
  for (const Entry& e : m_entries)
    if (e.key == key) return &e;
  return nullptr;
}

NotePad::Entry& NotePad::slot(std::string_view key) {
  for (Entry& e : m_entries)
    if (e.key == key) return e;
  m_entries.push_back(Entry{std::string(key), {}, std::nullopt});
  return m_entries.back();
}

void NotePad::set(std::string_view key, std::string_view text) {
  Entry& e = slot(key);
  e.text = std::string(text);
  e.number.reset();
}

void NotePad::set(std::string_view key, double number, int decimals) {
  Entry& e = slot(key);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", std::clamp(decimals, 0, 12), number);
  e.text = buf;
  e.number = number;
}

std::optional<double> NotePad::number(std::string_view key) const {
  const Entry* e = find(key);
  if (!e) return std::nullopt;
  if (e->number) return e->number;
  double v = 0;
  const char* b = e->text.data();
  const auto r = std::from_chars(b, b + e->text.size(), v);
  if (r.ec != std::errc() || r.ptr != b + e->text.size()) return std::nullopt;
  return v;
}

std::optional<std::string> NotePad::text(std::string_view key) const {
  const Entry* e = find(key);
  if (!e) return std::nullopt;
  return e->text;
}

void NotePad::erase(std::string_view key) {
  m_entries.erase(std::remove_if(m_entries.begin(), m_entries.end(), [&](const Entry& e) { return e.key == key; }),
                  m_entries.end());
}

uint32_t NotePad::exportTo(saccade_note* notes, uint32_t maxNotes) const {
  uint32_t n = 0;
  for (const Entry& e : m_entries) {
    if (n >= maxNotes) break;
    saccade_note& out = notes[n++];
    std::memset(&out, 0, sizeof out);
    std::memcpy(out.key, e.key.data(), std::min(e.key.size(), sizeof out.key - 1));
    std::memcpy(out.value, e.text.data(), std::min(e.text.size(), sizeof out.value - 1));
  }
  return n;
}

uint32_t NotePad::appendTo(saccade_action& action) const {
  if (action.note_count >= SACCADE_MAX_NOTES) return 0;
  const uint32_t n = exportTo(action.notes + action.note_count, SACCADE_MAX_NOTES - action.note_count);
  action.note_count += n;
  return n;
}

}  // namespace saccade::agent::sdk
