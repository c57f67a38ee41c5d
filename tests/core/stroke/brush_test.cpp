#include "stroke/brush.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

namespace impasto {
namespace {

// A file name in the temporary directory, unique to this process, removed at scope exit.
struct TempFile {
  std::string path;
  explicit TempFile(const std::string& name)
      : path(::testing::TempDir() + "impasto_" + std::to_string(::getpid()) + "_" + name) {}
  ~TempFile() { std::remove(path.c_str()); }
};

// Writes `channels` x width x height floats, given top row first (OpenImageIO's order).
void write_image(const std::string& path, int width, int height, int channels,
                 const std::vector<float>& top_down, OIIO::TypeDesc format) {
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out) << OIIO::geterror();
  OIIO::ImageSpec spec(width, height, channels, format);
  if (channels == 4) spec.alpha_channel = 3;
  ASSERT_TRUE(out->open(path, spec)) << out->geterror();
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, top_down.data())) << out->geterror();
  ASSERT_TRUE(out->close());
}

TEST(Brush, SoftRoundIsOpaqueAtCentreAndClearAtCorners) {
  const Brush brush = Brush::soft_round(64);
  EXPECT_EQ(brush.width(), 64);
  EXPECT_EQ(brush.height(), 64);
  EXPECT_GT(brush.level(0).at(31, 31), 0.99f);
  EXPECT_GT(brush.level(0).at(32, 32), 0.99f);
  EXPECT_GT(brush.sample(0, 0.5f, 0.5f), 0.99f);
  for (const auto& [x, y] : {std::pair{0, 0}, std::pair{63, 0}, std::pair{0, 63}, std::pair{63, 63}})
    EXPECT_EQ(brush.level(0).at(x, y), 0.0f);
  for (const auto& [u, v] : {std::pair{0.0f, 0.0f}, std::pair{1.0f, 0.0f}, std::pair{0.0f, 1.0f},
                             std::pair{1.0f, 1.0f}, std::pair{0.05f, 0.05f}})
    EXPECT_EQ(brush.sample(0, u, v), 0.0f);
  // (1 - r^2)^2 at half the radius.
  EXPECT_NEAR(brush.sample(0, 0.75f, 0.5f), 0.5625f, 0.02f);
  EXPECT_NEAR(brush.sample(0, 0.5f, 0.25f), 0.5625f, 0.02f);
  // Outside the square: nothing.
  EXPECT_EQ(brush.sample(0, 1.2f, 0.5f), 0.0f);
  EXPECT_EQ(brush.sample(0, 0.5f, -0.1f), 0.0f);
  EXPECT_THROW(Brush::soft_round(3), std::invalid_argument);
}

