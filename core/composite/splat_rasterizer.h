#pragma once
// Software rasterisation of splats into tiles: each splat is its brush square (side
// 2 * radius, rotated), sampled bilinearly at pixel centres from the brush mip level that
// matches its size, its alpha = brush x splat alpha x canvas texture, colour premultiplied.
#include "base/image.h"
#include "base/tiles.h"
#include "stroke/brush.h"
#include "stroke/canvas_texture.h"
#include "stroke/stamping.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace impasto {

// The pixels a splat can touch: the box [x0, x1) x [y0, y1) around its rotated square,
// grown by the half texel of the smallest brush level that bilinear filtering reaches past it.
struct SplatBounds {
  int x0, y0, x1, y1;
};
inline SplatBounds splat_bounds(const Splat& splat);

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

// The pixels [x0, x1) of one row of a splat, and the brush-square coordinate (u, v) where
// the row crosses the splat's centre column; empty when x0 >= x1.
struct SplatRowSpan {
  int x0 = 0, x1 = 0;
  float u_centre = 0, v_centre = 0;
  bool empty() const { return x0 >= x1; }
};

// Walks one splat row by row. For each row it yields the span of pixels whose centres lie
// inside both the brush square (grown by the filter's footprint) and the brush's support
// disc; uv() gives a pixel's brush-square coordinate (u, v), [0, 1]^2 over the square, and
// alpha_at() samples the brush there with
// trilinear filtering (bilinear in the two mip levels around the splat's level of detail),
// blending the two levels only over the last quarter of each level's range, where the next
// one takes over: the alpha stays continuous in splat size, and three splats in four pay for
// one level only.
class SplatSampler {
 public:
  SplatSampler(const Splat& splat, const SplatShading& shading);
  // The same, with the splat's bounds already known (splat_bounds(splat)).
  SplatSampler(const Splat& splat, const SplatShading& shading, const SplatBounds& bounds);

  // Rows [y0, y1) the splat can touch within `clip` (empty when y0 >= y1).
  void rows(const PixelRect& clip, int& y0, int& y1) const;
  // The span of row y within `clip` (inline: it runs once per splat row).
  inline SplatRowSpan span(int y, const PixelRect& clip) const;
  // Brush-square coordinate (u, v) of pixel x of `row`. Computed from the pixel itself, not
  // accumulated along the span, so a pixel samples the same alpha whichever tile or window
  // clips the splat (border renders and any tile size give bitwise-equal pixels).
  void uv(const SplatRowSpan& row, int x, float& u, float& v) const {
    const float ox = float(x) - centre_column_;
    u = row.u_centre + ox * du_dx_;
    v = row.v_centre + ox * dv_dx_;
  }
  // Brush alpha x splat alpha at brush-square coordinate (u, v).
  float alpha_at(float u, float v) const {
    const float fine = fine_.sample(u, v);
    if (coarse_weight_ == 0.0f) return fine * splat_alpha_;  // the same for every pixel
    return (fine + coarse_weight_ * (coarse_.sample(u, v) - fine)) * splat_alpha_;
  }
  // Canvas texture alpha at pixel (x, y), 1 without a canvas texture.
  float canvas_alpha(int x, int y) const {
    return canvas_ ? canvas_->alpha(*mapping_, Vec2(x + 0.5, y + 0.5)) : 1.0f;
  }
  bool has_canvas() const { return canvas_ != nullptr; }
  bool visible() const { return visible_; }

 private:
  // One padded mip level. In the coordinates used here texel k sits at integer k, so the
  // level's texel j (centre at u = (j + 0.5) / w) is padded texel j + kBrushPadding at
  // u w + kBrushPadding - 0.5. Bilinear interpolation falls to zero half a texel outside the
  // square (u = -0.5 / w or 1 + 0.5 / w), where lookups stop.
  struct Level {
    const float* texels = nullptr;
    size_t stride = 0;
    float width = 0, height = 0;
    float sample(float u, float v) const {
      constexpr float kOffset = float(kBrushPadding) - 0.5f;
      const float pu = u * width + kOffset, pv = v * height + kOffset;
      const int iu = int(pu), iv = int(pv);
      const float au = pu - float(iu), av = pv - float(iv);
      const float* row0 = texels + size_t(iv) * stride + size_t(iu);
      const float* row1 = row0 + stride;
      const float bottom = row0[0] + au * (row0[1] - row0[0]);
      const float top = row1[0] + au * (row1[1] - row1[0]);
      return bottom + av * (top - bottom);
    }
  };

