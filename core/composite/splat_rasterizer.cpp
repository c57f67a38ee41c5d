#include "composite/splat_rasterizer.h"

namespace impasto {

SplatBounds splat_bounds(const Splat& splat) {
  // Half-extent of the rotated square of side 2r: r (|cos| + |sin|).
  const float extent =
      splat.radius * (std::abs(std::cos(splat.rotation)) + std::abs(std::sin(splat.rotation)));
  // Pixel x is covered when its centre x + 0.5 lies within the extent.
  return {int(std::ceil(splat.center.x - extent - 0.5f)), int(std::ceil(splat.center.y - extent - 0.5f)),
          int(std::floor(splat.center.x + extent - 0.5f)) + 1,
          int(std::floor(splat.center.y + extent - 0.5f)) + 1};
}

std::vector<std::vector<uint32_t>> bin_splats_to_tiles(const std::vector<Splat>& splats,
                                                       const std::vector<uint32_t>& order,
                                                       const TileGrid& grid) {
  std::vector<std::vector<uint32_t>> bins(size_t(grid.tile_count()));
  for (const uint32_t index : order) {
    const Splat& splat = splats[index];
    if (!(splat.alpha > 0.0f) || !(splat.radius > 0.0f)) continue;
    const SplatBounds b = splat_bounds(splat);
    int c0, c1, r0, r1;
    grid.tiles_overlapping(b.x0, b.y0, b.x1, b.y1, c0, c1, r0, r1);
    for (int row = r0; row <= r1; ++row)
      for (int column = c0; column <= c1; ++column)
        bins[size_t(row) * grid.columns() + column].push_back(index);
  }
  return bins;
}

void composite_tile_front_to_back(const std::vector<Splat>& splats,
                                  const std::vector<uint32_t>& tile_splats,
                                  const SplatShading& shading, const PixelRect& tile,
                                  const PixelRect& window, const Vec4f& background,
                                  ImageRGBA& color, ImageFloat& depth) {
  // Per pixel of the tile: accumulated premultiplied colour, transmittance T = 1 - alpha,
  // and the depth of the first fragment that shows.
  const size_t n = size_t(tile.width) * size_t(tile.height);
  std::vector<Vec3f> accumulated(n, Vec3f(0.0f));
  std::vector<float> transmittance(n, 1.0f);
  std::vector<float> nearest(n, kEmptyDepth);
  // Below this transmittance further fragments change the pixel by less than 1e-6.
  constexpr float kOpaque = 1e-6f;
  constexpr float kVisibleAlpha = 1.0f / 255.0f;

  for (const uint32_t index : tile_splats) {
    const Splat& splat = splats[index];
    const Vec3f premultiplied_unit = splat.color;
    rasterize_splat(splat, shading, tile, [&](int x, int y, float alpha) {
      const size_t i = size_t(y - tile.y0) * size_t(tile.width) + size_t(x - tile.x0);
      const float t = transmittance[i];
      if (t < kOpaque) return;
      // Front to back: C += T alpha c, T *= 1 - alpha (the over operator, Eq. in §2.2.1).
      accumulated[i] += (t * alpha) * premultiplied_unit;
      transmittance[i] = t * (1.0f - alpha);
      if (alpha >= kVisibleAlpha && nearest[i] == kEmptyDepth) nearest[i] = splat.depth;
    });
  }

  for (int y = 0; y < tile.height; ++y)
    for (int x = 0; x < tile.width; ++x) {
      const size_t i = size_t(y) * size_t(tile.width) + size_t(x);
      const float t = transmittance[i];
      const int wx = tile.x0 + x - window.x0, wy = tile.y0 + y - window.y0;
      color.at(wx, wy) = Vec4f(accumulated[i] + t * Vec3f(background), 1.0f - t + t * background.w);
      depth.at(wx, wy) = nearest[i];
    }
}

}  // namespace impasto
