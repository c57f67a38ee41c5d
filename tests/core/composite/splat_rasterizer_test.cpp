#include "composite/splat_rasterizer.h"

#include "../test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace impasto {
namespace {

// A brush whose alpha lies in the +u half only (a bar right of centre), to see rotations.
Brush lopsided_brush() {
  ImageFloat alpha(32, 32, 0.0f);
  for (int y = 12; y < 20; ++y)
    for (int x = 22; x < 30; ++x) alpha.at(x, y) = 1.0f;
  return Brush::from_alpha(alpha);
}

// A random texture with non-zero edges, non-square.
Brush noisy_brush() {
  std::mt19937 rng(77);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  ImageFloat alpha(24, 16);
  for (size_t i = 0; i < alpha.pixel_count(); ++i) alpha.data()[i] = u(rng);
  return Brush::from_alpha(alpha);
}

std::vector<Brush> test_brushes() {
  std::vector<Brush> brushes;
  brushes.push_back(Brush::soft_round(32));
  brushes.push_back(lopsided_brush());
  brushes.push_back(noisy_brush());
  return brushes;
}

struct Composite {
  ImageRGBA color;
  ImageFloat depth;
};

// The over operator from the definitions, front to back, per pixel, in double precision, on
// the fragments rasterize_splat yields for each splat of `order` in turn.
Composite reference_composite(const SplatList& splats, const std::vector<uint32_t>& order,
                              const SplatShading& shading, const PixelRect& window,
                              const Vec4f& background) {
  const size_t n = size_t(window.width) * size_t(window.height);
  std::vector<Vec4> accumulated(n, Vec4(0.0, 0.0, 0.0, 1.0));  // colour, transmittance
  std::vector<float> depth(n, kEmptyDepth);
  for (const uint32_t index : order) {
    const Splat& s = splats[index];
    rasterize_splat(s, shading, window, [&](int x, int y, float alpha) {
      const size_t i = size_t(y - window.y0) * size_t(window.width) + size_t(x - window.x0);
      const double t = accumulated[i].w, weight = t * alpha;
      accumulated[i] += Vec4(weight * Vec3(s.color), -weight);
      if (t > 1.0 - 1.0 / 255.0 && accumulated[i].w <= 1.0 - 1.0 / 255.0) depth[i] = s.depth;
    });
  }
  Composite out{ImageRGBA(window.width, window.height), ImageFloat(window.width, window.height)};
  for (int y = 0; y < window.height; ++y)
    for (int x = 0; x < window.width; ++x) {
      const size_t i = size_t(y) * size_t(window.width) + size_t(x);
      const double t = accumulated[i].w;
      out.color.at(x, y) = Vec4f(Vec3f(Vec3(accumulated[i]) + t * Vec3(Vec3f(background))),
                                 float(1.0 - t + t * background.w));
      out.depth.at(x, y) = depth[i];
    }
  return out;
}

SplatList random_splats(std::mt19937& rng, int count, const PixelRect& area, int brush_count) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  SplatList splats;
  for (int i = 0; i < count; ++i) {
    Splat s{};
    s.center = Vec2f(area.x0 - 10 + (area.width + 20) * u(rng), area.y0 - 10 + (area.height + 20) * u(rng));
    s.radius = 0.3f + 15.0f * u(rng) * u(rng);
    s.depth = 1.0f + 9.0f * u(rng);
    s.axis = rotation_axis(float(M_PI) * (2.0f * u(rng) - 1.0f));
    s.alpha = 0.1f + 0.9f * u(rng);
    s.color = Vec3f(u(rng), u(rng), u(rng));
    s.stroke = i;
    s.stroke_number = i;
    s.brush = int32_t(rng() % uint32_t(brush_count));
    splats.push_back(s);
  }
  return splats;
}