  bool visible_ = false;
  SplatBounds bounds_{};
  Vec2f center_;
  float centre_column_ = 0;  // center_.x - 0.5: the offset of pixel x's centre is x minus it
  Level fine_, coarse_;
  float coarse_weight_ = 0;
  float du_dx_ = 0, dv_dx_ = 0, du_dy_ = 0, dv_dy_ = 0;
  float dx_du_ = 0, dx_dv_ = 0;  // 1 / du_dx, 1 / dv_dx (0 where the slope is 0)
  float u_margin_ = 0, v_margin_ = 0;  // the footprint reaches this far outside [0, 1]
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
  // A copy whose address never leaves this function, so that the compiler keeps its fields
  // in registers across the fragment callback's stores.
  const SplatSampler constructed(splat, shading);
  const SplatSampler sampler = constructed;
  if (!sampler.visible()) return;
  int y0, y1;
  sampler.rows(clip, y0, y1);
  for (int y = y0; y < y1; ++y) {
    const SplatRowSpan row = sampler.span(y, clip);
    for (int x = row.x0; x < row.x1; ++x) {
      float u, v;
      sampler.uv(row, x, u, v);
      float alpha = sampler.alpha_at(u, v);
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

namespace detail {
// floor and ceil of a float as int, without the libm call that x86-64 without SSE4.1 makes
// (|x| < 2^31 assumed: pixel coordinates).
inline int floor_to_int(float x) {
  const int i = int(x);
  return i - (float(i) > x);
}
inline int ceil_to_int(float x) {
  const int i = int(x);
  return i + (float(i) < x);
}

// Narrows [lo, hi] to the offsets x where a + slope * x lies in [min_value, max_value];
// inverse_slope = 1 / slope, or 0 for a zero slope.
inline void clip_linear_range(float a, float inverse_slope, float min_value, float max_value,
                              float& lo, float& hi) {
  if (inverse_slope == 0.0f) {
    if (a < min_value || a > max_value) hi = lo - 1.0f;
    return;
  }
  const float x0 = (min_value - a) * inverse_slope, x1 = (max_value - a) * inverse_slope;
  lo = std::max(lo, std::min(x0, x1));
  hi = std::min(hi, std::max(x0, x1));
}
}  // namespace detail

inline SplatBounds splat_bounds(const Splat& splat) {
  // Half-extent of the rotated square of side 2r, r (|cos| + |sin|), grown by half a texel
  // of the smallest level (kSmallestLevel texels across at most).
  constexpr float kFootprintGrowth = 1.0f + 1.0f / float(kSmallestLevel);
  const float extent =
      splat.radius * kFootprintGrowth * (std::abs(splat.axis.x) + std::abs(splat.axis.y));
  // Pixel x is covered when its centre x + 0.5 lies within the extent.
  return {detail::ceil_to_int(splat.center.x - extent - 0.5f),
          detail::ceil_to_int(splat.center.y - extent - 0.5f),
          detail::floor_to_int(splat.center.x + extent - 0.5f) + 1,
          detail::floor_to_int(splat.center.y + extent - 0.5f) + 1};
}

inline SplatRowSpan SplatSampler::span(int y, const PixelRect& clip) const {
  SplatRowSpan row;
  const float oy = float(y) + 0.5f - center_.y;
  if (oy * oy >= support2_) return row;
  // Pixel-centre offsets ox = x + 0.5 - cx inside the support disc and inside the square.
  const float half_chord = std::sqrt(support2_ - oy * oy);
  float lo = -half_chord, hi = half_chord;
  const float u_row = 0.5f + oy * du_dy_, v_row = 0.5f + oy * dv_dy_;
  detail::clip_linear_range(u_row, dx_du_, -u_margin_, 1.0f + u_margin_, lo, hi);
  detail::clip_linear_range(v_row, dx_dv_, -v_margin_, 1.0f + v_margin_, lo, hi);
  if (lo > hi) return row;
  row.x0 = std::max(clip.x0, detail::ceil_to_int(center_.x + lo - 0.5f));
  row.x1 = std::min(clip.x1(), detail::floor_to_int(center_.x + hi - 0.5f) + 1);
  if (row.x0 >= row.x1) return row;
  // Float rounding may step a hair past the footprint at the span ends; the padding has room
  // for another half texel of the finest level (see kBrushPadding).
  row.u_centre = u_row;
  row.v_centre = v_row;
  return row;
}

// The depth pass value where nothing was painted (Blender's convention).
constexpr float kEmptyDepth = 1e10f;
constexpr float kOpaqueTransmittance = 1.0f / 1024.0f;

}  // namespace impasto
