#include "composite/deep_image.h"

#include <OpenImageIO/deepdata.h>
#include <OpenImageIO/imageio.h>

#include <stdexcept>

namespace impasto {

DeepImage::DeepImage(int width, int height, const std::vector<DeepTileSamples>& tiles)
    : width_(width), height_(height) {
  const size_t pixels = size_t(width) * size_t(height);
  // A counting sort by pixel, stable: each pixel's samples keep their depth order.
  first_.assign(pixels + 1, 0);
  size_t total = 0;
  for (const DeepTileSamples& tile : tiles) {
    for (const uint32_t p : tile.pixel) ++first_[size_t(p) + 1];
    total += tile.pixel.size();
  }
  for (size_t p = 1; p <= pixels; ++p) first_[p] += first_[p - 1];
  samples_.resize(total);
  std::vector<uint64_t> next(first_.begin(), first_.end() - 1);
  for (const DeepTileSamples& tile : tiles)
    for (size_t k = 0; k < tile.pixel.size(); ++k) samples_[next[tile.pixel[k]]++] = tile.samples[k];
}

void write_deep_exr(const DeepImage& image, const std::string& path) {
  using namespace OIIO;
  ImageSpec spec(image.width(), image.height(), 5, TypeDesc::FLOAT);
  spec.channelnames = {"R", "G", "B", "A", "Z"};
  spec.alpha_channel = 3;
  spec.z_channel = 4;
  spec.deep = true;
  spec.attribute("compression", "zips");
  DeepData deep;
  deep.init(spec);
  // EXR rows run top-down, the window's bottom-up.
  const auto exr_pixel = [&](int x, int y) {
    return int64_t(image.height() - 1 - y) * image.width() + x;
  };
  std::vector<unsigned int> counts(size_t(image.width()) * size_t(image.height()));
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
      counts[size_t(exr_pixel(x, y))] = unsigned(image.sample_count(x, y));
  deep.set_all_samples(counts);
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const DeepSample* samples = image.samples(x, y);
      const int64_t p = exr_pixel(x, y);
      for (int s = 0; s < int(image.sample_count(x, y)); ++s) {
        const DeepSample& sample = samples[s];
        const float values[5] = {sample.color.x, sample.color.y, sample.color.z, sample.alpha,
                                 sample.depth};
        for (int c = 0; c < 5; ++c) deep.set_deep_value(p, c, s, values[c]);
      }
    }
  std::unique_ptr<ImageOutput> out = ImageOutput::create(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "': " + OIIO::geterror());
  if (!out->supports("deepdata"))
    throw std::runtime_error("cannot write '" + path + "': its format holds no deep data (use .exr)");
  if (!out->open(path, spec) || !out->write_deep_image(deep) || !out->close())
    throw std::runtime_error("cannot write '" + path + "': " + out->geterror());
}

}  // namespace impasto