void expect_close(const Composite& reference, const ImageRGBA& color, const ImageFloat& depth,
                  double tolerance) {
  double worst = 0.0;
  int depth_mismatches = 0;
  for (int y = 0; y < color.height(); ++y)
    for (int x = 0; x < color.width(); ++x) {
      for (int c = 0; c < 4; ++c)
        worst = std::max(worst, double(std::abs(color.at(x, y)[c] - reference.color.at(x, y)[c])));
      depth_mismatches += depth.at(x, y) != reference.depth.at(x, y);
    }
  EXPECT_LE(worst, tolerance);
  // The depth pass switches at an alpha threshold; float rounding may move a pixel or two.
  EXPECT_LE(depth_mismatches, 2);
}

TEST(SplatRasterizer, CompositeMatchesOverOperatorReference) {
  const std::vector<Brush> brushes = test_brushes();
  SplatShading shading;
  shading.brushes = &brushes;
  const PixelRect window{0, 0, 64, 48};
  const Vec4f background(0.1f, 0.2f, 0.3f, 0.5f);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 4; ++trial) {
    SplatList splats = random_splats(rng, 60, window, 3);
    if (trial == 3)  // opaque enough that pixels reach kOpaqueTransmittance and stop
      for (Splat& s : splats) s.alpha = 1.0f, s.radius += 10.0f;
    std::vector<uint32_t> order(splats.size());
    std::iota(order.begin(), order.end(), 0u);
    std::shuffle(order.begin(), order.end(), rng);
    const Composite reference = reference_composite(splats, order, shading, window, background);
    // The whole window as one tile.
    ImageRGBA color(64, 48, Vec4f(-1.0f));
    ImageFloat depth(64, 48, -1.0f);
    composite_tile_front_to_back(splats, order.data(), order.data() + order.size(), shading, window,
                                 window, background, color, depth);
    expect_close(reference, color, depth, kOpaqueTransmittance + 2e-5);
    // Binned into tiles of 16 (odd remainders at the edges of a 64 x 47 window too).
    for (const PixelRect w : {window, PixelRect{0, 0, 64, 47}}) {
      const TileGrid grid(w, 16);
      const FrameVector<uint32_t> frame_order(order.begin(), order.end());
      const TileBins bins = bin_splats_to_tiles(splats, frame_order, grid);
      ImageRGBA tiled(w.width, w.height, Vec4f(-1.0f));
      ImageFloat tiled_depth(w.width, w.height, -1.0f);
      for (int t = 0; t < grid.tile_count(); ++t)
        composite_tile_front_to_back(splats, bins.begin(t), bins.end(t), shading, grid.tile(t), w,
                                     background, tiled, tiled_depth);
      expect_close(w.height == 48 ? reference : reference_composite(splats, order, shading, w, background),
                   tiled, tiled_depth, kOpaqueTransmittance + 2e-5);
    }
  }
}

TEST(SplatRasterizer, CompositeWithCanvasTextureMatchesReference) {
  const std::vector<Brush> brushes = test_brushes();
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  ImageFloat paper(8, 8);
  for (size_t i = 0; i < paper.pixel_count(); ++i) paper.data()[i] = 0.3f + 0.7f * u(rng);
  const CanvasTexture canvas = CanvasTexture::from_alpha(paper, 12.0);
  const PixelRect window{0, 0, 48, 40};
  SplatList splats = random_splats(rng, 30, window, 3);
  std::vector<CanvasTextureMapping> mapping;
  for (size_t k = 0; k < splats.size(); ++k) {
    Similarity2D z;
    z.z = std::polar(0.5 + u(rng), 6.0 * u(rng));
    z.current_centroid = Vec2(20.0 * u(rng), 20.0 * u(rng));
    mapping.push_back(fade_canvas_mapping(z, u(rng), 1.0, CanvasFadeRanges()));
  }
  SplatShading shading;
  shading.brushes = &brushes;
  shading.canvas = &canvas;
  shading.canvas_mapping = &mapping;
  std::vector<uint32_t> order(splats.size());
  std::iota(order.begin(), order.end(), 0u);
  const Composite reference = reference_composite(splats, order, shading, window, Vec4f(0.0f));
  ImageRGBA color(48, 40);
  ImageFloat depth(48, 40);
  composite_tile_front_to_back(splats, order.data(), order.data() + order.size(), shading, window,
                               window, Vec4f(0.0f), color, depth);
  expect_close(reference, color, depth, kOpaqueTransmittance + 2e-5);
  // Each fragment's alpha is the brush alpha times the canvas alpha at the pixel centre.
  SplatShading plain;
  plain.brushes = &brushes;
  for (const Splat& s : splats) {
    ImageFloat without(48, 40, 0.0f);
    rasterize_splat(s, plain, window, [&](int x, int y, float a) { without.at(x, y) = a; });
    rasterize_splat(s, shading, window, [&](int x, int y, float a) {
      const float paper_alpha = canvas.alpha(mapping[size_t(s.stroke)], Vec2(x + 0.5, y + 0.5));
      ASSERT_NEAR(a, without.at(x, y) * paper_alpha, 1e-6f);
      ASSERT_GT(paper_alpha, 0.29f);
    });
  }
}

