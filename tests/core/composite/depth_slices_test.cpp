#include "composite/depth_slices.h"

#include "composite/a_buffer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace impasto {
namespace {

MixedOrderSettings growing_window() {
  MixedOrderSettings window;
  window.paint_order_window = 0.05;
  window.paint_order_window_growth = 0.02;
  return window;
}

TEST(PlanDepthSlices, CoversEveryDepthOnceAndReadsWithinTheBudget) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> hundredths(100, 1000);
  std::vector<float> depths;
  for (int k = 0; k < 6000; ++k) depths.push_back(float(hundredths(rng)) / 100.0f);  // repeats
  std::sort(depths.begin(), depths.end());
  for (const auto& window : {std::optional<MixedOrderSettings>(growing_window()),
                             std::optional<MixedOrderSettings>()}) {
    const size_t budget = 600;
    const std::vector<DepthSlice> slices = plan_depth_slices(depths, budget, window);
    ASSERT_GT(slices.size(), 10u);
    EXPECT_EQ(slices.front().begin, -std::numeric_limits<float>::infinity());
    EXPECT_EQ(slices.back().end, std::numeric_limits<float>::infinity());
    for (size_t s = 0; s + 1 < slices.size(); ++s) EXPECT_EQ(slices[s].end, slices[s + 1].begin);
    for (const DepthSlice& slice : slices) {
      EXPECT_LT(slice.begin, slice.end);
      size_t read = 0;
      for (float z : depths) read += z >= slice.read_begin && z < slice.read_end;
      EXPECT_LE(read, budget);
      if (!window) {
        EXPECT_EQ(slice.read_begin, slice.begin);
        EXPECT_EQ(slice.read_end, slice.end);
        continue;
      }
      // The reach of §2.2.5: S(z) within d(z)/2, the box filter within γ d(z_i)/2 <= d(z_i)/2.
      const auto d = [](double z) { return 0.05 + 0.02 * z; };
      if (std::isfinite(slice.begin)) {
        EXPECT_LE(slice.read_begin, slice.begin - d(slice.begin));
      }
      if (std::isfinite(slice.end)) {
        const double back = slice.end + d(slice.end) / 2;
        EXPECT_GE(slice.read_end, back + d(back) / 2);
      }
    }
    // Every depth lies in exactly one slice.
    for (float z : depths) {
      int holding = 0;
      for (const DepthSlice& slice : slices) holding += z >= slice.begin && z < slice.end;
      ASSERT_EQ(holding, 1) << z;
    }
  }
  EXPECT_TRUE(plan_depth_slices({}, 10, growing_window()).empty());
}

TEST(PlanDepthSlices, RejectsAWindowThatHoldsMoreThanTheBudget) {
  std::vector<float> depths(500, 1.0f);
  depths.push_back(7.0f);
  EXPECT_THROW(plan_depth_slices(depths, 300, growing_window()), std::length_error);
  EXPECT_THROW(plan_depth_slices(depths, 300, std::nullopt), std::length_error);
  EXPECT_EQ(plan_depth_slices(depths, 500, std::nullopt).size(), 2u);
  EXPECT_EQ(plan_depth_slices(depths, 501, std::nullopt).size(), 1u);
}

// Splats in paint order over the pixels [0, 3)^2, every one covering them, depths spread
// over [1, 11] (many paint-order windows) with a repeated depth, faint enough that thousands
// of fragments show.
SplatList deep_pile(int count) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  SplatList splats;
  for (int k = 0; k < count; ++k) {
    Splat s{};
    s.center = Vec2f(1.5f + 0.3f * u(rng), 1.5f + 0.3f * u(rng));
    s.radius = 4.0f;
    s.depth = k % 50 == 0 ? 2.0f : 1.0f + 10.0f * u(rng);
    s.axis = rotation_axis(6.3 * u(rng));
    s.alpha = 0.002f + 0.01f * u(rng);
    s.color = Vec3f(u(rng), u(rng), u(rng));
    s.stroke = k / 4;
    s.stroke_number = k / 4;
    splats.push_back(s);
  }
  return splats;
}

struct TileResult {
  ImageRGBA color;
  ImageFloat depth;
  DeepTileSamples deep;
};

