#include "composite/splat_rasterizer.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace impasto {

TileBins bin_splats_to_tiles(const SplatList& splats, const FrameVector<uint32_t>& order,
                             const TileGrid& grid) {
  // The tile range of every splat (in parallel), then two passes in order: count per tile,
  // and fill at prefix-summed offsets.
  struct TileRange {
    int16_t column_first, column_last, row_first, row_last;
  };
  FrameVector<TileRange> ranges(splats.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, splats.size(), 4096),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t i = r.begin(); i != r.end(); ++i) {
                        const Splat& splat = splats[i];
                        int c0 = 0, c1 = -1, r0 = 0, r1 = -1;
                        if (splat.alpha > 0.0f && splat.radius > 0.0f) {
                          const SplatBounds b = splat_bounds(splat);
                          grid.tiles_overlapping(b.x0, b.y0, b.x1, b.y1, c0, c1, r0, r1);
                        }
                        ranges[i] = {int16_t(c0), int16_t(c1), int16_t(r0), int16_t(r1)};
                      }
                    });
  TileBins bins;
  bins.first.assign(size_t(grid.tile_count()) + 1, 0);
  const size_t columns = size_t(grid.columns());
  for (const uint32_t index : order) {
    const TileRange& t = ranges[index];
    for (int row = t.row_first; row <= t.row_last; ++row)
      for (int column = t.column_first; column <= t.column_last; ++column)
        ++bins.first[size_t(row) * columns + size_t(column) + 1];
  }
  for (size_t t = 1; t < bins.first.size(); ++t) bins.first[t] += bins.first[t - 1];
  bins.splats.resize(bins.first.back());
  FrameVector<uint32_t> fill(bins.first.begin(), bins.first.end() - 1);
  for (const uint32_t index : order) {
    const TileRange& t = ranges[index];
    for (int row = t.row_first; row <= t.row_last; ++row)
      for (int column = t.column_first; column <= t.column_last; ++column)
        bins.splats[fill[size_t(row) * columns + size_t(column)]++] = index;
  }
  return bins;
}

SplatSampler::SplatSampler(const Splat& splat, const SplatShading& shading)
    : SplatSampler(splat, shading, splat_bounds(splat)) {}

SplatSampler::SplatSampler(const Splat& splat, const SplatShading& shading,
                           const SplatBounds& bounds) {
  if (!(splat.alpha > 0.0f) || !(splat.radius > 0.0f)) return;
  visible_ = true;
  bounds_ = bounds;
  center_ = splat.center;
  centre_column_ = splat.center.x - 0.5f;
  splat_alpha_ = std::min(splat.alpha, 1.0f);
  const Brush& brush = (*shading.brushes)[splat.brush];
  // Trilinear filtering: the two levels around the level of detail; the coarse one's weight
  // ramps from 0 to 1 as the fraction of the level goes from kBlendStart to 1.
  constexpr float kBlendStart = 0.75f;
  const float lod = brush.level_of_detail(2.0f * splat.radius);
  const int fine = int(lod), coarse = std::min(fine + 1, brush.level_count() - 1);
  coarse_weight_ = std::max(0.0f, (lod - float(fine) - kBlendStart) / (1.0f - kBlendStart));
  const auto level = [&](int index) {
    const ImageFloat& padded = brush.padded_level(index);
    return Level{padded.data(), size_t(padded.width()), float(padded.width() - 2 * kBrushPadding),
                 float(padded.height() - 2 * kBrushPadding)};
  };
  fine_ = level(fine);
  coarse_ = level(coarse);
  // The coarse level's footprint is the wider one: half its texel beyond the square.
  u_margin_ = 0.5f / coarse_.width;
  v_margin_ = 0.5f / coarse_.height;
  // Brush-square coordinates: the pixel offset from the centre, rotated by -rotation and
  // scaled by 1 / (2 r), plus 1/2, lies in [0, 1]^2 inside the square.
  const float c = splat.axis.x, s = splat.axis.y;
  const float inv_width = 1.0f / (2.0f * splat.radius);
  du_dx_ = c * inv_width;
  dv_dx_ = -s * inv_width;
  du_dy_ = s * inv_width;
  dv_dy_ = c * inv_width;
  dx_du_ = du_dx_ != 0.0f ? 1.0f / du_dx_ : 0.0f;
  dx_dv_ = dv_dx_ != 0.0f ? 1.0f / dv_dx_ : 0.0f;
  const float support =
      std::max(brush.support_radius(fine), brush.support_radius(coarse)) * splat.radius;
  support2_ = support * support;
  if (shading.canvas != nullptr && shading.canvas_mapping != nullptr) {
    canvas_ = shading.canvas;
    mapping_ = &(*shading.canvas_mapping)[size_t(splat.stroke)];
  }
}