TEST(SplatRasterizer, FrontSplatCoversWhatIsBehind) {
  // 30 opaque full-square splats on one spot, nearest first: the first one's colour wins,
  // to within kOpaqueTransmittance.
  const std::vector<Brush> brushes{Brush::from_alpha(ImageFloat(8, 8, 1.0f))};
  SplatShading shading;
  shading.brushes = &brushes;
  SplatList splats;
  for (int i = 0; i < 30; ++i) {
    Splat s{};
    s.center = Vec2f(8.0f, 8.0f);
    s.radius = 6.0f;
    s.alpha = i == 0 ? 0.9999f : 1.0f;
    s.depth = float(i + 1);
    s.color = i == 0 ? Vec3f(1.0f, 0.0f, 0.0f) : Vec3f(0.0f, 1.0f, 1.0f);
    splats.push_back(s);
  }
  std::vector<uint32_t> order(splats.size());
  std::iota(order.begin(), order.end(), 0u);
  const PixelRect window{0, 0, 16, 16};
  ImageRGBA color(16, 16);
  ImageFloat depth(16, 16);
  composite_tile_front_to_back(splats, order.data(), order.data() + order.size(), shading, window,
                               window, Vec4f(0.0f, 0.0f, 1.0f, 1.0f), color, depth);
  const Vec4f centre = color.at(8, 8);
  EXPECT_NEAR(centre.x, 0.9999f, 1e-6f);
  EXPECT_NEAR(centre.y, 1e-4f, kOpaqueTransmittance + 1e-6f);
  EXPECT_NEAR(centre.w, 1.0f, 1e-6f);
  EXPECT_EQ(depth.at(8, 8), 1.0f);
  // Outside every splat: the background, and no depth.
  EXPECT_EQ(color.at(0, 15), Vec4f(0.0f, 0.0f, 1.0f, 1.0f));
  EXPECT_EQ(depth.at(0, 15), kEmptyDepth);
}

TEST(SplatRasterizer, SymmetricBrushGivesSymmetricFootprint) {
  // The soft round brush centred between pixels: mirror pixels get the same alpha.
  const std::vector<Brush> brushes{Brush::soft_round(64), Brush::soft_round(8)};
  SplatShading shading;
  shading.brushes = &brushes;
  for (const int brush : {0, 1})
    for (const float radius : {3.0f, 7.5f, 20.0f}) {
      Splat s{};
      s.center = Vec2f(32.0f, 32.0f);
      s.radius = radius;
      s.alpha = 1.0f;
      s.brush = brush;
      ImageFloat alpha(64, 64, 0.0f);
      rasterize_splat(s, shading, PixelRect{0, 0, 64, 64},
                      [&](int x, int y, float a) { alpha.at(x, y) = a; });
      for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
          ASSERT_NEAR(alpha.at(x, y), alpha.at(63 - x, y), 1e-5f)
              << "brush " << brush << " radius " << radius << " at " << x << "," << y;
          ASSERT_NEAR(alpha.at(x, y), alpha.at(x, 63 - y), 1e-5f)
              << "brush " << brush << " radius " << radius << " at " << x << "," << y;
        }
      EXPECT_GT(alpha.at(32, 32), radius > 5.0f ? 0.9f : 0.7f);
    }
}

