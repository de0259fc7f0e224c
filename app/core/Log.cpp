// Implementation of the logging path (Log.h).
#include "core/Log.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace saccade::core {
namespace {

LogLevel initialLevel() {
  const char* env = std::getenv("SACCADE_LOG");
  if (!env) return LogLevel::Info;
  if (!std::strcmp(env, "debug")) return LogLevel::Debug;
  if (!std::strcmp(env, "warn")) return LogLevel::Warn;
  if (!std::strcmp(env, "error")) return LogLevel::Error;
  if (!std::strcmp(env, "off")) return LogLevel::Off;
  return LogLevel::Info;
}

std::atomic<LogLevel>& levelRef() {
  static std::atomic<LogLevel> level{initialLevel()};
  return level;
}

}  // namespace

void setLogLevel(LogLevel level) { levelRef().store(level); }
LogLevel logLevel() { return levelRef().load(); }

void logLine(LogLevel level, std::string_view message) {
  static std::mutex mutex;
  static const char* const kNames[] = {"debug", "info", "warning", "error"};
  if (level < logLevel() || level == LogLevel::Off) return;
  std::lock_guard lock(mutex);
  std::fprintf(stderr, "saccade: %s: %.*s\n", kNames[static_cast<int>(level)],
               static_cast<int>(message.size()), message.data());
}

}  // namespace saccade::core
