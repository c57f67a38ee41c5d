#include "render/frame_merge.h"

#include "../test_util.h"
#include "../motion/motion_test_meshes.h"
#include "motion/adaptive_sampling.h"

#include <gtest/gtest.h>

#include <random>

namespace impasto {
namespace {

std::vector<CoverageFragment> random_motion_fragments(std::mt19937& rng, int count) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<CoverageFragment> fragments;
  for (int k = 0; k < count; ++k)
    fragments.push_back({Vec3f(u(rng), u(rng), u(rng)), 0.4f * u(rng), 1.0 + 4.0 * u(rng)});
  return fragments;
}

std::vector<DeepSample> random_stroke_samples(std::mt19937& rng, int count) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<DeepSample> samples;
  float depth = 1.0f;
  for (int k = 0; k < count; ++k) {
    const float alpha = 0.6f * u(rng);
    depth += 0.5f * u(rng);
    samples.push_back({alpha * Vec3f(u(rng), u(rng), u(rng)), alpha, depth});
  }
  return samples;
}

TEST(FrameMerge, WithoutStrokesItIsTheClampedAdditiveComposite) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<CoverageFragment> a = random_motion_fragments(rng, 1 + trial % 9), b = a;
    const CoveragePixel merged = merge_pixel_fragments(nullptr, 0, a, 1e10);
    const CoveragePixel reference = composite_coverage(b, 1e10);
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(merged.rgba[c], reference.rgba[c], 1e-6);
    EXPECT_EQ(merged.depth, reference.depth);
    EXPECT_LE(merged.rgba.a, 1.0f);
  }
}

TEST(FrameMerge, WithoutMotionItIsTheOverFlatteningOfTheStrokeSamples) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 50; ++trial) {
    const std::vector<DeepSample> samples = random_stroke_samples(rng, 1 + trial % 7);
    std::vector<CoverageFragment> none;
    const CoveragePixel merged = merge_pixel_fragments(samples.data(), samples.size(), none, 1e10);
    // Back to front with over: c = c_i + (1 - a_i) c.
    Vec4 reference(0.0);
    for (size_t k = samples.size(); k-- > 0;)
      reference = Vec4(Vec3(samples[k].color), samples[k].alpha) + (1.0 - double(samples[k].alpha)) * reference;
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(merged.rgba[c], reference[c], 1e-5);
    EXPECT_FLOAT_EQ(float(merged.depth), samples[0].depth);
  }
}

TEST(FrameMerge, NearerFragmentsHideFartherOnes) {
  const DeepSample red{Vec3f(1.0f, 0.0f, 0.0f), 1.0f, 5.0f};
  // A fully covering motion fragment behind the opaque stroke is hidden...
  std::vector<CoverageFragment> behind{{Vec3f(0.0f, 0.0f, 1.0f), 1.0f, 6.0}};
  CoveragePixel p = merge_pixel_fragments(&red, 1, behind, 1e10);
  EXPECT_EQ(p.rgba, Vec4f(1.0f, 0.0f, 0.0f, 1.0f));
  EXPECT_EQ(p.depth, 5.0);
  // ...in front it hides the stroke.
  std::vector<CoverageFragment> front{{Vec3f(0.0f, 0.0f, 1.0f), 1.0f, 4.0}};
  p = merge_pixel_fragments(&red, 1, front, 1e10);
  EXPECT_EQ(p.rgba, Vec4f(0.0f, 0.0f, 1.0f, 1.0f));
  EXPECT_EQ(p.depth, 4.0);
  // Partial coverage in front lets the stroke through: 0.3 blue + 0.7 red.
  std::vector<CoverageFragment> partial{{Vec3f(0.0f, 0.0f, 1.0f), 0.3f, 4.0}};
  p = merge_pixel_fragments(&red, 1, partial, 1e10);
  EXPECT_NEAR(p.rgba.r, 0.7f, 1e-6);
  EXPECT_NEAR(p.rgba.b, 0.3f, 1e-6);
  EXPECT_NEAR(p.rgba.a, 1.0f, 1e-6);
  // A half-transparent stroke in front of coverage 0.8: the coverage fills what is left.
  const DeepSample half{Vec3f(0.5f, 0.0f, 0.0f), 0.5f, 3.0f};
  std::vector<CoverageFragment> wide{{Vec3f(0.0f, 1.0f, 0.0f), 0.8f, 4.0}};
  p = merge_pixel_fragments(&half, 1, wide, 1e10);
  EXPECT_NEAR(p.rgba.r, 0.5f, 1e-6);
  EXPECT_NEAR(p.rgba.g, 0.5f, 1e-6);
  EXPECT_NEAR(p.rgba.a, 1.0f, 1e-6);
}

