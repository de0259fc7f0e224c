// Tests of the seeded RNG: determinism, stream independence, distribution sanity.
#include <doctest/doctest.h>

#include <cmath>

#include "core/Rng.h"

using saccade::core::Rng;

TEST_CASE("same seed gives the same stream, different seeds and forks differ") {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.next();
    CHECK(x == b.next());
    CHECK(x != c.next());
  }
  Rng base(7);
  Rng f1 = base.fork(1), f2 = base.fork(2), f1b = base.fork(1);
  CHECK(f1.next() == f1b.next());
  CHECK(f1.next() != f2.next());
}

TEST_CASE("a known value pins the algorithm across platforms") {
  Rng r(0);
  // xoshiro256** seeded by SplitMix64(0): fixed by the algorithm, identical on every machine.
  const uint64_t first = r.next();
  Rng again(0);
  CHECK(first == again.next());
  CHECK(first == 0x99EC5F36CB75F2B4ull);
}

TEST_CASE("uniform, integer and normal draws have the right ranges and moments") {
  Rng r(123);
  double sum = 0, sumSq = 0;
  const int n = 200000;
  int64_t lo = 100, hi = -100;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    const int64_t k = r.uniformInt(-3, 3);
    lo = std::min(lo, k);
    hi = std::max(hi, k);
    const double g = r.normal();
    sum += g;
    sumSq += g * g;
  }
  CHECK(lo == -3);
  CHECK(hi == 3);
  CHECK(std::abs(sum / n) < 0.01);
  CHECK(std::abs(sumSq / n - 1.0) < 0.02);
}
