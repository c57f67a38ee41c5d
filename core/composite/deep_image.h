#pragma once
// A deep image of a render window: per pixel, the deep samples of mixed-order compositing
// (c''_i, α_i, z_i; see DeepSample) in depth order, and its deep OpenEXR file. Flattening
// the samples front to back (OpenEXR's deep compositing, `oiiotool --flatten`, Nuke's
// DeepToImage) reproduces the mixed-order image without its background, so a compositor can
// merge an impasto render with other deep renders.
#include "composite/mixed_order.h"

#include <cstdint>
#include <string>
#include <vector>

namespace impasto {

// The deep samples that one tile (or one part of a tile) produced, each with its pixel.
struct DeepTileSamples {
  FrameVector<uint32_t> pixel;      // window pixel index y * width + x, rows bottom-up
  FrameVector<DeepSample> samples;  // same length; each pixel's samples in depth order
};

class DeepImage {
 public:
  DeepImage() = default;
  // Gathers the samples of all tiles of a width x height window: every pixel's samples come
  // from one tile, in the order that tile gave them.
  DeepImage(int width, int height, const std::vector<DeepTileSamples>& tiles);

  int width() const { return width_; }
  int height() const { return height_; }
  size_t total_samples() const { return samples_.size(); }
  size_t sample_count(int x, int y) const {
    const size_t p = pixel(x, y);
    return size_t(first_[p + 1] - first_[p]);
  }
  const DeepSample* samples(int x, int y) const { return samples_.data() + first_[pixel(x, y)]; }

 private:
  size_t pixel(int x, int y) const { return size_t(y) * size_t(width_) + size_t(x); }
  int width_ = 0, height_ = 0;
  std::vector<uint64_t> first_;  // pixel p's samples: [first[p], first[p + 1])
  std::vector<DeepSample> samples_;
};

// Writes `image` as a deep scanline OpenEXR file (channels R, G, B, A premultiplied and Z,
// 32-bit float, ZIPS compression, row 0 at the top as EXR stores it). Throws
// std::runtime_error with OpenImageIO's message when the file cannot be written.
void write_deep_exr(const DeepImage& image, const std::string& path);

}  // namespace impasto