TEST(FrameMerge, AlphaNeverExceedsOneAndEmptyPixelsKeepTheEmptyDepth) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<DeepSample> samples = random_stroke_samples(rng, trial % 5);
    std::vector<CoverageFragment> fragments = random_motion_fragments(rng, trial % 11);
    const CoveragePixel p = merge_pixel_fragments(samples.data(), samples.size(), fragments, 1e10);
    EXPECT_LE(p.rgba.a, 1.0f + 1e-6f);
    EXPECT_GE(p.rgba.a, 0.0f);
    if (samples.empty() && fragments.empty()) {
      EXPECT_EQ(p.depth, 1e10);
    }
  }
}

TEST(FrameMerge, FlatDeepImageHoldsOneSamplePerPaintedPixel) {
  ImageRGBA color(3, 2);
  ImageFloat depth(3, 2, 1e10f);
  color.at(1, 0) = Vec4f(0.2f, 0.1f, 0.0f, 0.5f);
  depth.at(1, 0) = 2.5f;
  const DeepImage deep = flat_deep_image(color, depth);
  EXPECT_EQ(deep.total_samples(), 1u);
  ASSERT_EQ(deep.sample_count(1, 0), 1u);
  EXPECT_EQ(deep.samples(1, 0)->alpha, 0.5f);
  EXPECT_EQ(deep.samples(1, 0)->depth, 2.5f);
  EXPECT_THROW(flat_deep_image(color, ImageFloat(2, 2)), std::invalid_argument);
}

// A unit square sliding along x past a camera at z = 5, and a half-frame "painting" in front
// of it on the left: the merged frame shows the painting there and the square elsewhere.
TEST(FrameMerge, MergedFrameShowsThePaintingInFrontAndTheMotionBehind) {
  const Camera camera = test::camera_at(Vec3(0.0, 0.0, 5.0), 40, 30);
  std::vector<double> times{0.0, 1.0};
  std::vector<std::vector<Vec3>> positions(2);
  for (int i = 0; i < 2; ++i)
    for (const Vec3& corner : {Vec3(-0.5, -0.5, 0), Vec3(0.5, -0.5, 0), Vec3(0.5, 0.5, 0), Vec3(-0.5, 0.5, 0)})
      positions[size_t(i)].push_back(corner + Vec3(-0.5 + i, 0.0, 0.0));
  auto tao = std::make_shared<TimeAggregateObject>(times, positions,
                                                   std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}});
  MotionEffect instant;
  instant.time = 0.5;
  SurfaceShader shader;
  shader.base_color = Vec3(0.0, 0.0, 1.0);
  shader.ambient = Vec3(1.0);
  MotionRenderer motion(camera, {MotionObject{tao, shader, {instant}}}, MotionRenderSettings{});
  ImageRGBA painting(40, 30);
  ImageFloat painting_depth(40, 30, 1e10f);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 20; ++x) {
      painting.at(x, y) = Vec4f(1.0f, 0.0f, 0.0f, 1.0f);
      painting_depth.at(x, y) = y < 15 ? 4.0f : 6.0f;  // bottom half in front, top half behind
    }
  FrameMergeSettings settings;
  settings.rays_per_pixel = 4;
  settings.tile_size = 8;
  MergedFrameRenderer merged(motion, flat_deep_image(painting, painting_depth), settings);
  EXPECT_TRUE(merged.render());
  const ImageRGBA& image = merged.combined();
  EXPECT_EQ(image.at(18, 10), Vec4f(1.0f, 0.0f, 0.0f, 1.0f));  // painting in front
  EXPECT_EQ(image.at(18, 19), Vec4f(0.0f, 0.0f, 1.0f, 1.0f));  // square in front of it
  EXPECT_EQ(image.at(22, 11), Vec4f(0.0f, 0.0f, 1.0f, 1.0f));  // square alone
  EXPECT_EQ(image.at(1, 1), Vec4f(1.0f, 0.0f, 0.0f, 1.0f));    // painting alone
  EXPECT_EQ(image.at(38, 1).a, 0.0f);                           // nothing
  EXPECT_FLOAT_EQ(merged.depth().at(18, 10), 4.0f);
  EXPECT_NEAR(merged.depth().at(18, 19), 5.0f, 1e-5);
  EXPECT_THROW(MergedFrameRenderer(motion, DeepImage(3, 3, {}), settings), std::invalid_argument);
  settings.rays_per_pixel = 2;
  EXPECT_THROW(MergedFrameRenderer(motion, DeepImage(), settings), std::invalid_argument);
}

