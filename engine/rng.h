#pragma once
// A seeded random number generator whose streams are identical on every platform and build
// (std::uniform_*_distribution is implementation-defined, so it is not used).

#include <cstdint>
#include <span>

namespace apprentice::engine {

/// xoshiro256** seeded through splitmix64. Thread contract: one instance per thread.
class Rng {
 public:
  explicit Rng(uint64_t seed);
  uint64_t Next();
  /// Uniform in [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  /// Uniform integer in [0, n); n > 0.
  int64_t UniformInt(int64_t n);
  /// Index drawn with probability proportional to weights (non-negative, positive sum).
  int Categorical(std::span<const double> weights);
  /// An independent stream derived from this one (for per-run or per-thread seeding).
  Rng Split();

 private:
  uint64_t s_[4];
};

}  // namespace apprentice::engine
