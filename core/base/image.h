#pragma once
// Float RGBA images and single-channel float images, rows stored bottom-up like Blender's
// render results (row 0 is the bottom of the frame).
#include "base/frame_memory.h"
#include "base/vec.h"

#include <cstddef>

namespace impasto {

template <typename Pixel>
class Image {
 public:
  Image() = default;
  Image(int width, int height, const Pixel& fill = Pixel(0))
      : width_(width), height_(height), pixels_(size_t(width) * size_t(height), fill) {}

  int width() const { return width_; }
  int height() const { return height_; }
  Pixel& at(int x, int y) { return pixels_[size_t(y) * size_t(width_) + size_t(x)]; }
  const Pixel& at(int x, int y) const { return pixels_[size_t(y) * size_t(width_) + size_t(x)]; }
  Pixel* data() { return pixels_.data(); }
  const Pixel* data() const { return pixels_.data(); }
  size_t pixel_count() const { return pixels_.size(); }

 private:
  int width_ = 0;
  int height_ = 0;
  FrameVector<Pixel> pixels_;
};

using ImageRGBA = Image<Vec4f>;   // premultiplied linear RGB and alpha
using ImageFloat = Image<float>;  // one channel: depth, brush or canvas alpha

// Bilinear sample of a single-channel image at continuous texel coordinates (texel (i, j)
// has its centre at (i + 0.5, j + 0.5)). `wrap` repeats the image, otherwise edges clamp.
float sample_bilinear(const ImageFloat& image, float x, float y, bool wrap);

}  // namespace impasto
