#pragma once
// Inline body of rasterize_splat (a template, so the fragment callback inlines into the
// compositing loops).
#include <algorithm>
#include <cmath>

namespace impasto {

template <typename FragmentFn>
void rasterize_splat(const Splat& splat, const SplatShading& shading, const PixelRect& clip,
                     FragmentFn&& fragment) {
  if (!(splat.alpha > 0.0f) || !(splat.radius > 0.0f)) return;
  const SplatBounds b = splat_bounds(splat);
  const int x0 = std::max(b.x0, clip.x0), x1 = std::min(b.x1, clip.x1());
  const int y0 = std::max(b.y0, clip.y0), y1 = std::min(b.y1, clip.y1());
  if (x0 >= x1 || y0 >= y1) return;

  const Brush& brush = (*shading.brushes)[splat.brush];
  const ImageFloat& level = brush.level(brush.level_for_diameter(2.0f * splat.radius));
  const int tw = level.width(), th = level.height();
  const float* texels = level.data();
  // Brush-square coordinates (u, v) in [0, 1]^2: rotate the pixel offset by -rotation and
  // scale by 1 / (2 r); texel coordinates are u * width - 0.5 (texel centres at +0.5).
  const float c = std::cos(splat.rotation), s = std::sin(splat.rotation);
  const float inv_width = 1.0f / (2.0f * splat.radius);
  const float du_dx = c * inv_width * tw, dv_dx = -s * inv_width * th;
  const float du_dy = s * inv_width * tw, dv_dy = c * inv_width * th;
  const bool use_canvas = shading.canvas != nullptr && shading.canvas_mapping != nullptr;

  for (int y = y0; y < y1; ++y) {
    const float oy = float(y) + 0.5f - splat.center.y;
    const float ox0 = float(x0) + 0.5f - splat.center.x;
    float tu = 0.5f * tw + ox0 * du_dx + oy * du_dy - 0.5f;
    float tv = 0.5f * th + ox0 * dv_dx + oy * dv_dy - 0.5f;
    for (int x = x0; x < x1; ++x, tu += du_dx, tv += dv_dx) {
      // Outside the brush square (half a texel of clamped border allowed).
      if (tu < -0.5f || tv < -0.5f || tu > tw - 0.5f || tv > th - 0.5f) continue;
      const float fu = std::clamp(tu, 0.0f, float(tw - 1)), fv = std::clamp(tv, 0.0f, float(th - 1));
      const int iu = std::min(int(fu), tw - 2 < 0 ? 0 : tw - 2);
      const int iv = std::min(int(fv), th - 2 < 0 ? 0 : th - 2);
      const int iu1 = std::min(iu + 1, tw - 1), iv1 = std::min(iv + 1, th - 1);
      const float au = fu - float(iu), av = fv - float(iv);
      const float* row0 = texels + size_t(iv) * size_t(tw);
      const float* row1 = texels + size_t(iv1) * size_t(tw);
      const float bottom = row0[iu] + au * (row0[iu1] - row0[iu]);
      const float top = row1[iu] + au * (row1[iu1] - row1[iu]);
      float alpha = (bottom + av * (top - bottom)) * splat.alpha;
      if (!(alpha > 0.0f)) continue;
      if (use_canvas)
        alpha *= shading.canvas->alpha((*shading.canvas_mapping)[splat.stroke],
                                       Vec2(x + 0.5, y + 0.5));
      if (alpha > 0.0f) fragment(x, y, std::min(alpha, 1.0f));
    }
  }
}

}  // namespace impasto
