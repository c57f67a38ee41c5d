#include "composite/depth_slices.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace impasto {

DepthSlice depth_slice(float begin, float end, const std::optional<MixedOrderSettings>& window) {
  if (!window) return {begin, end, begin, end};
  const double d = window->paint_order_window, b = window->paint_order_window_growth;
  const auto width = [&](double z) { return d + b * z; };  // d(z)
  const auto widened = [&](double z, double direction) {
    return float(z + direction * 1e-4 * (std::abs(z) + d));
  };
  const double back = double(end) + 0.5 * width(end);
  // Infinite ends stay infinite (a 0 * inf in width() would give NaN).
  const float read_begin = std::isinf(begin) ? begin : widened(begin - width(begin), -1.0);
  const float read_end = std::isinf(end) ? end : widened(back + 0.5 * width(back), 1.0);
  return {begin, end, read_begin, read_end};
}

std::vector<DepthSlice> plan_depth_slices(const std::vector<float>& sorted_depths,
                                          size_t max_fragments,
                                          const std::optional<MixedOrderSettings>& window) {
  const auto first = sorted_depths.begin(), last = sorted_depths.end();
  const float infinity = std::numeric_limits<float>::infinity();
  // The depths a slice reads.
  const auto read_count = [&](const DepthSlice& s) {
    return size_t(std::lower_bound(first, last, s.read_end) -
                  std::lower_bound(first, last, s.read_begin));
  };
  // The slice [begin, sorted_depths[k]) (k = size: to +inf).
  const auto slice_to = [&](float begin, size_t k) {
    return depth_slice(begin, k < sorted_depths.size() ? sorted_depths[k] : infinity, window);
  };
  std::vector<DepthSlice> slices;
  float begin = -infinity;
  size_t i = 0;
  while (i < sorted_depths.size()) {
    // The smallest slice holds the fragments at one depth; larger ones end at a later depth,
    // and read at least as much, so the last slice that fits is found by bisection.
    size_t fits = size_t(std::upper_bound(first, last, sorted_depths[i]) - first);
    if (read_count(slice_to(begin, fits)) > max_fragments)
      throw std::length_error(
          "a pixel holds " + std::to_string(read_count(slice_to(begin, fits))) +
          " fragments within one compositing window around depth " +
          std::to_string(sorted_depths[i]) + ", more than the fragment memory budget allows (" +
          std::to_string(max_fragments) +
          " fragments per thread): raise the budget or narrow the paint-order window");
    size_t too_far = sorted_depths.size() + 1;
    while (too_far - fits > 1) {
      const size_t middle = fits + (too_far - fits) / 2;
      if (read_count(slice_to(begin, middle)) <= max_fragments) fits = middle;
      else too_far = middle;
    }
    slices.push_back(slice_to(begin, fits));
    begin = slices.back().end;
    i = size_t(std::lower_bound(first, last, begin) - first);
  }
  return slices;
}

}  // namespace impasto
