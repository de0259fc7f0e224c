// FixationHistory: the fixation part of the visual working memory (vWM): the last N gazes with their
// timestamps and what was found there. The agent's "where did I last see the runner" memory.
// Header-only, fixed capacity ring buffer; working px; not thread-safe (the agent thread only).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace saccade::agent::sdk {

struct Fixation {
  int64_t tNs = 0;        // capture time of the frame foveated at this gaze
  float x = 0, y = 0;     // gaze, working px
  uint32_t found = 0;     // bit mask of what was found (1u << saccade_object_class; agents may add bits)
  int32_t objectCount = 0;
};

class FixationHistory {
 public:
  explicit FixationHistory(size_t capacity = 64) : m_capacity(capacity ? capacity : 1) {}
  void push(const Fixation& f) {
    if (m_items.size() < m_capacity) m_items.push_back(f);
    else m_items[m_head] = f;
    m_head = (m_head + 1) % m_capacity;
  }
  void clear() { m_items.clear(); m_head = 0; }
  size_t size() const { return m_items.size(); }
  size_t capacity() const { return m_capacity; }
  // i = 0 is the newest fixation; i < size().
  const Fixation& recent(size_t i) const {
    const size_t n = m_items.size();
    return m_items[(m_head + m_capacity - 1 - i) % m_capacity % n];
  }
  // The newest fixation whose found mask has any of these bits.
  std::optional<Fixation> lastWith(uint32_t mask) const {
    for (size_t i = 0; i < m_items.size(); ++i)
      if (recent(i).found & mask) return recent(i);
    return std::nullopt;
  }

 private:
  size_t m_capacity;
  size_t m_head = 0;  // next slot to write once full
  std::vector<Fixation> m_items;
};

}  // namespace saccade::agent::sdk
