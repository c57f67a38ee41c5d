#pragma once
// Software rasterisation of splats into tiles: each splat is its brush square (side
// 2 * radius, rotated), sampled bilinearly at pixel centres from the brush mip level that
// matches its size, its alpha = brush x splat alpha x canvas texture, colour premultiplied.
#include "base/image.h"
#include "base/tiles.h"
#include "stroke/brush.h"
#include "stroke/canvas_texture.h"
#include "stroke/stamping.h"

#include <cstdint>
#include <vector>

namespace impasto {

// The pixels a splat can touch: the box [x0, x1) x [y0, y1) around its rotated square.
struct SplatBounds {
  int x0, y0, x1, y1;
};
SplatBounds splat_bounds(const Splat& splat);

// For each tile of `grid`, the splats that touch it, in the order given by `order`.
std::vector<std::vector<uint32_t>> bin_splats_to_tiles(const std::vector<Splat>& splats,
                                                       const std::vector<uint32_t>& order,
                                                       const TileGrid& grid);

// What the brush-and-canvas alpha of every fragment needs.
struct SplatShading {
  const std::vector<Brush>* brushes = nullptr;
  const CanvasTexture* canvas = nullptr;                          // optional
  const std::vector<CanvasTextureMapping>* canvas_mapping = nullptr;  // per stroke, with canvas
};

// Calls fragment(x, y, alpha) for every pixel of `clip` (full-frame pixels) that `splat`
// covers with non-zero alpha.
template <typename FragmentFn>
void rasterize_splat(const Splat& splat, const SplatShading& shading, const PixelRect& clip,
                     FragmentFn&& fragment);

// Composites the splats `tile_splats` (indices into `splats`, nearest first) front to back
// with the over operator into the pixels of `tile`. `color` and `depth` cover `window`
// (full-frame rect); the tile's pixels get premultiplied RGBA over `background` and the depth
// of the nearest fragment with alpha >= 1/255 (1e10 where there is none).
void composite_tile_front_to_back(const std::vector<Splat>& splats,
                                  const std::vector<uint32_t>& tile_splats,
                                  const SplatShading& shading, const PixelRect& tile,
                                  const PixelRect& window, const Vec4f& background,
                                  ImageRGBA& color, ImageFloat& depth);

// The depth pass value where nothing was painted (Blender's convention).
constexpr float kEmptyDepth = 1e10f;

}  // namespace impasto

#include "composite/splat_rasterizer_inl.h"
