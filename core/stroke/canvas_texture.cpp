#include "stroke/canvas_texture.h"

#include "stroke/brush.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace impasto {

Similarity2D fit_similarity(const Vec2* current, const Vec2* reference, int n) {
  Similarity2D s;
  if (n <= 0) return s;
  for (int i = 0; i < n; ++i) {
    s.current_centroid += current[i];
    s.reference_centroid += reference[i];
  }
  s.current_centroid /= double(n);
  s.reference_centroid /= double(n);
  double dot = 0.0, cross = 0.0, norm = 0.0;
  for (int i = 0; i < n; ++i) {
    const Vec2 dp = current[i] - s.current_centroid, dr = reference[i] - s.reference_centroid;
    dot += dp.x * dr.x + dp.y * dr.y;
    cross += dp.x * dr.y - dp.y * dr.x;
    norm += dp.x * dp.x + dp.y * dp.y;
  }
  if (norm > 0.0) s.z = std::complex<double>(dot / norm, cross / norm);
  return s;
}

namespace {
// 0 below `start`, 1 above `end`, linear in between.
double ramp(double x, double start, double end) {
  return std::clamp((x - start) / (end - start), 0.0, 1.0);
}
}  // namespace

CanvasTextureMapping fade_canvas_mapping(const Similarity2D& fitted, double delta,
                                         double width_scale, const CanvasFadeRanges& ranges) {
  CanvasTextureMapping m{fitted, fitted, 0.0f};
  const double magnitude = std::abs(fitted.z);
  // f(delta) = 1 - ramp(delta) (1 - s/|z|): |z'| goes from |z| to s as the stroke lines up.
  if (magnitude > 0.0) {
    const double f = 1.0 - ramp(delta, ranges.scale_start, ranges.scale_end) *
                               (1.0 - width_scale / magnitude);
    m.rotated.z = f * fitted.z;
  } else {
    m.rotated.z = width_scale;
  }
  // z'' = |z'| + 0i: no rotation, so the texture cannot flip by 180 degrees.
  m.scale_only.z = std::abs(m.rotated.z);
  m.scale_only_weight = float(ramp(delta, ranges.rotation_start, ranges.rotation_end));
  return m;
}

CanvasTexture CanvasTexture::from_alpha(ImageFloat alpha, double tile_px) {
  if (!(tile_px > 0.0)) throw std::invalid_argument("canvas texture tile size must be positive");
  CanvasTexture t;
  t.alpha_ = Brush::from_alpha(std::move(alpha)).level(0);
  t.tile_px_ = tile_px;
  return t;
}

CanvasTexture CanvasTexture::from_file(const std::string& path, double tile_px) {
  return from_alpha(Brush::from_file(path).level(0), tile_px);
}

float CanvasTexture::sample(const Vec2& reference_px) const {
  const double scale = alpha_.width() / tile_px_;
  // Square texels: the texture's width spans tile_px reference pixels.
  return sample_bilinear(alpha_, float(reference_px.x * scale), float(reference_px.y * scale),
                         true);
}

float CanvasTexture::alpha(const CanvasTextureMapping& m, const Vec2& pixel) const {
  const float w = m.scale_only_weight;
  float a = 0.0f;
  if (w < 1.0f) a += (1.0f - w) * sample(m.rotated.apply(pixel));
  if (w > 0.0f) a += w * sample(m.scale_only.apply(pixel));
  return a;
}

}  // namespace impasto
