#include "composite/depth_offset.h"

#include "../test_util.h"
#include "composite/splat_rasterizer.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace impasto {
namespace {

Splat splat_at(const Vec2f& center, float radius, float depth, int32_t stroke_number,
               const Vec3f& color = Vec3f(1.0f), float alpha = 1.0f) {
  Splat s{};
  s.center = center;
  s.radius = radius;
  s.depth = depth;
  s.alpha = alpha;
  s.color = color;
  s.stroke = stroke_number;
  s.stroke_number = stroke_number;
  return s;
}

TEST(DepthOffset, OffsetDepthMovesLaterStrokesTowardsViewer) {
  const Splat s = splat_at(Vec2f(0.0f), 1.0f, 5.0f, 30);
  EXPECT_DOUBLE_EQ(offset_depth(s, 0.0), 5.0);
  EXPECT_DOUBLE_EQ(offset_depth(s, 1e-3), 5.0 - 0.03);
  // The splat itself is not moved.
  EXPECT_EQ(s.depth, 5.0f);
}

TEST(DepthOffset, OrderIsAPermutationFrontToBack) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> depth(1.0f, 10.0f);
  SplatList splats;
  for (int i = 0; i < 500; ++i)
    splats.push_back(splat_at(Vec2f(0.0f), 1.0f, depth(rng), int32_t(rng() % 50)));
  const double c = 1e-3;
  const FrameVector<uint32_t> order = depth_offset_order(splats, c);
  ASSERT_EQ(order.size(), splats.size());
  std::vector<bool> seen(splats.size(), false);
  for (const uint32_t i : order) {
    ASSERT_LT(i, splats.size());
    EXPECT_FALSE(seen[i]);
    seen[i] = true;
  }
  for (size_t j = 1; j < order.size(); ++j)
    EXPECT_LE(offset_depth(splats[order[j - 1]], c), offset_depth(splats[order[j]], c));
}

TEST(DepthOffset, LaterStrokeOnSameSurfaceCompositesInFront) {
  // Two strokes painted on one slightly bumpy surface (depth noise well under c): every splat
  // of the later stroke sorts in front of every splat of the earlier one...
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> bump(-2e-5f, 2e-5f);
  const double c = 1e-4;
  SplatList splats;
  for (int i = 0; i < 50; ++i) splats.push_back(splat_at(Vec2f(20.0f + i * 0.2f, 16.0f), 6.0f, 3.0f + bump(rng), 4, Vec3f(1, 0, 0)));
  for (int i = 0; i < 50; ++i) splats.push_back(splat_at(Vec2f(20.0f + i * 0.2f, 16.0f), 6.0f, 3.0f + bump(rng), 5, Vec3f(0, 0, 1)));
  const FrameVector<uint32_t> order = depth_offset_order(splats, c);
  for (size_t j = 0; j < 50; ++j) EXPECT_EQ(splats[order[j]].stroke_number, 5) << j;
  // ... so where they overlap the pixels show the later stroke's colour.
  std::vector<Brush> brushes{Brush::soft_round(32)};
  SplatShading shading;
  shading.brushes = &brushes;
  const PixelRect window{0, 0, 48, 32};
  ImageRGBA color(48, 32);
  ImageFloat depth(48, 32);
  composite_tile_front_to_back(splats, order.data(), order.data() + order.size(), shading, window,
                               window, Vec4f(0.0f), color, depth);
  const Vec4f pixel = color.at(25, 16);
  EXPECT_GT(pixel.w, 0.999f);
  EXPECT_GT(pixel.z, 0.999f);
  EXPECT_LT(pixel.x, 1e-3f);
}

TEST(DepthOffset, FragmentsFartherApartThanOffsetStayInDepthOrder) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> depth(1.0f, 2.0f);
  const double c = 1e-3;
  SplatList splats;
  for (int i = 0; i < 400; ++i)
    splats.push_back(splat_at(Vec2f(0.0f), 1.0f, depth(rng), int32_t(rng() % 200)));
  const FrameVector<uint32_t> order = depth_offset_order(splats, c);
  std::vector<size_t> rank(splats.size());
  for (size_t j = 0; j < order.size(); ++j) rank[order[j]] = j;
  int checked = 0;
  for (size_t a = 0; a < splats.size(); ++a)
    for (size_t b = 0; b < splats.size(); ++b) {
      const double gap = double(splats[b].depth) - double(splats[a].depth);
      const double reach = c * std::abs(splats[a].stroke_number - splats[b].stroke_number);
      if (gap > reach) {
        ++checked;
        ASSERT_LT(rank[a], rank[b]) << "splat " << a << " at " << splats[a].depth << " (s "
                                    << splats[a].stroke_number << ") vs " << b << " at "
                                    << splats[b].depth << " (s " << splats[b].stroke_number << ")";
      }
    }
  EXPECT_GT(checked, 10000);
  // And within that reach the order can flip: the offset does act.
  bool flipped = false;
  for (size_t a = 0; a < splats.size() && !flipped; ++a)
    for (size_t b = 0; b < splats.size() && !flipped; ++b)
      flipped = splats[a].depth < splats[b].depth && rank[a] > rank[b];
  EXPECT_TRUE(flipped);
}

TEST(DepthOffset, OrderIsDeterministic) {
  // Many equal keys: they keep stamping order, whatever the thread count.
  std::mt19937 rng(4);
  SplatList splats;
  for (int i = 0; i < 60000; ++i)
    splats.push_back(splat_at(Vec2f(0.0f), 1.0f, float(1 + rng() % 4), int32_t(rng() % 3)));
  FrameVector<uint32_t> one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = depth_offset_order(splats, 0.5);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = depth_offset_order(splats, 0.5);
  }
  EXPECT_TRUE(one == two);
  for (size_t j = 1; j < one.size(); ++j)
    if (offset_depth(splats[one[j - 1]], 0.5) == offset_depth(splats[one[j]], 0.5)) {
      ASSERT_LT(one[j - 1], one[j]) << j;
    }
}

TEST(DepthOffset, InvalidOffsetThrows) {
  const SplatList splats{splat_at(Vec2f(0.0f), 1.0f, 1.0f, 0)};
  EXPECT_THROW(depth_offset_order(splats, -1e-6), std::invalid_argument);
  EXPECT_THROW(depth_offset_order(splats, std::nan("")), std::invalid_argument);
  EXPECT_THROW(depth_offset_order(splats, INFINITY), std::invalid_argument);
  EXPECT_NO_THROW(depth_offset_order(splats, 0.0));
  EXPECT_TRUE(depth_offset_order(SplatList(), 1e-5).empty());
}

}  // namespace
}  // namespace impasto