TEST(SplatRasterizer, RotationRotatesFootprintCounterClockwise) {
  const std::vector<Brush> brushes{lopsided_brush()};
  SplatShading shading;
  shading.brushes = &brushes;
  double reference_distance = -1.0;
  for (const double angle : {0.0, M_PI / 2, M_PI, -M_PI / 2, 0.6, 2.5}) {
    Splat s{};
    s.center = Vec2f(40.0f, 40.0f);
    s.radius = 20.0f;
    s.alpha = 1.0f;
    s.axis = rotation_axis(float(angle));
    Vec2 weighted(0.0);
    double total = 0.0;
    rasterize_splat(s, shading, PixelRect{0, 0, 80, 80}, [&](int x, int y, float a) {
      weighted += double(a) * (Vec2(x + 0.5, y + 0.5) - Vec2(40.0));
      total += a;
    });
    ASSERT_GT(total, 10.0);
    const Vec2 centroid = weighted / total;
    // The bar sits at u = 0.81 of the square, i.e. 0.31 x 2r = 12.5 px right of centre.
    EXPECT_NEAR(std::remainder(std::atan2(centroid.y, centroid.x) - angle, 2 * M_PI), 0.0, 0.03)
        << angle;
    if (reference_distance < 0.0) reference_distance = glm::length(centroid);
    EXPECT_NEAR(glm::length(centroid), reference_distance, 0.3) << angle;
    EXPECT_NEAR(glm::length(centroid), 12.5, 0.5);
  }
}

TEST(SplatRasterizer, LargeSplatSamplesBrushAtPixelCentres) {
  // A splat at least as wide as its brush uses level 0: each pixel centre's alpha is the
  // brush's bilinear alpha at its place in the (rotated) square, times the splat alpha.
  const std::vector<Brush> brushes = test_brushes();
  SplatShading shading;
  shading.brushes = &brushes;
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  for (int trial = 0; trial < 12; ++trial) {
    Splat s{};
    s.brush = trial % 3;
    s.center = Vec2f(60.0f + u01(rng), 60.0f + u01(rng));
    s.radius = 25.0f + 10.0f * u01(rng);
    s.axis = rotation_axis(float(M_PI) * (2.0f * u01(rng) - 1.0f));
    s.alpha = 0.5f + 0.5f * u01(rng);
    const Brush& brush = brushes[size_t(s.brush)];
    ASSERT_EQ(brush.level_of_detail(2.0f * s.radius), 0.0f);
    ImageFloat alpha(120, 120, 0.0f);
    rasterize_splat(s, shading, PixelRect{0, 0, 120, 120},
                    [&](int x, int y, float a) { alpha.at(x, y) = a; });
    const double margin_u = 1.5 / brush.width(), margin_v = 1.5 / brush.height();
    int compared = 0;
    for (int y = 0; y < 120; ++y)
      for (int x = 0; x < 120; ++x) {
        const double dx = x + 0.5 - s.center.x, dy = y + 0.5 - s.center.y;
        const double c = double(s.axis.x), sn = double(s.axis.y);
        const double u = (c * dx + sn * dy) / (2.0 * s.radius) + 0.5;
        const double v = (-sn * dx + c * dy) / (2.0 * s.radius) + 0.5;
        if (u < margin_u || u > 1.0 - margin_u || v < margin_v || v > 1.0 - margin_v) continue;
        ++compared;
        ASSERT_NEAR(alpha.at(x, y), brush.sample(0, float(u), float(v)) * s.alpha, 2e-4)
            << "trial " << trial << " pixel " << x << "," << y << " (u, v) = " << u << "," << v;
      }
    EXPECT_GT(compared, 1000);
  }
}

