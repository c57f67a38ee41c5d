#pragma once
// A deterministic, counter-based random number generator: the n-th number of a stream
// depends only on (seed, stream, n), never on thread scheduling or on what was drawn before,
// so a frame renders to the same pixels alone or in a sequence.
#include <cstdint>

namespace impasto {

// SplitMix64 finaliser: a bijective 64-bit mix with full avalanche.
inline uint64_t mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

class HashRng {
 public:
  HashRng(uint64_t seed, uint64_t stream) : key_(mix64(seed ^ mix64(stream))) {}

  // Uniform in [0, 1), 53 bits, for counter n.
  double uniform(uint64_t n) const { return double(mix64(key_ + n) >> 11) * 0x1.0p-53; }

  // Uniform in [-1, 1) for counter n.
  double symmetric(uint64_t n) const { return 2.0 * uniform(n) - 1.0; }

 private:
  uint64_t key_;
};

}  // namespace impasto