TileResult composite(const SplatList& splats, const PixelCompositing& compositing,
                     size_t budget_fragments, bool deep) {
  const std::vector<Brush> brushes{Brush::soft_round(32)};
  SplatShading shading;
  shading.brushes = &brushes;
  std::vector<uint32_t> order(splats.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = uint32_t(i);
  const PixelRect window{0, 0, 3, 3};
  TileResult r{ImageRGBA(3, 3), ImageFloat(3, 3), {}};
  TileABufferWorkspace workspace;
  composite_tile_a_buffer(splats, order.data(), order.data() + order.size(), shading, window,
                          window, Vec4f(0.1f, 0.2f, 0.3f, 1.0f), compositing,
                          budget_fragments * TileABuffer::kBytesPerFragment, workspace, r.color,
                          r.depth, deep ? &r.deep : nullptr);
  return r;
}

std::vector<std::vector<DeepSample>> samples_by_pixel(const DeepTileSamples& deep) {
  std::vector<std::vector<DeepSample>> by_pixel(9);
  for (size_t k = 0; k < deep.samples.size(); ++k) by_pixel[deep.pixel[k]].push_back(deep.samples[k]);
  return by_pixel;
}

void expect_same_pixels(const TileResult& whole, const TileResult& sliced) {
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) {
      for (int c = 0; c < 4; ++c)
        EXPECT_NEAR(whole.color.at(x, y)[c], sliced.color.at(x, y)[c], 2e-5) << x << "," << y;
      EXPECT_EQ(whole.depth.at(x, y), sliced.depth.at(x, y));
    }
}

TEST(DepthSlicedPixels, EqualTheWholePixelForEveryMethod) {
  const SplatList splats = deep_pile(6000);
  const size_t whole_budget = 1u << 26, slice_budget = 900;  // the window holds about 400
  PixelCompositing compositing;
  compositing.mixed_order.opaque_transmittance = 0.0;  // exact: every slice counts
  for (const double growth : {0.0, 0.02}) {
    compositing.mixed_order.paint_order_window = 0.05;
    compositing.mixed_order.paint_order_window_growth = growth;
    compositing.mixed_order.opaque_transmittance = 0.0;
    for (const ABufferComposite method : {ABufferComposite::MixedOrder, ABufferComposite::DepthOnly}) {
      compositing.method = method;
      SCOPED_TRACE(testing::Message() << "growth " << growth << " method " << int(method));
      const TileResult whole = composite(splats, compositing, whole_budget, true);
      const TileResult sliced = composite(splats, compositing, slice_budget, true);
      expect_same_pixels(whole, sliced);
      // Each pixel has the same deep samples, in the same depth order (the pixels come in
      // another order: the sliced tile was split down to single pixels first).
      const std::vector<std::vector<DeepSample>> want = samples_by_pixel(whole.deep),
                                                 got = samples_by_pixel(sliced.deep);
      for (size_t p = 0; p < want.size(); ++p) {
        ASSERT_GT(want[p].size(), 5000u);
        ASSERT_EQ(want[p].size(), got[p].size());
        for (size_t k = 0; k < want[p].size(); ++k) {
          ASSERT_EQ(want[p][k].depth, got[p][k].depth);
          ASSERT_NEAR(want[p][k].alpha, got[p][k].alpha, 1e-7);
          for (int c = 0; c < 3; ++c) ASSERT_NEAR(want[p][k].color[c], got[p][k].color[c], 1e-5);
        }
      }
    }
  }
  // Depth offset in opacity passes (two layers, opacities 0.4 and 1): the A-buffer path.
  std::vector<float> opacity(splats.size() / 4 + 1);
  for (size_t s = 0; s < opacity.size(); ++s) opacity[s] = s % 2 ? 0.4f : 1.0f;
  const OpacityPasses passes = layer_opacity_passes(opacity);
  compositing.method = ABufferComposite::DepthOffset;
  {
    SCOPED_TRACE("depth offset, one pass");
    expect_same_pixels(composite(splats, compositing, whole_budget, false),
                       composite(splats, compositing, slice_budget, false));
  }
  compositing.opacity_passes = &passes;
  expect_same_pixels(composite(splats, compositing, whole_budget, false),
                     composite(splats, compositing, slice_budget, false));
}

}  // namespace
}  // namespace impasto