TEST(SplatRasterizer, SplatAlphaMassMatchesBrushAtEverySize) {
  // Prefiltering keeps the mean: the summed alpha of a splat's fragments is its area times
  // the brush's mean alpha, from large splats down to a few pixels.
  const std::vector<Brush> brushes = test_brushes();
  SplatShading shading;
  shading.brushes = &brushes;
  std::mt19937 rng(14);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  for (int b = 0; b < 3; ++b) {
    double mean = 0.0;
    const ImageFloat& level0 = brushes[size_t(b)].level(0);
    for (size_t i = 0; i < level0.pixel_count(); ++i) mean += level0.data()[i];
    mean /= double(level0.pixel_count());
    for (float radius = 2.0f; radius < 40.0f; radius *= 1.37f) {
      Splat s{};
      s.brush = b;
      s.center = Vec2f(50.0f + u01(rng), 50.0f + u01(rng));
      s.radius = radius;
      s.axis = rotation_axis(0.3f);
      s.alpha = 1.0f;
      double mass = 0.0;
      rasterize_splat(s, shading, PixelRect{0, 0, 100, 100},
                      [&](int, int, float a) { mass += a; });
      const double expected = 4.0 * double(radius) * double(radius) * mean;
      EXPECT_NEAR(mass, expected, 0.12 * expected) << "brush " << b << " radius " << radius;
    }
  }
}

TEST(SplatRasterizer, FragmentsStayInsideBoundsAndClip) {
  const std::vector<Brush> brushes = test_brushes();
  SplatShading shading;
  shading.brushes = &brushes;
  std::mt19937 rng(6);
  SplatList splats = random_splats(rng, 200, PixelRect{0, 0, 64, 48}, 3);
  Splat huge{};
  huge.center = Vec2f(-150.0f, 30.0f);
  huge.radius = 400.0f;
  huge.alpha = 1.0f;
  huge.axis = rotation_axis(0.3f);
  splats.push_back(huge);
  Splat tiny = huge;
  tiny.center = Vec2f(10.2f, 10.7f);
  tiny.radius = 0.01f;
  splats.push_back(tiny);
  const PixelRect clip{5, 7, 30, 20};
  for (const Splat& s : splats) {
    const SplatBounds b = splat_bounds(s);
    int fragments = 0;
    rasterize_splat(s, shading, clip, [&](int x, int y, float a) {
      ++fragments;
      ASSERT_GE(x, clip.x0);
      ASSERT_LT(x, clip.x1());
      ASSERT_GE(y, clip.y0);
      ASSERT_LT(y, clip.y1());
      ASSERT_GE(x, b.x0);
      ASSERT_LT(x, b.x1);
      ASSERT_GE(y, b.y0);
      ASSERT_LT(y, b.y1);
      ASSERT_GT(a, 0.0f);
      ASSERT_LE(a, 1.0f);
    });
    // Clipping drops pixels, never changes them: the unclipped fragments inside the clip
    // are exactly the clipped ones.
    int inside = 0;
    rasterize_splat(s, shading, PixelRect{-1000, -1000, 3000, 3000}, [&](int x, int y, float) {
      inside += x >= clip.x0 && x < clip.x1() && y >= clip.y0 && y < clip.y1();
    });
    EXPECT_EQ(fragments, inside);
  }
  // Compositing one tile of a border window writes that tile's pixels and nothing else.
  const PixelRect window{3, 4, 50, 37};
  const PixelRect tile{19, 20, 16, 16};
  std::vector<uint32_t> order(splats.size());
  std::iota(order.begin(), order.end(), 0u);
  const Vec4f sentinel(7.0f);
  ImageRGBA color(window.width, window.height, sentinel);
  ImageFloat depth(window.width, window.height, -7.0f);
  composite_tile_front_to_back(splats, order.data(), order.data() + order.size(), shading, tile,
                               window, Vec4f(0.0f), color, depth);
  for (int y = 0; y < window.height; ++y)
    for (int x = 0; x < window.width; ++x) {
      const int fx = x + window.x0, fy = y + window.y0;
      const bool inside = fx >= tile.x0 && fx < tile.x1() && fy >= tile.y0 && fy < tile.y1();
      EXPECT_EQ(color.at(x, y) == sentinel, !inside) << fx << "," << fy;
      EXPECT_EQ(depth.at(x, y) == -7.0f, !inside) << fx << "," << fy;
    }
}

