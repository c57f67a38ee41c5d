#pragma once
// Brush stamp textures T (§2.1.1): only their alpha matters, the stroke colour is c. A brush
// keeps a mip chain so that small splats sample a prefiltered level instead of aliasing.
#include "base/image.h"

#include <string>
#include <vector>

namespace impasto {

constexpr int kBrushPadding = 2;
constexpr int kSmallestLevel = 4;

class Brush {
 public:
  // The built-in soft round brush: alpha = (1 - r^2)^2 inside the unit disc, r the distance
  // from the centre in units of the splat radius. `size` texels square (>= 4).
  static Brush soft_round(int size = 64);

  // Any image OpenImageIO reads, used as alpha: its alpha channel, or its luminance when it
  // has none. Throws std::runtime_error naming the path when the file cannot be read.
  static Brush from_file(const std::string& path);

  // An alpha image in [0, 1]; throws std::invalid_argument if it is empty or not finite.
  static Brush from_alpha(ImageFloat alpha);

  int width() const { return levels_.front().width(); }
  int height() const { return levels_.front().height(); }
  const ImageFloat& level(int index) const { return levels_[index]; }
  // `level` with a border of kBrushPadding zero texels on every side, so that bilinear
  // lookups in and around the brush square need no clamping: texel (i, j) of the level is
  // (i + kBrushPadding, j + kBrushPadding) here.
  const ImageFloat& padded_level(int index) const { return padded_levels_[index]; }
  int level_count() const { return int(levels_.size()); }

  // The continuous mip level at which texels are one screen pixel for a splat `diameter_px`
  // wide: log2(texels per pixel), clamped to [0, level_count() - 1]. Splats blend the two
  // levels around it (trilinear filtering), so their look changes continuously with size.
  // The chain stops at the first level with a side of kSmallestLevel texels or less.
  float level_of_detail(float diameter_px) const;

  // Bilinear alpha at (u, v) in [0, 1]^2 over the splat's square (outside: 0), from `level`.
  float sample(int level, float u, float v) const;

  // Distance from the square's centre, in units of half its side, beyond which the bilinear
  // alpha of `level` is zero (about 1 for the soft round brush; a full square reaches past
  // its corners by one texel). Rasterisation visits only pixels within it.
  float support_radius(int level) const { return support_radius_[level]; }

 private:
  explicit Brush(ImageFloat alpha);
  std::vector<ImageFloat> levels_;  // level 0 full size, each next one half as large
  std::vector<ImageFloat> padded_levels_;
  std::vector<float> support_radius_;  // per level
};

}  // namespace impasto
