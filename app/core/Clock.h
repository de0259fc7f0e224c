// The one clock: monotonic nanoseconds. Live mode reads the steady clock; headless evaluation
// advances a virtual clock explicitly (DESIGN.md timing model). Not thread-safe for advance().
#pragma once

#include <cstdint>

namespace saccade::core {

// Steady-clock time in ns since an arbitrary epoch.
int64_t monotonicNs();
// CPU time of the whole process (all threads, lavapipe's and OpenCV's included) in ns: on a shared
// machine the fairer cost of a benchmark than wall time.
int64_t processCpuNs();
inline double processCpuMs() { return static_cast<double>(processCpuNs()) * 1e-6; }
// CPU time of the calling thread in ns: the cost of one thread's work, whatever else shares the cores.
int64_t threadCpuNs();

class Clock {
 public:
  static Clock real() { return Clock(false); }
  static Clock virtualAt(int64_t startNs = 0) { Clock c(true); c.m_virtualNs = startNs; return c; }

  int64_t nowNs() const { return m_virtual ? m_virtualNs : monotonicNs(); }
  bool isVirtual() const { return m_virtual; }
  // Virtual clocks only: moves time forward by dtNs (ignored for the real clock).
  void advance(int64_t dtNs) { if (m_virtual) m_virtualNs += dtNs; }

 private:
  explicit Clock(bool isVirtualClock) : m_virtual(isVirtualClock) {}
  bool m_virtual;
  int64_t m_virtualNs = 0;
};

}  // namespace saccade::core
