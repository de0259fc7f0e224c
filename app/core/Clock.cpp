// Implementation of the monotonic clock (Clock.h).
#include "core/Clock.h"

#include <chrono>

namespace saccade::core {

int64_t monotonicNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace saccade::core