TEST(SplatRasterizer, ClipDoesNotChangeFragmentAlpha) {
  // A pixel's alpha must not depend on where the clip rectangle (the tile) starts: border
  // renders and tile sizes would otherwise change pixels.
  const std::vector<Brush> brushes = test_brushes();
  SplatShading shading;
  shading.brushes = &brushes;
  std::mt19937 rng(15);
  const SplatList splats = random_splats(rng, 40, PixelRect{0, 0, 64, 64}, 3);
  int differing = 0, compared = 0;
  double largest = 0.0;
  for (const Splat& s : splats) {
    ImageFloat whole(64, 64, 0.0f);
    rasterize_splat(s, shading, PixelRect{0, 0, 64, 64}, [&](int x, int y, float a) { whole.at(x, y) = a; });
    for (const int x0 : {5, 17, 31, 40}) {
      rasterize_splat(s, shading, PixelRect{x0, 0, 64 - x0, 64}, [&](int x, int y, float a) {
        ++compared;
        differing += std::memcmp(&a, &whole.at(x, y), sizeof a) != 0;
        largest = std::max(largest, double(std::abs(a - whole.at(x, y))));
      });
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_EQ(differing, 0) << "of " << compared << " fragments; largest difference " << largest;
}

TEST(SplatRasterizer, InvisibleSplatsHaveNoFragments) {
  const std::vector<Brush> brushes = test_brushes();
  SplatShading shading;
  shading.brushes = &brushes;
  Splat s{};
  s.center = Vec2f(10.0f, 10.0f);
  s.radius = 5.0f;
  s.alpha = 0.0f;
  int fragments = 0;
  rasterize_splat(s, shading, PixelRect{0, 0, 20, 20}, [&](int, int, float) { ++fragments; });
  s.alpha = 1.0f;
  s.radius = 0.0f;
  rasterize_splat(s, shading, PixelRect{0, 0, 20, 20}, [&](int, int, float) { ++fragments; });
  EXPECT_EQ(fragments, 0);
}

TEST(SplatRasterizer, BinsHoldEverySplatOfEveryTouchedTileInOrder) {
  std::mt19937 rng(7);
  const PixelRect window{3, 2, 61, 45};
  SplatList splats = random_splats(rng, 300, window, 1);
  Splat far_away = splats[0];
  far_away.center = Vec2f(500.0f, -300.0f);
  splats.push_back(far_away);
  FrameVector<uint32_t> order(splats.size());
  std::iota(order.begin(), order.end(), 0u);
  std::shuffle(order.begin(), order.end(), rng);
  for (const int tile_size : {8, 13, 64}) {
    const TileGrid grid(window, tile_size);
    const TileBins bins = bin_splats_to_tiles(splats, order, grid);
    ASSERT_EQ(bins.first.size(), size_t(grid.tile_count()) + 1);
    for (int t = 0; t < grid.tile_count(); ++t) {
      const PixelRect tile = grid.tile(t);
      std::vector<uint32_t> expected;
      for (const uint32_t i : order) {
        const SplatBounds b = splat_bounds(splats[i]);
        if (std::max(b.x0, tile.x0) < std::min(b.x1, tile.x1()) &&
            std::max(b.y0, tile.y0) < std::min(b.y1, tile.y1()))
          expected.push_back(i);
      }
      const std::vector<uint32_t> actual(bins.begin(t), bins.end(t));
      ASSERT_EQ(actual, expected) << "tile " << t << " of size " << tile_size;
    }
  }
}

}  // namespace
}  // namespace impasto