// The merged frame traces blocks of 4 x 4 pixels as ray packets; each pixel must be what its
// sub-pixel rays give one at a time (MotionRenderer::coverage_fragments of one pixel), plus the
// added fragments, merged with its stroke samples: bit for bit, also in the partial blocks of
// odd-sized tiles and of a window that starts at odd coordinates.
TEST(FrameMerge, PacketsOfNeighbouringRaysGiveThePixelsOfEachRayAlone) {
  const Camera camera = test::camera_at(Vec3(0.0, 0.0, 6.0), 37, 29);
  const test::MeshData mesh = test::uv_sphere(6, 8, 0.8);
  auto tao = test::sample_motion(mesh, uniform_sample_times(0.0, 1.0, 9),
                                 [](const Vec3& p, double t) {
                                   return test::rotate_z(p, 2.0 * t) + Vec3(-1.2 + 2.4 * t, 0.1, 0);
                                 });
  MotionEffect instant;
  instant.time = 0.8;
  MotionEffect blur;
  blur.kind = MotionEffectKind::MotionBlur;
  blur.time_begin = 0.1;
  blur.time_end = 0.6;
  blur.weights = {1.0, 2.0};
  SurfaceShader shader;
  shader.base_color = Vec3(0.3, 0.6, 0.9);
  shader.ambient = Vec3(0.4);
  const PixelRect window{3, 1, 31, 25};
  MotionRenderer motion(camera, {MotionObject{tao, shader, {instant, blur}}}, MotionRenderSettings{},
                        window);
  motion.prepare();
  std::mt19937 rng(5);
  DeepTileSamples tile;  // 0 to 2 stroke samples per pixel
  for (uint32_t p = 0; p < uint32_t(window.width * window.height); ++p)
    for (const DeepSample& sample : random_stroke_samples(rng, int(rng() % 3))) {
      tile.pixel.push_back(p);
      tile.samples.push_back(sample);
    }
  const DeepImage strokes(window.width, window.height, {tile});
  for (int rays : {1, 4}) {
    FrameMergeSettings settings;
    settings.rays_per_pixel = rays;
    settings.tile_size = 5;
    settings.background = Vec4f(0.1f, 0.1f, 0.1f, 1.0f);
    MergedFrameRenderer merged(motion, strokes, settings);
    const CoverageFragment added{Vec3f(0.2f, 0.1f, 0.0f), 0.3f, 4.5};
    merged.add_coverage_fragment(10, 12, added);
    EXPECT_TRUE(merged.render());
    const int n = rays == 4 ? 2 : 1;
    int covered = 0;
    for (int y = window.y0; y < window.y1(); ++y)
      for (int x = window.x0; x < window.x1(); ++x) {
        const int wx = x - window.x0, wy = y - window.y0;
        Vec4 sum(0.0);
        double depth = 1e10;
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i) {
            std::vector<CoverageFragment> fragments =
                motion.coverage_fragments(Vec2(x + (i + 0.5) / n, y + (j + 0.5) / n));
            covered += !fragments.empty();
            if (x == 10 && y == 12) fragments.push_back(added);
            const CoveragePixel p = merge_pixel_fragments(
                strokes.samples(wx, wy), strokes.sample_count(wx, wy), fragments, 1e10);
            sum += Vec4(p.rgba);
            depth = std::min(depth, p.depth);
          }
        const Vec4f rgba(sum / double(n * n));
        ASSERT_EQ(merged.combined().at(wx, wy), rgba + (1.0f - rgba.a) * settings.background)
            << x << ", " << y << ", " << rays << " rays";
        ASSERT_EQ(merged.depth().at(wx, wy), float(depth)) << x << ", " << y;
      }
    EXPECT_GT(covered, 50);
  }
}

}  // namespace
}  // namespace impasto