TEST(Brush, FromFileOnMissingPathNamesPath) {
  const std::string path = "/nonexistent/impasto/brush_that_is_not_there.png";
  try {
    Brush::from_file(path);
    FAIL() << "from_file read a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(Brush, FromFileReadsAlphaChannelBottomUp) {
  // 6 x 4 RGBA: the top row is opaque, the rest alpha 0.2; colour is unrelated to alpha.
  for (const std::string ext : {"png", "exr"}) {
    TempFile file("alpha." + ext);
    const int w = 6, h = 4;
    std::vector<float> pixels;
    for (int row = 0; row < h; ++row)
      for (int x = 0; x < w; ++x) {
        const float alpha = row == 0 ? 1.0f : 0.2f;
        pixels.insert(pixels.end(), {0.9f * alpha, 0.1f, 0.5f * alpha, alpha});
      }
    write_image(file.path, w, h, 4, pixels,
                ext == "png" ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
    const Brush brush = Brush::from_file(file.path);
    ASSERT_EQ(brush.width(), w);
    ASSERT_EQ(brush.height(), h);
    const float tolerance = ext == "png" ? 1.0f / 255.0f : 1e-6f;
    for (int x = 0; x < w; ++x) {
      EXPECT_NEAR(brush.level(0).at(x, h - 1), 1.0f, tolerance) << ext;  // top row, stored last
      for (int y = 0; y + 1 < h; ++y) EXPECT_NEAR(brush.level(0).at(x, y), 0.2f, tolerance) << ext;
    }
  }
}

TEST(Brush, FromFileWithoutAlphaReadsLuminance) {
  for (const std::string ext : {"png", "exr"}) {
    TempFile file("rgb." + ext);
    const int w = 5, h = 3;
    std::vector<float> pixels;
    for (int row = 0; row < h; ++row)
      for (int x = 0; x < w; ++x) {
        if (row == 0)
          pixels.insert(pixels.end(), {1.0f, 1.0f, 1.0f});  // top row white
        else if (row == 1)
          pixels.insert(pixels.end(), {0.0f, 1.0f, 0.0f});  // pure green
        else
          pixels.insert(pixels.end(), {1.0f, 0.0f, 0.0f});  // bottom row pure red
      }
    write_image(file.path, w, h, 3, pixels,
                ext == "png" ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::HALF);
    const Brush brush = Brush::from_file(file.path);
    const float tolerance = 1e-3f;
    for (int x = 0; x < w; ++x) {
      EXPECT_NEAR(brush.level(0).at(x, 2), 1.0f, tolerance) << ext;
      EXPECT_NEAR(brush.level(0).at(x, 1), 0.7152f, tolerance) << ext;
      EXPECT_NEAR(brush.level(0).at(x, 0), 0.2126f, tolerance) << ext;
    }
  }
  // A single-channel image is its own alpha.
  TempFile gray("gray.exr");
  write_image(gray.path, 2, 2, 1, {0.25f, 0.5f, 0.75f, 1.0f}, OIIO::TypeDesc::FLOAT);
  const Brush brush = Brush::from_file(gray.path);
  EXPECT_NEAR(brush.level(0).at(0, 1), 0.25f, 1e-6f);
  EXPECT_NEAR(brush.level(0).at(1, 0), 1.0f, 1e-6f);
}

TEST(Brush, MipLevelsHalveDownToSmallestLevel) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (const auto& [w, h] : {std::pair{12, 5}, std::pair{37, 50}, std::pair{64, 64}, std::pair{3, 9}}) {
    ImageFloat alpha(w, h);
    for (size_t i = 0; i < alpha.pixel_count(); ++i) alpha.data()[i] = u(rng);
    const Brush brush = Brush::from_alpha(alpha);
    for (int k = 1; k < brush.level_count(); ++k) {
      EXPECT_EQ(brush.level(k).width(), std::max(1, (brush.level(k - 1).width() + 1) / 2));
      EXPECT_EQ(brush.level(k).height(), std::max(1, (brush.level(k - 1).height() + 1) / 2));
      // Only the last level may have a side of kSmallestLevel texels or less.
      EXPECT_GT(std::min(brush.level(k - 1).width(), brush.level(k - 1).height()), kSmallestLevel);
    }
    const ImageFloat& last = brush.level(brush.level_count() - 1);
    EXPECT_LE(std::min(last.width(), last.height()), kSmallestLevel) << w << "x" << h;
  }
  // Power-of-two sizes: each level is the 2x2 box average of the one above, so means agree.
  const Brush round = Brush::soft_round(64);
  ASSERT_EQ(round.level_count(), 5);  // 64, 32, 16, 8, 4
  double mean0 = 0.0;
  for (size_t i = 0; i < round.level(0).pixel_count(); ++i) mean0 += round.level(0).data()[i];
  mean0 /= double(round.level(0).pixel_count());
  for (int k = 0; k < round.level_count(); ++k) {
    EXPECT_EQ(round.level(k).width(), 64 >> k);
    double mean = 0.0;
    for (size_t i = 0; i < round.level(k).pixel_count(); ++i) mean += round.level(k).data()[i];
    mean /= double(round.level(k).pixel_count());
    EXPECT_NEAR(mean, mean0, 1e-5);
  }
  const ImageFloat& l1 = round.level(1);
  const ImageFloat& l0 = round.level(0);
  EXPECT_NEAR(l1.at(5, 9), 0.25f * (l0.at(10, 18) + l0.at(11, 18) + l0.at(10, 19) + l0.at(11, 19)),
              1e-6f);
}

TEST(Brush, PaddedLevelHasZeroBorder) {
  const Brush brush = Brush::soft_round(16);
  const int pad = kBrushPadding;
  ASSERT_GE(pad, 1);
  for (int k = 0; k < brush.level_count(); ++k) {
    const ImageFloat& level = brush.level(k);
    const ImageFloat& padded = brush.padded_level(k);
    ASSERT_EQ(padded.width(), level.width() + 2 * pad);
    ASSERT_EQ(padded.height(), level.height() + 2 * pad);
    for (int y = 0; y < padded.height(); ++y)
      for (int x = 0; x < padded.width(); ++x) {
        const bool border = x < pad || y < pad || x >= padded.width() - pad || y >= padded.height() - pad;
        EXPECT_EQ(padded.at(x, y), border ? 0.0f : level.at(x - pad, y - pad));
      }
  }
}

// Bilinear on the zero-padded level at brush-square coordinates (u, v) ([0, 1]^2 is the
// square; lookups may reach a little outside it).
float padded_bilinear(const Brush& brush, int level, float u, float v) {
  const ImageFloat& image = brush.level(level);
  return sample_bilinear(brush.padded_level(level), u * image.width() + float(kBrushPadding),
                         v * image.height() + float(kBrushPadding), false);
}

TEST(Brush, SupportRadiusBoundsEveryNonZeroTexel) {
  std::vector<Brush> brushes;
  brushes.push_back(Brush::soft_round(64));
  brushes.push_back(Brush::soft_round(9));
  brushes.push_back(Brush::from_alpha(ImageFloat(8, 8, 1.0f)));  // full square
  ImageFloat corner(10, 6, 0.0f);
  corner.at(9, 5) = 1.0f;  // one texel in a corner
  corner.at(2, 1) = 0.5f;
  brushes.push_back(Brush::from_alpha(corner));
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  ImageFloat sparse(16, 16, 0.0f);
  for (int i = 0; i < 5; ++i) sparse.at(int(rng() % 16), int(rng() % 16)) = u(rng);
  brushes.push_back(Brush::from_alpha(sparse));
  for (size_t b = 0; b < brushes.size(); ++b) {
    const Brush& brush = brushes[b];
    for (int k = 0; k < brush.level_count(); ++k) {
      const float support = brush.support_radius(k);
      const float reach_u = 1.0f / brush.level(k).width(), reach_v = 1.0f / brush.level(k).height();
      float farthest = 0.0f;
      constexpr int kSteps = 240;
      for (int j = 0; j <= kSteps; ++j)
        for (int i = 0; i <= kSteps; ++i) {
          // The square and a texel around it.
          const float su = -reach_u + (1.0f + 2.0f * reach_u) * float(i) / kSteps;
          const float sv = -reach_v + (1.0f + 2.0f * reach_v) * float(j) / kSteps;
          if (padded_bilinear(brush, k, su, sv) <= 0.0f) continue;
          const float dx = 2.0f * su - 1.0f, dy = 2.0f * sv - 1.0f;  // half-side units
          farthest = std::max(farthest, std::sqrt(dx * dx + dy * dy));
        }
      EXPECT_LE(farthest, support + 1e-5f) << "brush " << b << " level " << k;
    }
  }
  // Tight for the soft round brush: about its unit disc plus a texel.
  EXPECT_LT(brushes[0].support_radius(0), 1.05f);
  EXPECT_GT(brushes[0].support_radius(0), 0.95f);
  // A full square reaches its corners (and a texel beyond).
  EXPECT_GE(brushes[2].support_radius(0), std::sqrt(2.0f));
}

TEST(Brush, LevelOfDetailIsLog2OfTexelsPerPixel) {
  const Brush brush = Brush::soft_round(64);
  EXPECT_FLOAT_EQ(brush.level_of_detail(64.0f), 0.0f);
  EXPECT_FLOAT_EQ(brush.level_of_detail(500.0f), 0.0f);
  EXPECT_FLOAT_EQ(brush.level_of_detail(32.0f), 1.0f);
  EXPECT_FLOAT_EQ(brush.level_of_detail(16.0f), 2.0f);
  EXPECT_NEAR(brush.level_of_detail(20.0f), std::log2(3.2f), 1e-6f);
  EXPECT_FLOAT_EQ(brush.level_of_detail(0.01f), float(brush.level_count() - 1));
  EXPECT_FLOAT_EQ(brush.level_of_detail(0.0f), float(brush.level_count() - 1));
  // Continuous and non-increasing in the diameter: no jumps as a splat grows.
  float previous = brush.level_of_detail(0.1f);
  for (float d = 0.1f; d < 100.0f; d *= 1.001f) {
    const float lod = brush.level_of_detail(d);
    EXPECT_LE(lod, previous + 1e-6f);
    EXPECT_LT(previous - lod, 0.01f) << "diameter " << d;
    previous = lod;
  }
}

TEST(Brush, FromAlphaRejectsEmptyOrNonFinite) {
  EXPECT_THROW(Brush::from_alpha(ImageFloat()), std::invalid_argument);
  ImageFloat nan(4, 4, 0.5f);
  nan.at(1, 2) = std::nanf("");
  EXPECT_THROW(Brush::from_alpha(nan), std::invalid_argument);
  ImageFloat out_of_range(2, 2, 3.0f);
  out_of_range.at(0, 0) = -1.0f;
  const Brush clamped = Brush::from_alpha(out_of_range);
  EXPECT_EQ(clamped.level(0).at(0, 0), 0.0f);
  EXPECT_EQ(clamped.level(0).at(1, 1), 1.0f);
}

}  // namespace
}  // namespace impasto
