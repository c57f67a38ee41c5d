#include "composite/a_buffer.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace impasto {
namespace {

// Overlapping random splats over a 40 x 30 frame, stroke numbers increasing with the index.
SplatList random_splats(std::mt19937& rng, int count) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  SplatList splats;
  for (int k = 0; k < count; ++k) {
    Splat s{};
    s.center = Vec2f(-5.0f + 50.0f * u(rng), -5.0f + 40.0f * u(rng));
    s.radius = 1.0f + 6.0f * u(rng);
    s.depth = 1.0f + u(rng);
    s.axis = rotation_axis(6.3 * u(rng));
    s.alpha = 0.2f + 0.8f * u(rng);
    s.color = Vec3f(u(rng), u(rng), u(rng));
    s.stroke = k / 3;
    s.stroke_number = k / 3;
    s.brush = 0;
    splats.push_back(s);
  }
  return splats;
}

TEST(TileABuffer, KeepsEveryFragmentOfEveryPixelInArrivalOrder) {
  std::mt19937 rng(3);
  const SplatList splats = random_splats(rng, 150);
  const std::vector<Brush> brushes{Brush::soft_round(32)};
  SplatShading shading;
  shading.brushes = &brushes;
  std::vector<uint32_t> order(splats.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = uint32_t(i);
  const PixelRect rect{3, 2, 31, 23};
  TileABuffer buffer;
  buffer.fill(splats, order.data(), order.data() + order.size(), shading, rect);
  // Expected: each pixel's fragments as rasterize_splat yields them, splat by splat.
  std::vector<std::vector<MixedOrderFragment>> expected(size_t(rect.width * rect.height));
  for (const Splat& splat : splats)
    rasterize_splat(splat, shading, rect, [&](int x, int y, float alpha) {
      expected[size_t((y - rect.y0) * rect.width + (x - rect.x0))].push_back(
          {splat.color * alpha, alpha, splat.depth, splat.stroke_number});
    });
  size_t total = 0;
  for (int y = 0; y < rect.height; ++y)
    for (int x = 0; x < rect.width; ++x) {
      const auto& want = expected[size_t(y * rect.width + x)];
      ASSERT_EQ(buffer.pixel_count(x, y), want.size());
      const MixedOrderFragment* got = buffer.pixel_begin(x, y);
      for (size_t k = 0; k < want.size(); ++k) {
        EXPECT_EQ(got[k].color, want[k].color);
        EXPECT_EQ(got[k].alpha, want[k].alpha);
        EXPECT_EQ(got[k].depth, want[k].depth);
        EXPECT_EQ(got[k].stroke_number, want[k].stroke_number);
      }
      total += want.size();
    }
  EXPECT_EQ(buffer.fragment_count(), total);
  EXPECT_GT(total, 2000u);
  EXPECT_GE(fragment_bound(splats, order.data(), order.data() + order.size(), rect), total);
  // Filled again with fewer splats, nothing of the first fill remains.
  buffer.fill(splats, order.data(), order.data() + 1, shading, rect);
  size_t again = 0;
  for (int y = 0; y < rect.height; ++y)
    for (int x = 0; x < rect.width; ++x) again += buffer.pixel_count(x, y);
  EXPECT_EQ(again, buffer.fragment_count());
  EXPECT_LT(again, 200u);
}

}  // namespace
}  // namespace impasto
