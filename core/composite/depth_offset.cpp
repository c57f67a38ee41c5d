#include "composite/depth_offset.h"

#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace impasto {

namespace {

// Maps a double to an unsigned integer with the same order (negative numbers reversed).
uint64_t sortable_bits(double value) {
  uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return (bits & 0x8000000000000000ull) ? ~bits : bits | 0x8000000000000000ull;
}

struct Keyed {
  uint64_t key;
  uint32_t index;
};

// Stable least-significant-digit radix sort on 11-bit digits; digits that every key shares
// (the high bits of depths in a narrow range) are skipped.
void radix_sort(FrameVector<Keyed>& items) {
  constexpr int kBits = 11;
  constexpr size_t kBuckets = size_t(1) << kBits;
  FrameVector<Keyed> scratch(items.size());
  for (int shift = 0; shift < 64; shift += kBits) {
    std::array<size_t, kBuckets> count{};
    for (const Keyed& item : items) ++count[(item.key >> shift) & (kBuckets - 1)];
    if (count[(items.front().key >> shift) & (kBuckets - 1)] == items.size()) continue;
    size_t offset = 0;
    for (size_t& c : count) {
      const size_t n = c;
      c = offset;
      offset += n;
    }
    for (const Keyed& item : items) scratch[count[(item.key >> shift) & (kBuckets - 1)]++] = item;
    items.swap(scratch);
  }
}

}  // namespace

FrameVector<uint32_t> depth_offset_order(const SplatList& splats, double offset_per_stroke) {
  if (!std::isfinite(offset_per_stroke) || offset_per_stroke < 0.0)
    throw std::invalid_argument("depth offset per stroke must be a non-negative number");
  FrameVector<uint32_t> order(splats.size());
  if (splats.empty()) return order;
  FrameVector<Keyed> items(splats.size());
  for (size_t i = 0; i < splats.size(); ++i)
    items[i] = {sortable_bits(offset_depth(splats[i], offset_per_stroke)), uint32_t(i)};
  radix_sort(items);
  for (size_t i = 0; i < items.size(); ++i) order[i] = items[i].index;
  return order;
}

}  // namespace impasto
