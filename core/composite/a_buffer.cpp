#include "composite/a_buffer.h"

#include <algorithm>

namespace impasto {

void TileABuffer::fill(const SplatList& splats, const uint32_t* splats_begin,
                       const uint32_t* splats_end, const SplatShading& shading,
                       const PixelRect& rect) {
  rect_ = rect;
  arrivals_.clear();
  arrival_pixels_.clear();
  // Room for the bound at once: the buffers never grow past it by doubling.
  const size_t bound = fragment_bound(splats, splats_begin, splats_end, rect);
  arrivals_.reserve(bound);
  arrival_pixels_.reserve(bound);
  for (const uint32_t* index = splats_begin; index != splats_end; ++index) {
    const Splat& splat = splats[*index];
    rasterize_splat(splat, shading, rect, [&](int x, int y, float alpha) {
      arrivals_.push_back({splat.color * alpha, alpha, splat.depth, splat.stroke_number});
      arrival_pixels_.push_back(uint32_t(pixel(x - rect.x0, y - rect.y0)));
    });
  }
  // A stable counting sort by pixel: count, prefix-sum into start offsets, scatter (each
  // pixel's offset then points at its end), and shift the offsets back to the starts.
  const size_t pixels = size_t(rect.width) * size_t(rect.height);
  first_.assign(pixels + 1, 0);
  for (const uint32_t p : arrival_pixels_) ++first_[p + 1];
  for (size_t p = 1; p <= pixels; ++p) first_[p] += first_[p - 1];
  fragments_.resize(arrivals_.size());
  for (size_t k = 0; k < arrivals_.size(); ++k) fragments_[first_[arrival_pixels_[k]]++] = arrivals_[k];
  for (size_t p = pixels; p > 0; --p) first_[p] = first_[p - 1];
  first_[0] = 0;
}

size_t fragment_bound(const SplatList& splats, const uint32_t* splats_begin,
                      const uint32_t* splats_end, const PixelRect& rect) {
  size_t bound = 0;
  for (const uint32_t* index = splats_begin; index != splats_end; ++index) {
    const SplatBounds b = splat_bounds(splats[*index]);
    const int width = std::min(b.x1, rect.x1()) - std::max(b.x0, rect.x0);
    const int height = std::min(b.y1, rect.y1()) - std::max(b.y0, rect.y0);
    if (width > 0 && height > 0) bound += size_t(width) * size_t(height);
  }
  return bound;
}

void composite_tile_a_buffer(const SplatList& splats, const uint32_t* splats_begin,
                             const uint32_t* splats_end, const SplatShading& shading,
                             const PixelRect& rect, const PixelRect& window,
                             const Vec4f& background, ABufferComposite method,
                             const MixedOrderSettings& settings, size_t max_fragment_bytes,
                             TileABufferWorkspace& workspace, ImageRGBA& color,
                             ImageFloat& depth) {
  // The memory budget: halve the longer side while the fragments might not fit (a part is
  // composited like a tile of its own).
  if (rect.width * rect.height > 1 &&
      fragment_bound(splats, splats_begin, splats_end, rect) * TileABuffer::kBytesPerFragment >
          max_fragment_bytes) {
    PixelRect first = rect, second = rect;
    if (rect.width >= rect.height) {
      first.width = rect.width / 2;
      second.x0 = rect.x0 + first.width;
      second.width = rect.width - first.width;
    } else {
      first.height = rect.height / 2;
      second.y0 = rect.y0 + first.height;
      second.height = rect.height - first.height;
    }
    for (const PixelRect& part : {first, second})
      composite_tile_a_buffer(splats, splats_begin, splats_end, shading, part, window,
                              background, method, settings, max_fragment_bytes, workspace, color,
                              depth);
    return;
  }
  TileABuffer& buffer = workspace.buffer;
  buffer.fill(splats, splats_begin, splats_end, shading, rect);
  for (int y = 0; y < rect.height; ++y)
    for (int x = 0; x < rect.width; ++x) {
      const MixedOrderFragment* fragments = buffer.pixel_begin(x, y);
      const size_t count = buffer.pixel_count(x, y);
      const MixedOrderPixel pixel =
          method == ABufferComposite::MixedOrder
              ? mixed_order_composite(fragments, count, settings, workspace.pixel, background,
                                      kEmptyDepth)
              : depth_only_composite(fragments, count, settings, workspace.pixel, background,
                                     kEmptyDepth);
      const int wx = rect.x0 + x - window.x0, wy = rect.y0 + y - window.y0;
      color.at(wx, wy) = pixel.color;
      depth.at(wx, wy) = pixel.depth;
    }
}

}  // namespace impasto
