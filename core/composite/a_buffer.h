#pragma once
// The A-buffer of one tile: every fragment (premultiplied colour, alpha, depth, stroke number)
// of every pixel kept, not composited, so that a per-pixel function (mixed-order compositing,
// §2.2.5) sees all of them. Fragments of a pixel are stored contiguously in arrival order: a
// tile filled with its splats in paint order gives every pixel its fragments in paint order,
// whose array index is then the paint rank.
#include "base/frame_memory.h"
#include "base/image.h"
#include "base/tiles.h"
#include "composite/deep_image.h"
#include "composite/layer_opacity.h"
#include "composite/mixed_order.h"
#include "composite/splat_rasterizer.h"

#include <cstddef>
#include <cstdint>

namespace impasto {

class TileABuffer {
 public:
  // Rasterises the splats [splats_begin, splats_end) (indices into `splats`, in the order
  // their fragments should arrive) over the pixels of `rect` (full-frame pixels). Buffers
  // grow to at most fragment_bound(...) fragments and are kept for the next fill. With
  // `stroke_pass_count` (OpacityPasses::stroke_pass_count, indexed by Splat::stroke) every
  // fragment also keeps the number of opacity passes its stroke takes part in.
  void fill(const SplatList& splats, const uint32_t* splats_begin, const uint32_t* splats_end,
            const SplatShading& shading, const PixelRect& rect,
            const uint16_t* stroke_pass_count = nullptr);

  const PixelRect& rect() const { return rect_; }
  size_t fragment_count() const { return fragments_.size(); }
  // The fragments of pixel (x, y) of the rect (rect-relative), in arrival order.
  const MixedOrderFragment* pixel_begin(int x, int y) const {
    return fragments_.data() + first_[pixel(x, y)];
  }
  size_t pixel_count(int x, int y) const {
    const size_t i = pixel(x, y);
    return size_t(first_[i + 1] - first_[i]);
  }
  // The opacity pass counts of pixel (x, y)'s fragments, same order (filled with
  // stroke_pass_count only).
  const uint16_t* pixel_pass_counts(int x, int y) const {
    return pass_counts_.data() + first_[pixel(x, y)];
  }

  // One rasterised fragment before grouping: its splat (an index into the fill's splats)
  // and its alpha.
  struct Arrival {
    uint32_t splat;
    float alpha;
  };
  // Bytes a fragment occupies while the buffer fills (arrival, pixel index, grouped
  // fragment, pass count).
  static constexpr size_t kBytesPerFragment =
      sizeof(Arrival) + sizeof(uint32_t) + sizeof(MixedOrderFragment) + sizeof(uint16_t);

 private:
  size_t pixel(int x, int y) const { return size_t(y) * size_t(rect_.width) + size_t(x); }
  PixelRect rect_;
  FrameVector<Arrival> arrivals_;             // in arrival order
  FrameVector<uint32_t> arrival_pixels_;      // rect pixel of each arrival
  FrameVector<uint32_t> first_;               // pixel p's fragments: [first[p], first[p + 1])
  FrameVector<MixedOrderFragment> fragments_; // grouped by pixel, arrival order kept
  FrameVector<uint16_t> pass_counts_;         // grouped like fragments_
};

// An upper bound of the fragments that the splats [splats_begin, splats_end) produce in
// `rect`: the sum of their bounding boxes' areas within it.
size_t fragment_bound(const SplatList& splats, const uint32_t* splats_begin,
                      const uint32_t* splats_end, const PixelRect& rect);

// What a tile needs to composite its A-buffer; one per thread.
struct TileABufferWorkspace {
  TileABuffer buffer;
  MixedOrderWorkspace pixel;
  FrameVector<MixedOrderFragment> pass_fragments;  // one opacity pass's fragments of a pixel
  FrameVector<uint64_t> offset_keys;               // DepthOffset: offset depth | index
};

// MixedOrder: mixed_order_composite (§2.2.5). DepthOnly: depth_only_composite.
// DepthOffset: the fragments of a pixel sorted by offset depth z - c s (Eq. 2.3) and
// composited front to back, as composite_tile_front_to_back does with whole splats.
enum class ABufferComposite { MixedOrder, DepthOnly, DepthOffset };

// How composite_tile_a_buffer composites each pixel.
struct PixelCompositing {
  ABufferComposite method = ABufferComposite::MixedOrder;
  MixedOrderSettings mixed_order;         // MixedOrder and DepthOnly
  double depth_offset_per_stroke = 1e-5;  // DepthOffset: c of Eq. 2.3, scene units
  // The passes of Eq. 4.2 for the strokes' layer opacities, indexed by Splat::stroke; nullptr
  // when every stroke is opaque (one pass).
  const OpacityPasses* opacity_passes = nullptr;
};

// Composites the pixels of `tile` from their A-buffer: the splats [splats_begin, splats_end)
// in paint order (stroke number, then stamping order), each pixel as `compositing` says, over
// `background` (premultiplied RGBA). With opacity passes, each pass composites the fragments
// of its strokes and the passes add up with their weights (Eq. 4.2) before the background
// goes under. `color` and `depth` cover `window` (full-frame rect); depth is the Depth pass of
// composite_tile_front_to_back (kEmptyDepth where the alpha never reaches 1/255), taken from
// the pass of all visible strokes. A tile whose fragments could exceed `max_fragment_bytes`
// (fragment_bound x TileABuffer::kBytesPerFragment) is split in halves until they fit or a
// part is one pixel; a pixel over it alone is composited in depth slices (depth_slices.h), the
// same result to float rounding, and throws std::length_error when the fragments within one
// paint-order window exceed it (or a depth is NaN: std::invalid_argument). With `deep_samples` (MixedOrder and DepthOnly in one pass only; throws
// std::invalid_argument otherwise) every pixel's deep samples are appended to it.
void composite_tile_a_buffer(const SplatList& splats, const uint32_t* splats_begin,
                             const uint32_t* splats_end, const SplatShading& shading,
                             const PixelRect& tile, const PixelRect& window,
                             const Vec4f& background, const PixelCompositing& compositing,
                             size_t max_fragment_bytes, TileABufferWorkspace& workspace,
                             ImageRGBA& color, ImageFloat& depth,
                             DeepTileSamples* deep_samples = nullptr);

}  // namespace impasto
