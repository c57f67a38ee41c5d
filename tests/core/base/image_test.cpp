#include "base/image.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace impasto {
namespace {

ImageFloat random_image(int width, int height, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  ImageFloat image(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) image.at(x, y) = u(rng);
  return image;
}

TEST(Image, StoresRowsBottomUp) {
  ImageRGBA image(3, 2, Vec4f(0.25f));
  EXPECT_EQ(image.pixel_count(), 6u);
  EXPECT_EQ(image.at(2, 1), Vec4f(0.25f));
  image.at(1, 1) = Vec4f(1.0f);
  EXPECT_EQ(image.data()[1 * 3 + 1], Vec4f(1.0f));
}

TEST(Image, SampleBilinearIsExactAtTexelCentres) {
  const ImageFloat image = random_image(5, 3, 1);
  for (const bool wrap : {false, true})
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 5; ++x)
        EXPECT_EQ(sample_bilinear(image, x + 0.5f, y + 0.5f, wrap), image.at(x, y));
}

TEST(Image, SampleBilinearIsBilinearBetweenCentres) {
  const ImageFloat image = random_image(6, 4, 2);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> t(0.0f, 1.0f);
  for (const bool wrap : {false, true})
    for (int y = 0; y + 1 < 4; ++y)
      for (int x = 0; x + 1 < 6; ++x) {
        const float tx = t(rng), ty = t(rng);
        const float bottom = (1 - tx) * image.at(x, y) + tx * image.at(x + 1, y);
        const float top = (1 - tx) * image.at(x, y + 1) + tx * image.at(x + 1, y + 1);
        EXPECT_NEAR(sample_bilinear(image, x + 0.5f + tx, y + 0.5f + ty, wrap),
                    (1 - ty) * bottom + ty * top, 1e-6f);
        // Linear along one axis: the midpoint is the mean.
        EXPECT_NEAR(sample_bilinear(image, x + 1.0f, y + 0.5f, wrap),
                    0.5f * (image.at(x, y) + image.at(x + 1, y)), 1e-6f);
      }
}

TEST(Image, SampleBilinearWrapsOrClampsAtEdges) {
  const ImageFloat image = random_image(4, 3, 4);
  // Left of the first texel centre: clamp holds the edge texel, wrap blends with the last.
  EXPECT_NEAR(sample_bilinear(image, 0.0f, 1.5f, false), image.at(0, 1), 1e-7f);
  EXPECT_NEAR(sample_bilinear(image, 0.0f, 1.5f, true), 0.5f * (image.at(0, 1) + image.at(3, 1)),
              1e-6f);
  EXPECT_NEAR(sample_bilinear(image, 2.5f, 3.0f, false), image.at(2, 2), 1e-7f);
  EXPECT_NEAR(sample_bilinear(image, 2.5f, 3.0f, true), 0.5f * (image.at(2, 2) + image.at(2, 0)),
              1e-6f);
  // Far outside: clamp gives the corner texel, wrap repeats with the image's period.
  EXPECT_NEAR(sample_bilinear(image, -20.0f, -20.0f, false), image.at(0, 0), 1e-7f);
  EXPECT_NEAR(sample_bilinear(image, 100.0f, 100.0f, false), image.at(3, 2), 1e-7f);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 4.0f);
  for (int i = 0; i < 100; ++i) {
    const float x = u(rng), y = u(rng);
    const float s = sample_bilinear(image, x, y, true);
    EXPECT_NEAR(sample_bilinear(image, x + 4.0f, y, true), s, 1e-5f);
    EXPECT_NEAR(sample_bilinear(image, x - 8.0f, y + 3.0f, true), s, 1e-5f);
    EXPECT_NEAR(sample_bilinear(image, x, y - 6.0f, true), s, 1e-5f);
  }
}

TEST(Image, SampleBilinearOfEmptyImageIsZero) {
  EXPECT_EQ(sample_bilinear(ImageFloat(), 0.5f, 0.5f, true), 0.0f);
  EXPECT_EQ(sample_bilinear(ImageFloat(), 0.5f, 0.5f, false), 0.0f);
}

}  // namespace
}  // namespace impasto
