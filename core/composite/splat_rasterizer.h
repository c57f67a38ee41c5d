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

// For each tile, the splats that touch it: tile t's are splats[first[t] .. first[t + 1]),
// in compositing order (compressed rows, one allocation for the whole frame).
struct TileBins {
  FrameVector<uint32_t> first;   // tile_count + 1 offsets
  FrameVector<uint32_t> splats;  // splat indices
  const uint32_t* begin(int tile) const { return splats.data() + first[size_t(tile)]; }
  const uint32_t* end(int tile) const { return splats.data() + first[size_t(tile) + 1]; }
};

// Bins the splats of `order` (indices into `splats`) into the tiles of `grid`, keeping order.
TileBins bin_splats_to_tiles(const SplatList& splats, const FrameVector<uint32_t>& order,
                             const TileGrid& grid);

// What the brush-and-canvas alpha of every fragment needs.
struct SplatShading {
  const std::vector<Brush>* brushes = nullptr;
  const CanvasTexture* canvas = nullptr;                              // optional
  const std::vector<CanvasTextureMapping>* canvas_mapping = nullptr;  // per stroke, with canvas
};

// Walks one splat row by row. For each row it yields the span of pixels whose centres lie
// inside both the brush square and the brush's support disc, and the brush texel coordinate
// at the span's first pixel; alpha_at() then samples the brush bilinearly.
class SplatSampler {
 public:
  SplatSampler(const Splat& splat, const SplatShading& shading);

  // Rows [y0, y1) the splat can touch within `clip` (empty when y0 >= y1).
  void rows(const PixelRect& clip, int& y0, int& y1) const;
  // The span [x0, x1) of row y within `clip`, and the padded-texel coordinate (tu, tv) of
  // pixel x0; false when the row is empty.
  bool span(int y, const PixelRect& clip, int& x0, int& x1, float& tu, float& tv) const;
  // Texel-coordinate step per pixel along a row.
  float du_dx() const { return du_dx_; }
  float dv_dx() const { return dv_dx_; }
  // Brush alpha x splat alpha at padded-texel coordinate (tu, tv) inside the square.
  float alpha_at(float tu, float tv) const {
    const int iu = int(tu), iv = int(tv);
    const float au = tu - float(iu), av = tv - float(iv);
    const float* row0 = texels_ + size_t(iv) * stride_ + iu;
    const float* row1 = row0 + stride_;
    const float bottom = row0[0] + au * (row0[1] - row0[0]);
    const float top = row1[0] + au * (row1[1] - row1[0]);
    return (bottom + av * (top - bottom)) * splat_alpha_;
  }
  // Canvas texture alpha at pixel (x, y), 1 without a canvas texture.
  float canvas_alpha(int x, int y) const;
  bool has_canvas() const { return canvas_ != nullptr; }
  bool visible() const { return visible_; }

 private:
  bool visible_ = false;
  SplatBounds bounds_{};
  Vec2f center_;
  const float* texels_ = nullptr;
  size_t stride_ = 0;
  int texture_width_ = 0, texture_height_ = 0;
  float du_dx_ = 0, dv_dx_ = 0, du_dy_ = 0, dv_dy_ = 0;
  float dx_du_ = 0, dx_dv_ = 0;  // 1 / du_dx, 1 / dv_dx (0 where the slope is 0)
  float support2_ = 0;
  float splat_alpha_ = 0;
  const CanvasTexture* canvas_ = nullptr;
  const CanvasTextureMapping* mapping_ = nullptr;
};

// Calls fragment(x, y, alpha) for every pixel of `clip` (full-frame pixels) that `splat`
// covers with non-zero alpha.
template <typename FragmentFn>
void rasterize_splat(const Splat& splat, const SplatShading& shading, const PixelRect& clip,
                     FragmentFn&& fragment) {
  const SplatSampler sampler(splat, shading);
  if (!sampler.visible()) return;
  int y0, y1;
  sampler.rows(clip, y0, y1);
  for (int y = y0; y < y1; ++y) {
    int x0, x1;
    float tu, tv;
    if (!sampler.span(y, clip, x0, x1, tu, tv)) continue;
    for (int x = x0; x < x1; ++x, tu += sampler.du_dx(), tv += sampler.dv_dx()) {
      float alpha = sampler.alpha_at(tu, tv);
      if (sampler.has_canvas() && alpha > 0.0f) alpha *= sampler.canvas_alpha(x, y);
      if (alpha > 0.0f) fragment(x, y, alpha);
    }
  }
}

// Composites the splats [tile_splats_begin, tile_splats_end) (indices into `splats`,
// nearest first) front to back
// with the over operator into the pixels of `tile`. `color` and `depth` cover `window`
// (full-frame rect); the tile's pixels get premultiplied RGBA over `background` and, as
// depth, the depth of the fragment that lifts the pixel's alpha to 1/255 (kEmptyDepth where
// it never gets there). Fragments
// behind a transmittance below kOpaqueTransmittance are skipped: each pixel's colour is then
// off by at most that much.
void composite_tile_front_to_back(const SplatList& splats, const uint32_t* tile_splats_begin,
                                  const uint32_t* tile_splats_end,
                                  const SplatShading& shading, const PixelRect& tile,
                                  const PixelRect& window, const Vec4f& background,
                                  ImageRGBA& color, ImageFloat& depth);

// The depth pass value where nothing was painted (Blender's convention).
constexpr float kEmptyDepth = 1e10f;
constexpr float kOpaqueTransmittance = 1e-4f;

}  // namespace impasto
