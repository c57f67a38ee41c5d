#include "composite/depth_offset.h"

#include <tbb/parallel_sort.h>

#include <cmath>
#include <stdexcept>

namespace impasto {

FrameVector<uint32_t> depth_offset_order(const SplatList& splats,
                                         double offset_per_stroke) {
  if (!std::isfinite(offset_per_stroke) || offset_per_stroke < 0.0)
    throw std::invalid_argument("depth offset per stroke must be a non-negative number");
  struct Key {
    double depth;
    uint32_t index;
    bool operator<(const Key& other) const {
      return depth < other.depth || (depth == other.depth && index < other.index);
    }
  };
  FrameVector<Key> keys(splats.size());
  for (size_t i = 0; i < splats.size(); ++i)
    keys[i] = {offset_depth(splats[i], offset_per_stroke), uint32_t(i)};
  tbb::parallel_sort(keys.begin(), keys.end());
  FrameVector<uint32_t> order(splats.size());
  for (size_t i = 0; i < keys.size(); ++i) order[i] = keys[i].index;
  return order;
}

}  // namespace impasto