void SplatSampler::rows(const PixelRect& clip, int& y0, int& y1) const {
  y0 = std::max(bounds_.y0, clip.y0);
  y1 = std::min(bounds_.y1, clip.y1());
  if (std::max(bounds_.x0, clip.x0) >= std::min(bounds_.x1, clip.x1())) y1 = y0;
}

namespace {
// One bit per pixel of a tile, set once the pixel is opaque (transmittance below
// kOpaqueTransmittance). Splat rows visit only the open pixels, found a 64-bit word at a time,
// so fragments behind opaque paint cost nothing, not even a test.
class OpaqueMask {
 public:
  OpaqueMask(int width, int height)
      : words_per_row_(size_t(width + 63) / 64), bits_(words_per_row_ * size_t(height), 0) {}

  void set(int x, int y) { bits_[word(x, y)] |= uint64_t(1) << (x & 63); }

  // Calls visit(x) for every open pixel x of [x0, x1) in row y, in increasing x (x relative
  // to the tile). Bits set during the walk do not affect it.
  template <typename Visit>
  void for_each_open(int y, int x0, int x1, Visit&& visit) const {
    for (int x = x0; x < x1;) {
      const int word_start = x & ~63, end = std::min(x1, word_start + 64);
      const int count = end - x;
      const uint64_t wanted = (count == 64 ? ~uint64_t(0) : ((uint64_t(1) << count) - 1)) << (x & 63);
      for (uint64_t open = ~bits_[word(x, y)] & wanted; open != 0; open &= open - 1)
        visit(word_start + __builtin_ctzll(open));
      x = end;
    }
  }

  // True if every pixel of [x0, x1) in row y is opaque.
  bool all_set(int y, int x0, int x1) const {
    bool any_open = false;
    for_each_open(y, x0, x1, [&](int) { any_open = true; });
    return !any_open;
  }

 private:
  size_t word(int x, int y) const { return size_t(y) * words_per_row_ + size_t(x >> 6); }
  size_t words_per_row_;
  FrameVector<uint64_t> bits_;
};
}  // namespace

