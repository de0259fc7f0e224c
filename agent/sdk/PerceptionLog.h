// PerceptionLog: the agent's own record of what it perceived per processed frame (thesis 3.4.3,
// "collecting jump trajectories"); written by the agent, read by `saccade fit-jumps`.
// Format (text, one record a line, '#' lines are comments):
//   # saccade-perception-log 1
//   t_ns,runner_found,runner_x,runner_y,scroll_y,speed_px_s,jump_held,press_ns
// t_ns: capture time (ns); runner_x/y: runner centroid as perceived (working px, y down);
// scroll_y: the scene's cumulative vertical scroll as perceived (working px; world y = runner_y +
// scroll_y up to a constant; 0 if the agent does not track it); speed_px_s: the SpeedEstimator's
// output (working px/s); jump_held: 1 while the jump key is down at capture time; press_ns: duration
// of a HOLD the agent issued on this frame (0 otherwise; fit-jumps looks up to 3 frames before the
// first held frame for it, else it measures the held frames).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "core/Result.h"

namespace saccade::agent::sdk {

struct PerceptionRecord {
  int64_t tNs = 0;
  bool runnerFound = false;
  double runnerX = 0, runnerY = 0;  // working px
  double scrollY = 0;               // working px
  double speedPxPerS = 0;           // working px/s
  bool jumpHeld = false;
  int64_t pressNs = 0;
};

inline constexpr const char* kPerceptionLogMagic = "# saccade-perception-log 1";
inline constexpr const char* kPerceptionLogColumns = "t_ns,runner_found,runner_x,runner_y,scroll_y,speed_px_s,jump_held,press_ns";

// Appends records to a file; each line is flushed so a crash loses nothing already written.
class PerceptionLogWriter {
 public:
  PerceptionLogWriter() = default;
  ~PerceptionLogWriter() { close(); }
  PerceptionLogWriter(const PerceptionLogWriter&) = delete;
  PerceptionLogWriter& operator=(const PerceptionLogWriter&) = delete;
  core::Status open(const std::string& path);  // truncates, writes the header
  bool isOpen() const { return m_file != nullptr; }
  void write(const PerceptionRecord& r);
  void close();
  static std::string formatLine(const PerceptionRecord& r);

 private:
  std::FILE* m_file = nullptr;
};

// Reads a whole log. Errors (BadInput) name the file and line: "run.log:17: expected 8 fields".
core::Result<std::vector<PerceptionRecord>> readPerceptionLog(const std::string& path);
core::Result<std::vector<PerceptionRecord>> parsePerceptionLog(const std::string& text, const std::string& sourceName);

}  // namespace saccade::agent::sdk
