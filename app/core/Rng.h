// The one seeded RNG source: xoshiro256** seeded through SplitMix64. Bit-identical on every
// platform (no std distributions, whose output is implementation-defined). Every random stream in
// Saccade derives from one logged run seed via Rng(seed).fork(streamId).
#pragma once

#include <cmath>
#include <cstdint>

namespace saccade::core {

inline uint64_t splitMix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class Rng {
 public:
  explicit Rng(uint64_t seed = 0) { reseed(seed); }

  void reseed(uint64_t seed) {
    uint64_t sm = seed;
    for (auto& word : m_s) word = splitMix64(sm);
  }

  // An independent stream derived from this generator's seed state and a stream id.
  Rng fork(uint64_t streamId) const {
    uint64_t mix = m_s[0] ^ (streamId * 0xD1B54A32D192ED03ull);
    return Rng(splitMix64(mix));
  }

  uint64_t next() {
    const uint64_t result = rotl(m_s[1] * 5, 7) * 9;
    const uint64_t t = m_s[1] << 17;
    m_s[2] ^= m_s[0];
    m_s[3] ^= m_s[1];
    m_s[1] ^= m_s[2];
    m_s[0] ^= m_s[3];
    m_s[2] ^= t;
    m_s[3] = rotl(m_s[3], 45);
    return result;
  }

  // Uniform in [0, 1) with 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [lo, hi] inclusive (lo <= hi).
  int64_t uniformInt(int64_t lo, int64_t hi) {
    const uint64_t span = static_cast<uint64_t>(hi - lo) + 1u;
    if (span == 0) return static_cast<int64_t>(next());  // full 64-bit range
    // Lemire-style rejection to avoid modulo bias.
    const uint64_t limit = UINT64_MAX - UINT64_MAX % span;
    uint64_t x;
    do { x = next(); } while (x >= limit);
    return lo + static_cast<int64_t>(x % span);
  }
  bool chance(double p) { return uniform() < p; }
  // Standard normal by Box-Muller (one value per call; deterministic).
  double normal() {
    double u1 = uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  double normal(double mean, double sigma) { return mean + sigma * normal(); }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t m_s[4]{};
};

}  // namespace saccade::core
