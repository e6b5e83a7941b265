#pragma once
// FNV-1a, for determinism hashes and file digests: the same value on every build and platform.

#include <cstdint>
#include <cstring>
#include <string_view>

namespace apprentice::engine {

/// Accumulates a 64-bit FNV-1a hash. Thread contract: a value.
class Fnv1a {
 public:
  /// One 64-bit word at a time (the determinism hashes of rollouts and recordings).
  void AddWord(uint64_t word) { h_ = (h_ ^ word) * kPrime; }
  /// A double by its bit pattern, so any change in the last bit changes the hash.
  void AddDouble(double x) {
    uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    AddWord(bits);
  }
  /// Byte by byte (the classic FNV-1a of a text).
  void AddBytes(std::string_view bytes) {
    for (unsigned char c : bytes) AddWord(c);
  }
  uint64_t Value() const { return h_; }

 private:
  static constexpr uint64_t kPrime = 1099511628211ULL;
  uint64_t h_ = 1469598103934665603ULL;
};

}  // namespace apprentice::engine