void composite_tile_front_to_back(const SplatList& splats, const uint32_t* tile_splats_begin,
                                  const uint32_t* tile_splats_end,
                                  const SplatShading& shading, const PixelRect& tile,
                                  const PixelRect& window, const Vec4f& background,
                                  ImageRGBA& color, ImageFloat& depth) {
  // Per pixel of the tile: accumulated premultiplied colour and transmittance T = 1 - alpha
  // side by side (one cache line holds four pixels), and the depth pass value.
  const size_t n = size_t(tile.width) * size_t(tile.height);
  FrameVector<Vec4f> accumulated(n, Vec4f(0.0f, 0.0f, 0.0f, 1.0f));
  FrameVector<float> nearest(n, kEmptyDepth);
  // The depth pass takes the fragment that lifts the pixel's alpha to kVisibleAlpha.
  constexpr float kVisibleAlpha = 1.0f / 255.0f;
  constexpr float kVisibleTransmittance = 1.0f - kVisibleAlpha;

  // Pixels whose transmittance fell below kOpaqueTransmittance take no more fragments: they
  // are counted (the tile is done when none is left open) and marked in a bit mask, so that
  // splats, and rows of splats, that only cover opaque pixels are skipped.
  size_t open_pixels = n;
  OpaqueMask opaque(tile.width, tile.height);
  const auto covers_only_opaque = [&](int y0, int y1, int x0, int x1) {
    for (int y = y0; y < y1; ++y)
      if (!opaque.all_set(y - tile.y0, x0 - tile.x0, x1 - tile.x0)) return false;
    return true;
  };
  for (const uint32_t* index = tile_splats_begin; index != tile_splats_end && open_pixels > 0;
       ++index) {
    // Tiles visit splats in compositing order, scattered through memory: fetch ahead.
    // A splat may straddle two cache lines.
    constexpr ptrdiff_t kPrefetchDistance = 8;
    if (tile_splats_end - index > kPrefetchDistance) {
      const char* ahead = reinterpret_cast<const char*>(&splats[index[kPrefetchDistance]]);
      __builtin_prefetch(ahead);
      __builtin_prefetch(ahead + sizeof(Splat) - 1);
    }
    const Splat& splat = splats[*index];
    const SplatBounds bounds = splat_bounds(splat);
    const int bx0 = std::max(bounds.x0, tile.x0), bx1 = std::min(bounds.x1, tile.x1());
    const int by0 = std::max(bounds.y0, tile.y0), by1 = std::min(bounds.y1, tile.y1());
    if (bx0 >= bx1 || by0 >= by1 || covers_only_opaque(by0, by1, bx0, bx1)) continue;
    // A copy whose address never escapes (the constructor is out of line), so its fields stay
    // in registers across the stores into `accumulated`.
    const SplatSampler constructed(splat, shading, bounds);
    const SplatSampler sampler = constructed;
    if (!sampler.visible()) continue;
    const Vec3f color = splat.color;
    // Front to back: C += T alpha c, T *= 1 - alpha (the over operator of §2.2.1).
    const auto composite_fragment = [&](size_t i, int x, int y, float alpha) {
      Vec4f& pixel = accumulated[i];
      const float t = pixel.w;
      const float weight = t * alpha;
      pixel = Vec4f(pixel.x + weight * color.x, pixel.y + weight * color.y,
                    pixel.z + weight * color.z, t - weight);
      if (t > kVisibleTransmittance && pixel.w <= kVisibleTransmittance) nearest[i] = splat.depth;
      if (pixel.w < kOpaqueTransmittance) {
        --open_pixels;
        opaque.set(x - tile.x0, y - tile.y0);
      }
    };
    int y0, y1;
    sampler.rows(tile, y0, y1);
    for (int y = y0; y < y1; ++y) {
      const SplatRowSpan span = sampler.span(y, tile);
      if (span.empty()) continue;
      const size_t row_start = size_t(y - tile.y0) * size_t(tile.width);
      opaque.for_each_open(y - tile.y0, span.x0 - tile.x0, span.x1 - tile.x0, [&](int tile_x) {
        const int x = tile.x0 + tile_x;
        float u, v;
        sampler.uv(span, x, u, v);
        float alpha = sampler.alpha_at(u, v);
        if (sampler.has_canvas()) alpha *= sampler.canvas_alpha(x, y);
        composite_fragment(row_start + size_t(tile_x), x, y, alpha);
      });
    }
  }

  for (int y = 0; y < tile.height; ++y)
    for (int x = 0; x < tile.width; ++x) {
      const size_t i = size_t(y) * size_t(tile.width) + size_t(x);
      const Vec4f& pixel = accumulated[i];
      const float t = pixel.w;
      const int wx = tile.x0 + x - window.x0, wy = tile.y0 + y - window.y0;
      color.at(wx, wy) = Vec4f(pixel.x + t * background.x, pixel.y + t * background.y,
                               pixel.z + t * background.z, 1.0f - t + t * background.w);
      depth.at(wx, wy) = nearest[i];
    }
}

}  // namespace impasto
