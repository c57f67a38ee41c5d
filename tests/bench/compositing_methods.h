#pragma once
// The per-pixel compositing methods that the compositing benchmarks time on the same
// fragments (thesis §2.2, Table 2.1): every fragment of a frame rasterised once, in paint
// order, and kept; then every pixel composited by
//   sort_over      a plain per-pixel depth sort and front-to-back over (the floor),
//   depth_offset   a per-pixel sort by offset depth z - c s (Eq. 2.3) and over,
//   mixed_order    mixed_order_composite (§2.2.5).
// The fragments are gathered tile by tile (TileABuffer), so a frame needs the fragments'
// 24 bytes each plus one tile's buffers per thread, not a whole-frame A-buffer's.
#include "base/image.h"
#include "base/tiles.h"
#include "composite/mixed_order.h"
#include "composite/splat_rasterizer.h"
#include "stroke/stamping.h"

#include <cstdint>
#include <vector>

namespace impasto::bench {

// The fragments of one tile, grouped by pixel, in arrival (paint) order within a pixel.
struct TileFragments {
  PixelRect rect;                              // full-frame pixels
  std::vector<MixedOrderFragment> fragments;
  std::vector<uint32_t> first;                 // pixel (x, y) of the rect: [first[p], first[p+1]),
                                               // p = y * rect.width + x
};

struct FrameFragments {
  PixelRect frame;
  std::vector<TileFragments> tiles;
  size_t fragment_count() const;
  size_t max_fragments_per_pixel() const;
};

// Indices of `splats` in paint order: by stroke number, then stamping order (as FrameRenderer
// orders them for its A-buffers).
std::vector<uint32_t> splats_in_paint_order(const SplatList& splats);

// Rasterises `splats` (all of them, in paint order) over `frame` in tiles of `tile_size`
// pixels and keeps every fragment.
FrameFragments rasterize_frame(const SplatList& splats, const SplatShading& shading,
                               const PixelRect& frame, int tile_size = 64);

// Composites every pixel of `fragments` into `out` (frame-sized, premultiplied RGBA over a
// transparent background), in parallel over tiles.
void composite_sort_over(const FrameFragments& fragments, ImageRGBA& out);
// `offset_per_stroke`: c of Eq. 2.3, scene units per stroke number.
void composite_depth_offset(const FrameFragments& fragments, double offset_per_stroke,
                            ImageRGBA& out);
void composite_mixed_order(const FrameFragments& fragments, const MixedOrderSettings& settings,
                           ImageRGBA& out);

}  // namespace impasto::bench
