#include "base/hash_rng.h"

#include <gtest/gtest.h>

#include <bitset>
#include <cmath>

namespace impasto {
namespace {

TEST(HashRng, SameSeedStreamAndCounterGiveSameValue) {
  const HashRng a(42, 7), b(42, 7);
  for (uint64_t n = 0; n < 1000; ++n) {
    EXPECT_EQ(a.uniform(n), b.uniform(n));
    EXPECT_EQ(a.symmetric(n), b.symmetric(n));
  }
  // Counter-based: the order of the draws does not matter.
  const double late = a.uniform(999);
  for (uint64_t n = 0; n < 10; ++n) a.uniform(n);
  EXPECT_EQ(a.uniform(999), late);
}

TEST(HashRng, DifferentSeedsOrStreamsDiffer) {
  const HashRng a(1, 0), b(2, 0), c(1, 1);
  int same_seed = 0, same_stream = 0;
  for (uint64_t n = 0; n < 1000; ++n) {
    same_seed += a.uniform(n) == b.uniform(n);
    same_stream += a.uniform(n) == c.uniform(n);
  }
  EXPECT_EQ(same_seed, 0);
  EXPECT_EQ(same_stream, 0);
  // Neighbouring counters are unrelated too.
  int equal_neighbours = 0;
  for (uint64_t n = 0; n < 1000; ++n) equal_neighbours += a.uniform(n) == a.uniform(n + 1);
  EXPECT_EQ(equal_neighbours, 0);
}

TEST(HashRng, UniformIsUniformInUnitInterval) {
  const HashRng rng(123456789, 3);
  constexpr int kDraws = 100000, kBins = 10;
  double sum = 0.0, sum2 = 0.0;
  int bins[kBins] = {};
  for (int n = 0; n < kDraws; ++n) {
    const double x = rng.uniform(uint64_t(n));
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
    const double s = rng.symmetric(uint64_t(n));
    ASSERT_GE(s, -1.0);
    ASSERT_LT(s, 1.0);
    sum += x;
    sum2 += x * x;
    ++bins[int(x * kBins)];
  }
  const double mean = sum / kDraws, variance = sum2 / kDraws - mean * mean;
  // Standard error of the mean: sqrt(1/12 / 1e5) = 0.0009; allow 5 of them.
  EXPECT_NEAR(mean, 0.5, 0.0046);
  EXPECT_NEAR(variance, 1.0 / 12.0, 0.003);
  // Each bin holds 1e4 +- 95 (one standard deviation); allow 5.
  for (const int count : bins) EXPECT_NEAR(count, kDraws / kBins, 475);
}

TEST(HashRng, Mix64Avalanches) {
  // Flipping one input bit flips about half of the output bits.
  double flipped = 0.0;
  int trials = 0;
  for (uint64_t x = 1; x < 200; ++x)
    for (int bit = 0; bit < 64; ++bit, ++trials)
      flipped += std::bitset<64>(mix64(x) ^ mix64(x ^ (1ull << bit))).count();
  EXPECT_NEAR(flipped / trials, 32.0, 0.5);
}

}  // namespace
}  // namespace impasto
