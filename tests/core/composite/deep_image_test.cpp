#include "composite/deep_image.h"
#include "render/frame_renderer.h"

#include "../test_util.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <random>
#include <stdexcept>

namespace impasto {
namespace {

Strokes overlapping_strokes() {
  // Three layers of strokes within the paint-order window of each other and two far behind,
  // so that replacement colours differ from the fragments' own.
  std::mt19937 rng(9);
  Strokes strokes = test::random_strokes(rng, 40, Vec3(-1.5, -1.0, -0.03), Vec3(1.5, 1.0, 0.03), 0.08f, 0.25f);
  strokes.append(test::random_strokes(rng, 15, Vec3(-1.5, -1.0, -1.0), Vec3(1.5, 1.0, -0.9), 0.1f, 0.3f));
  for (int k = 0; k < strokes.stroke_count(); ++k) strokes.stroke_number[size_t(k)] = (k * 37) % 55;
  return strokes;
}

FrameRenderer render_with_deep(CompositeMethod method, PixelRect window = {}) {
  RenderSettings settings;
  settings.method = method;
  settings.deep_samples = true;
  settings.tile_size = 16;
  FrameRenderer renderer(test::camera_at(Vec3(0.0, 0.0, 4.0), 96, 72), overlapping_strokes(),
                         {Brush::soft_round(32)}, std::nullopt, settings, window);
  EXPECT_TRUE(renderer.render());
  return renderer;
}

TEST(DeepImage, FlatteningTheSamplesGivesTheCombinedImage) {
  for (const CompositeMethod method : {CompositeMethod::MixedOrder, CompositeMethod::DepthOnly}) {
    const FrameRenderer renderer = render_with_deep(method);
    const DeepImage deep = renderer.deep_image();
    ASSERT_EQ(deep.width(), 96);
    size_t deepest = 0;
    double max_error = 0.0;
    for (int y = 0; y < deep.height(); ++y)
      for (int x = 0; x < deep.width(); ++x) {
        deepest = std::max(deepest, deep.sample_count(x, y));
        Vec4f flat(0.0f);
        const DeepSample* samples = deep.samples(x, y);
        for (size_t s = 0; s < deep.sample_count(x, y); ++s) {
          if (s > 0) {
            EXPECT_LE(samples[s - 1].depth, samples[s].depth);
          }
          flat += (1.0f - flat.w) * Vec4f(samples[s].color, samples[s].alpha);
        }
        const Vec4f combined = renderer.combined().at(x, y);
        for (int c = 0; c < 4; ++c) max_error = std::max(max_error, double(std::abs(flat[c] - combined[c])));
      }
    EXPECT_GT(deepest, 5u);
    EXPECT_LT(max_error, 1e-5);
  }
}

TEST(DeepImage, ExrFileFlattenedByOpenImageIOEqualsCombined) {
  const FrameRenderer renderer = render_with_deep(CompositeMethod::MixedOrder);
  const std::string path = (std::filesystem::temp_directory_path() / "impasto_deep_test.exr").string();
  write_deep_exr(renderer.deep_image(), path);
  OIIO::ImageBuf file(path);
  ASSERT_TRUE(file.read()) << file.geterror();
  ASSERT_TRUE(file.deep());
  const OIIO::ImageBuf flat = OIIO::ImageBufAlgo::flatten(file);
  ASSERT_FALSE(flat.has_error()) << flat.geterror();
  double max_error = 0.0;
  for (int y = 0; y < 72; ++y)
    for (int x = 0; x < 96; ++x) {
      float rgba[5];
      flat.getpixel(x, 71 - y, rgba, 5);  // EXR rows run top-down
      const Vec4f combined = renderer.combined().at(x, y);
      for (int c = 0; c < 4; ++c) max_error = std::max(max_error, double(std::abs(rgba[c] - combined[c])));
    }
  EXPECT_LT(max_error, 1e-5);
  std::remove(path.c_str());
}

TEST(DeepImage, BorderWindowHoldsTheSamePixels) {
  const FrameRenderer full = render_with_deep(CompositeMethod::MixedOrder);
  const FrameRenderer border = render_with_deep(CompositeMethod::MixedOrder, PixelRect{20, 10, 40, 30});
  const DeepImage a = full.deep_image(), b = border.deep_image();
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      ASSERT_EQ(b.sample_count(x, y), a.sample_count(x + 20, y + 10));
      for (size_t s = 0; s < b.sample_count(x, y); ++s)
        EXPECT_EQ(b.samples(x, y)[s].color, a.samples(x + 20, y + 10)[s].color);
    }
}

TEST(DeepImage, RefusesWhatDeepSamplesCannotHold) {
  RenderSettings settings;
  settings.deep_samples = true;
  settings.method = CompositeMethod::DepthOffset;
  FrameRenderer offset(test::camera_at(Vec3(0.0, 0.0, 4.0), 32, 24), overlapping_strokes(),
                       {Brush::soft_round(32)}, std::nullopt, settings);
  EXPECT_THROW(offset.prepare(), std::invalid_argument);
  settings.method = CompositeMethod::MixedOrder;
  Strokes translucent = overlapping_strokes();
  translucent.opacity[3] = 0.5f;
  FrameRenderer passes(test::camera_at(Vec3(0.0, 0.0, 4.0), 32, 24), translucent,
                       {Brush::soft_round(32)}, std::nullopt, settings);
  EXPECT_THROW(passes.prepare(), std::invalid_argument);
  settings.deep_samples = false;
  FrameRenderer without(test::camera_at(Vec3(0.0, 0.0, 4.0), 32, 24), overlapping_strokes(),
                        {Brush::soft_round(32)}, std::nullopt, settings);
  EXPECT_THROW(without.deep_image(), std::logic_error);
  EXPECT_THROW(write_deep_exr(DeepImage(), "/nonexistent-dir/x.exr"), std::runtime_error);
  EXPECT_THROW(write_deep_exr(DeepImage(), (std::filesystem::temp_directory_path() / "x.png").string()),
               std::runtime_error);
}

}  // namespace
}  // namespace impasto
