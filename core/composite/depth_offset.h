#pragma once
// The depth offset method (§2.2.4, Eq. 2.3): paint order becomes a small shift in depth,
// z'_i = z_i + c * s_i * dir_i, with dir_i = 1 meaning "towards the viewer" as the thesis
// recommends, so later strokes sort in front of earlier ones on the same surface. z' only
// orders the splats; their positions and depths are unchanged.
#include "stroke/stamping.h"

#include <cstdint>
#include <vector>

namespace impasto {

// Offset depth of a splat: z' = z - c * s, with `offset_per_stroke` = c in scene units.
inline double offset_depth(const Splat& splat, double offset_per_stroke) {
  return double(splat.depth) - offset_per_stroke * double(splat.stroke_number);
}

// Indices of `splats` sorted by offset depth, nearest first (front to back); equal keys keep
// their stamping order, so the order is deterministic. Throws std::invalid_argument if
// offset_per_stroke is negative or not finite.
FrameVector<uint32_t> depth_offset_order(const SplatList& splats,
                                         double offset_per_stroke);

}  // namespace impasto
