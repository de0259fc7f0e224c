// The one logging path: leveled lines to stderr, "saccade: <level>: message". Thread-safe.
// Level from SACCADE_LOG=debug|info|warn|error (default info) or setLogLevel().
#pragma once

#include <sstream>
#include <string_view>

namespace saccade::core {

enum class LogLevel { Debug = 0, Info = 1, Warn = 2, Error = 3, Off = 4 };

void setLogLevel(LogLevel level);
LogLevel logLevel();
void logLine(LogLevel level, std::string_view message);

template <class... Args>
void log(LogLevel level, const Args&... args) {
  if (level < logLevel()) return;
  std::ostringstream s;
  (s << ... << args);
  logLine(level, s.str());
}
template <class... Args> void logDebug(const Args&... a) { log(LogLevel::Debug, a...); }
template <class... Args> void logInfo(const Args&... a) { log(LogLevel::Info, a...); }
template <class... Args> void logWarn(const Args&... a) { log(LogLevel::Warn, a...); }
template <class... Args> void logError(const Args&... a) { log(LogLevel::Error, a...); }

}  // namespace saccade::core
