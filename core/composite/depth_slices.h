#pragma once
// Depth slices of one pixel whose fragments do not fit the fragment memory budget. A tile over
// the budget is split down to single pixels (composite_tile_a_buffer); a pixel that is still
// over it is composited slice by slice in depth order. The replacement colour c''_i of
// mixed-order compositing (§2.2.5) depends only on fragments within d(z_i) of z_i: S(z) holds
// the fragments within d(z)/2 of z, and c'_i integrates S over γ d(z_i) <= d(z_i) around z_i.
// So the fragments of the depth range [begin, end) get their exact replacement colours from
// the fragments of a slightly larger range, and the slices composite front to back with the
// over operator, which is associative.
#include "composite/mixed_order.h"

#include <cstddef>
#include <optional>
#include <vector>

namespace impasto {

// One slice: its fragments are those with begin <= depth < end; computing their replacement
// colours reads every fragment with read_begin <= depth < read_end.
struct DepthSlice {
  float begin, end;
  float read_begin, read_end;
};

// The depths [read_begin, read_end] that can change the replacement colours of the fragments
// in [begin, end): read_begin = begin - d(begin) and read_end = e + d(e) / 2 with
// e = end + d(end) / 2, widened by a relative 1e-4 against rounding. Without a window (depth
// offset, which sorts by one key) the slice reads only itself.
DepthSlice depth_slice(float begin, float end, const std::optional<MixedOrderSettings>& window);

// Cuts the ascending `sorted_depths` (one per fragment) into consecutive slices that together
// hold every depth exactly once, the first beginning at -inf and the last ending at +inf, each
// reading at most `max_fragments` depths, and as few slices as this greedy cut gives. Throws
// std::length_error when the fragments at a single depth and its window are more than
// max_fragments: no cut can bring that pixel within the budget.
std::vector<DepthSlice> plan_depth_slices(const std::vector<float>& sorted_depths,
                                          size_t max_fragments,
                                          const std::optional<MixedOrderSettings>& window);

}  // namespace impasto
