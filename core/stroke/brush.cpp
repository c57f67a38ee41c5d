#include "stroke/brush.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace impasto {

namespace {
// Box-filters an image to half its size (odd sizes round up, clamping at the edge).
ImageFloat half_size(const ImageFloat& image) {
  const int w = std::max(1, (image.width() + 1) / 2), h = std::max(1, (image.height() + 1) / 2);
  ImageFloat half(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float sum = 0.0f;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx)
          sum += image.at(std::min(2 * x + dx, image.width() - 1),
                          std::min(2 * y + dy, image.height() - 1));
      half.at(x, y) = 0.25f * sum;
    }
  return half;
}
}  // namespace

Brush::Brush(ImageFloat alpha) {
  levels_.push_back(std::move(alpha));
  while (levels_.back().width() > kSmallestLevel && levels_.back().height() > kSmallestLevel)
    levels_.push_back(half_size(levels_.back()));
  // A non-zero texel's bilinear footprint reaches one texel beyond its centre; a level's
  // support is the farthest such point, in half-side units.
  for (const ImageFloat& level : levels_) {
    ImageFloat padded(level.width() + 2 * kBrushPadding, level.height() + 2 * kBrushPadding, 0.0f);
    for (int y = 0; y < level.height(); ++y)
      for (int x = 0; x < level.width(); ++x)
        padded.at(x + kBrushPadding, y + kBrushPadding) = level.at(x, y);
    padded_levels_.push_back(std::move(padded));
    float support = 0.0f;
    const float w = float(level.width()), h = float(level.height());
    for (int y = 0; y < level.height(); ++y)
      for (int x = 0; x < level.width(); ++x) {
        if (level.at(x, y) <= 0.0f) continue;
        const float dx = (std::abs(x + 0.5f - 0.5f * w) + 1.0f) / (0.5f * w);
        const float dy = (std::abs(y + 0.5f - 0.5f * h) + 1.0f) / (0.5f * h);
        support = std::max(support, std::sqrt(dx * dx + dy * dy));
      }
    support_radius_.push_back(support);
  }
}

Brush Brush::soft_round(int size) {
  if (size < 4) throw std::invalid_argument("soft round brush needs at least 4 texels");
  ImageFloat alpha(size, size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const float u = (x + 0.5f) / size * 2.0f - 1.0f, v = (y + 0.5f) / size * 2.0f - 1.0f;
      const float r2 = u * u + v * v;
      alpha.at(x, y) = r2 < 1.0f ? (1.0f - r2) * (1.0f - r2) : 0.0f;
    }
  return Brush(std::move(alpha));
}

Brush Brush::from_file(const std::string& path) {
  auto input = OIIO::ImageInput::open(path);
  if (!input)
    throw std::runtime_error("cannot read brush image '" + path + "': " + OIIO::geterror());
  const OIIO::ImageSpec& spec = input->spec();
  const int w = spec.width, h = spec.height, channels = spec.nchannels;
  if (w <= 0 || h <= 0 || channels <= 0)
    throw std::runtime_error("brush image '" + path + "' is empty");
  std::vector<float> pixels(size_t(w) * h * channels);
  if (!input->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, pixels.data()))
    throw std::runtime_error("cannot read brush image '" + path + "': " + input->geterror());
  input->close();
  ImageFloat alpha(w, h);
  const int alpha_channel = spec.alpha_channel;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      // OpenImageIO gives scanlines top-down; our images are bottom-up.
      const float* p = &pixels[(size_t(h - 1 - y) * w + x) * channels];
      float a;
      if (alpha_channel >= 0) {
        a = p[alpha_channel];
      } else if (channels >= 3) {
        a = 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2];
      } else {
        a = p[0];
      }
      alpha.at(x, y) = std::clamp(a, 0.0f, 1.0f);
    }
  return Brush(std::move(alpha));
}

Brush Brush::from_alpha(ImageFloat alpha) {
  if (alpha.width() <= 0 || alpha.height() <= 0)
    throw std::invalid_argument("brush alpha image is empty");
  for (size_t i = 0; i < alpha.pixel_count(); ++i) {
    if (!std::isfinite(alpha.data()[i]))
      throw std::invalid_argument("brush alpha image has non-finite values");
    alpha.data()[i] = std::clamp(alpha.data()[i], 0.0f, 1.0f);
  }
  return Brush(std::move(alpha));
}

float Brush::level_of_detail(float diameter_px) const {
  const float texels_per_pixel = float(std::max(width(), height())) / std::max(diameter_px, 1e-3f);
  const float level = texels_per_pixel <= 1.0f ? 0.0f : std::log2(texels_per_pixel);
  return std::min(level, float(level_count() - 1));
}

float Brush::sample(int level, float u, float v) const {
  if (u < 0.0f || u > 1.0f || v < 0.0f || v > 1.0f) return 0.0f;
  const ImageFloat& image = levels_[level];
  return sample_bilinear(image, u * image.width(), v * image.height(), false);
}

}  // namespace impasto
