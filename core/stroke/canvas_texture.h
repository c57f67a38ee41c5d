#pragma once
// Canvas texture (§2.1.5): a repeating alpha texture fixed to each stroke's paint-time screen
// space, carried into the current view by the least-squares similarity that maps the stroke's
// current screen points onto its reference points (Horn's closed form), with the
// view-dependent fades that avoid blow-ups and flips when a stroke lines up with the view.
#include "base/image.h"
#include "base/vec.h"

#include <complex>
#include <string>

namespace impasto {

// x -> z (x - current_centroid) + reference_centroid, with z a complex number (rotation and
// uniform scale) and 2D points read as complex numbers x + yi.
struct Similarity2D {
  std::complex<double> z{1.0, 0.0};
  Vec2 current_centroid{0.0};
  Vec2 reference_centroid{0.0};

  Vec2 apply(const Vec2& x) const {
    const std::complex<double> q = z * std::complex<double>(x.x - current_centroid.x,
                                                            x.y - current_centroid.y);
    return Vec2(q.real(), q.imag()) + reference_centroid;
  }
};

// The similarity minimising E = sum_i |z (p_i - p_mean) - (r_i - r_mean)|^2 (§2.1.5):
// z = (sum d_p . d_r, sum d_p x d_r) / sum |d_p|^2. `current` and `reference` hold n points.
// With n = 1 or all current points equal, z = 1 (translation only).
Similarity2D fit_similarity(const Vec2* current, const Vec2* reference, int n);

// The transition ranges of §2.1.5; the thesis's values are the defaults.
struct CanvasFadeRanges {
  double scale_start = 0.7;     // delta_0
  double scale_end = 0.9;       // delta_1
  double rotation_start = 0.85; // gamma_0
  double rotation_end = 0.95;   // gamma_1
};

// The two transforms looked up per fragment and the weight between their alphas.
struct CanvasTextureMapping {
  Similarity2D rotated;      // z' = f(delta) z
  Similarity2D scale_only;   // z'' = |z'| + 0i
  float scale_only_weight;   // alpha = (1 - w) alpha_z' + w alpha_z''
};

// Applies the view-dependent fades to a fitted similarity:
// `delta` = |dominant stroke direction . view direction| in [0, 1];
// `width_scale` = s, the scale that keeps the texture at its paint-time size relative to the
// brush (reference pixels per current pixel: rho over the current projected width).
CanvasTextureMapping fade_canvas_mapping(const Similarity2D& fitted, double delta,
                                         double width_scale, const CanvasFadeRanges& ranges);

class CanvasTexture {
 public:
  // An alpha image repeating every `tile_px` reference-screen pixels. Throws
  // std::invalid_argument on an empty image or tile_px <= 0.
  static CanvasTexture from_alpha(ImageFloat alpha, double tile_px);
  // Any image OpenImageIO reads (alpha channel, or luminance); std::runtime_error naming the
  // path when it cannot be read.
  static CanvasTexture from_file(const std::string& path, double tile_px);

  // Alpha at a reference-screen position in pixels (bilinear, repeating).
  float sample(const Vec2& reference_px) const;
  // Alpha of a fragment at current screen position `pixel` under `mapping`.
  float alpha(const CanvasTextureMapping& mapping, const Vec2& pixel) const;

 private:
  ImageFloat alpha_;
  double tile_px_ = 1.0;
};

}  // namespace impasto
