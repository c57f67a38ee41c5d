#include "render/frame_renderer.h"

#include "../test_util.h"
#include "composite/a_buffer.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

namespace impasto {
namespace {

std::vector<Brush> two_brushes() {
  ImageFloat streaky(16, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) streaky.at(x, y) = (x * 7 + y * 3) % 5 == 0 ? 0.2f : 0.9f;
  return {Brush::soft_round(32), Brush::from_alpha(streaky)};
}

// A few dozen strokes in front of a 200 x 150 camera, some jittered, some partly outside.
Strokes painting() {
  std::mt19937 rng(21);
  Strokes strokes = test::random_strokes(rng, 60, Vec3(-2.2, -1.6, -1.0), Vec3(2.2, 1.6, 1.0),
                                         0.02f, 0.1f, 2);
  for (int k = 0; k < strokes.stroke_count(); k += 5) strokes.jitter_rotation[size_t(k)] = 0.7f;
  return strokes;
}

Camera painting_camera() { return test::camera_at(Vec3(0.0, 0.0, 5.0), 200, 150); }

RenderSettings settings_with_tile(int tile_size) {
  RenderSettings s;
  s.tile_size = tile_size;
  s.background = Vec4f(0.05f, 0.1f, 0.15f, 0.25f);
  s.depth_offset_per_stroke = 1e-3;
  return s;
}

FrameRenderer render(const Strokes& strokes, const RenderSettings& settings, PixelRect window = {},
                     std::optional<CanvasTexture> canvas = std::nullopt) {
  FrameRenderer renderer(painting_camera(), strokes, two_brushes(), std::move(canvas), settings,
                         window);
  EXPECT_TRUE(renderer.render());
  return renderer;
}

TEST(FrameRenderer, BorderWindowEqualsCropOfFullFrame) {
  const Strokes strokes = painting();
  const FrameRenderer full = render(strokes, settings_with_tile(32));
  // The painting is not empty where we look.
  int painted = 0;
  for (size_t i = 0; i < full.combined().pixel_count(); ++i) painted += full.combined().data()[i].w > 0.5f;
  ASSERT_GT(painted, 2000);
  for (const PixelRect window : {PixelRect{37, 21, 91, 67}, PixelRect{0, 0, 200, 1},
                                 PixelRect{199, 149, 1, 1}, PixelRect{64, 32, 64, 64}}) {
    const FrameRenderer border = render(strokes, settings_with_tile(32), window);
    ASSERT_EQ(border.combined().width(), window.width);
    ASSERT_EQ(border.combined().height(), window.height);
    int colour_mismatches = 0, depth_mismatches = 0;
    double largest = 0.0;
    for (int y = 0; y < window.height; ++y)
      for (int x = 0; x < window.width; ++x) {
        const Vec4f a = border.combined().at(x, y), b = full.combined().at(x + window.x0, y + window.y0);
        colour_mismatches += std::memcmp(&a, &b, sizeof a) != 0;
        for (int c = 0; c < 4; ++c) largest = std::max(largest, double(std::abs(a[c] - b[c])));
        depth_mismatches += border.depth().at(x, y) != full.depth().at(x + window.x0, y + window.y0);
      }
    EXPECT_EQ(colour_mismatches, 0) << "window " << window.x0 << "," << window.y0 << " "
                                    << window.width << "x" << window.height
                                    << ", largest difference " << largest;
    EXPECT_EQ(depth_mismatches, 0) << "window " << window.x0 << "," << window.y0 << " "
                                   << window.width << "x" << window.height;
  }
}

TEST(FrameRenderer, TileSizeDoesNotChangePixels) {
  const Strokes strokes = painting();
  const FrameRenderer a = render(strokes, settings_with_tile(64));
  for (const int tile : {7, 16, 200}) {
    const FrameRenderer b = render(strokes, settings_with_tile(tile));
    double largest = 0.0;
    int differing = 0;
    for (size_t i = 0; i < a.combined().pixel_count(); ++i) {
      const Vec4f p = a.combined().data()[i], q = b.combined().data()[i];
      differing += std::memcmp(&p, &q, sizeof p) != 0;
      for (int c = 0; c < 4; ++c) largest = std::max(largest, double(std::abs(p[c] - q[c])));
    }
    EXPECT_EQ(differing, 0) << "tile " << tile << ", largest difference " << largest;
    EXPECT_TRUE(test::bitwise_equal(a.depth(), b.depth())) << "tile " << tile;
  }
}

TEST(FrameRenderer, RendersDeterministicallyAcrossRunsAndThreads) {
  const Strokes strokes = painting();
  const auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    return render(strokes, settings_with_tile(16));
  };
  const FrameRenderer one = run(1), two = run(2), again = run(2);
  EXPECT_TRUE(test::bitwise_equal(one.combined(), two.combined()));
  EXPECT_TRUE(test::bitwise_equal(one.depth(), two.depth()));
  EXPECT_TRUE(test::bitwise_equal(two.combined(), again.combined()));
  EXPECT_TRUE(test::bitwise_equal(two.depth(), again.depth()));
  EXPECT_EQ(one.splat_count(), two.splat_count());
  EXPECT_EQ(one.stroke_count(), 60);
}

TEST(FrameRenderer, NoStrokesGiveBackgroundAndEmptyDepth) {
  const RenderSettings settings = settings_with_tile(32);
  Strokes no_points;
  no_points.stroke_start = {0};  // zero strokes, explicitly
  for (const Strokes& strokes : {Strokes(), no_points}) {
    const FrameRenderer r = render(strokes, settings);
    EXPECT_EQ(r.splat_count(), 0u);
    for (size_t i = 0; i < r.combined().pixel_count(); ++i) {
      ASSERT_EQ(r.combined().data()[i], settings.background);
      ASSERT_EQ(r.depth().data()[i], kEmptyDepth);
      ASSERT_EQ(r.depth().data()[i], 1e10f);
    }
  }
}

TEST(FrameRenderer, DepthPassIsSplatDepthUnderAnOpaqueStroke) {
  // A stroke parallel to the image plane at depth 4: every painted pixel reads 4.
  Strokes strokes;
  test::add_stroke(strokes, {Vec3f(-1.0f, -0.2f, 1.0f), Vec3f(1.0f, 0.3f, 1.0f)}, {0.1f});
  const FrameRenderer r = render(strokes, settings_with_tile(32));
  int painted = 0;
  for (int y = 0; y < 150; ++y)
    for (int x = 0; x < 200; ++x) {
      // Alpha over a background of alpha 0.25: painted alpha a gives 0.25 + 0.75 a.
      const float painted_alpha = (r.combined().at(x, y).w - 0.25f) / 0.75f;
      if (painted_alpha >= 1.5f / 255.0f) {
        ++painted;
        EXPECT_EQ(r.depth().at(x, y), 4.0f) << x << "," << y;
      } else if (painted_alpha < 0.5f / 255.0f) {
        EXPECT_EQ(r.depth().at(x, y), kEmptyDepth) << x << "," << y;
      }
    }
  EXPECT_GT(painted, 500);
  // Tilted in depth: each painted pixel reads the depth of one of the splats covering it,
  // and depths grow towards the far end.
  Strokes tilted;
  test::add_stroke(tilted, {Vec3f(-1.0f, 0.0f, 2.0f), Vec3f(1.0f, 0.0f, -2.0f)}, {0.08f});
  const FrameRenderer t = render(tilted, settings_with_tile(32));
  std::set<float> splat_depths;
  for (const Splat& s : t.stamped().splats) splat_depths.insert(s.depth);
  float left = 0.0f, right = 0.0f;
  for (int y = 0; y < 150; ++y)
    for (int x = 0; x < 200; ++x) {
      const float d = t.depth().at(x, y);
      if (d == kEmptyDepth) continue;
      EXPECT_TRUE(splat_depths.count(d)) << x << "," << y << " depth " << d;
      if (x < 60) left = std::max(left, d);
      if (x > 140) right = std::max(right, d);
    }
  EXPECT_GT(right, left);
}

TEST(FrameRenderer, InvalidInputThrowsClearly) {
  const Camera camera = painting_camera();
  const auto message_of = [](auto&& make) -> std::string {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(no std::invalid_argument)";
  };
  const RenderSettings settings = settings_with_tile(32);
  for (const PixelRect window : {PixelRect{-1, 0, 10, 10}, PixelRect{0, 0, 201, 150},
                                 PixelRect{190, 140, 11, 5}, PixelRect{0, 149, 5, 2}}) {
    const std::string m = message_of(
        [&] { FrameRenderer(camera, painting(), two_brushes(), std::nullopt, settings, window); });
    EXPECT_NE(m.find("window"), std::string::npos) << m;
  }
  const std::string no_brush =
      message_of([&] { FrameRenderer(camera, painting(), {}, std::nullopt, settings); });
  EXPECT_NE(no_brush.find("brush"), std::string::npos) << no_brush;
  RenderSettings negative = settings;
  negative.depth_offset_per_stroke = -1.0;
  const std::string offset =
      message_of([&] { FrameRenderer(camera, painting(), two_brushes(), std::nullopt, negative); });
  EXPECT_NE(offset.find("offset"), std::string::npos) << offset;
  RenderSettings no_tiles = settings;
  no_tiles.tile_size = 0;
  const std::string tile =
      message_of([&] { FrameRenderer(camera, painting(), two_brushes(), std::nullopt, no_tiles); });
  EXPECT_NE(tile.find("tile"), std::string::npos) << tile;
  // Bad strokes are found at prepare(), naming the stroke and point.
  Strokes bad = painting();
  bad.position[size_t(bad.stroke_start[3] + 1)].x = std::nanf("");
  FrameRenderer renderer(camera, bad, two_brushes(), std::nullopt, settings);
  const std::string stroke = message_of([&] { renderer.prepare(); });
  EXPECT_NE(stroke.find("stroke 3"), std::string::npos) << stroke;
  EXPECT_NE(stroke.find("point 1"), std::string::npos) << stroke;
  Strokes bad_brush = painting();
  bad_brush.brush[5] = 2;
  FrameRenderer brush_renderer(camera, bad_brush, two_brushes(), std::nullopt, settings);
  const std::string brush = message_of([&] { brush_renderer.render(); });
  EXPECT_NE(brush.find("stroke 5"), std::string::npos) << brush;
  EXPECT_THROW(parse_composite_method("MIXED"), std::invalid_argument);
  EXPECT_EQ(parse_composite_method("DEPTH_OFFSET"), CompositeMethod::DepthOffset);
  EXPECT_EQ(parse_composite_method("MIXED_ORDER"), CompositeMethod::MixedOrder);
  EXPECT_EQ(parse_composite_method("DEPTH_ONLY"), CompositeMethod::DepthOnly);
  for (const double window : {0.0, -1.0, std::nan("")}) {
    RenderSettings bad_window = settings;
    bad_window.paint_order_window = window;
    const std::string m = message_of(
        [&] { FrameRenderer(camera, painting(), two_brushes(), std::nullopt, bad_window); });
    EXPECT_NE(m.find("paint order window"), std::string::npos) << m;
  }
  for (const double smoothing : {0.0, 1.5}) {
    RenderSettings bad_smoothing = settings;
    bad_smoothing.smoothing = smoothing;
    const std::string m = message_of(
        [&] { FrameRenderer(camera, painting(), two_brushes(), std::nullopt, bad_smoothing); });
    EXPECT_NE(m.find("smoothing"), std::string::npos) << m;
  }
}

TEST(FrameRenderer, RenderTilesNeedsPrepareAndValidRange) {
  FrameRenderer r(painting_camera(), painting(), two_brushes(), std::nullopt, settings_with_tile(32));
  EXPECT_THROW(r.render_tiles(0, 1), std::logic_error);
  r.prepare();
  EXPECT_EQ(r.tile_count(), 7 * 5);
  EXPECT_THROW(r.render_tiles(-1, 2), std::out_of_range);
  EXPECT_THROW(r.render_tiles(30, 6), std::out_of_range);
  // Tiles rendered in any batches give the same frame as render().
  r.render_tiles(20, 15);
  r.render_tiles(0, 20);
  const FrameRenderer whole = render(painting(), settings_with_tile(32));
  EXPECT_TRUE(test::bitwise_equal(r.combined(), whole.combined()));
  EXPECT_TRUE(test::bitwise_equal(r.depth(), whole.depth()));
}

TEST(FrameRenderer, ProgressReportsAndCancelStopsEarly) {
  // A stroke across the whole frame, so every tile has paint.
  Strokes strokes;
  test::StrokeStyleParams wide;
  test::add_stroke(strokes, {Vec3f(-3.0f, -1.0f, 0.0f), Vec3f(3.0f, 1.0f, 0.0f)}, {1.5f}, wide);
  const RenderSettings settings = settings_with_tile(8);
  FrameRenderer all(painting_camera(), strokes, two_brushes(), std::nullopt, settings);
  std::vector<std::pair<int, int>> reports;
  EXPECT_TRUE(all.render([&](int done, int total) {
    reports.emplace_back(done, total);
    return true;
  }));
  ASSERT_FALSE(reports.empty());
  for (size_t i = 0; i < reports.size(); ++i) {
    EXPECT_EQ(reports[i].second, all.tile_count());
    if (i > 0) {
      EXPECT_GT(reports[i].first, reports[i - 1].first);
    }
  }
  EXPECT_EQ(reports.back().first, all.tile_count());

  FrameRenderer cancelled(painting_camera(), strokes, two_brushes(), std::nullopt, settings);
  int calls = 0, done_at_cancel = 0;
  EXPECT_FALSE(cancelled.render([&](int done, int) {
    ++calls;
    done_at_cancel = done;
    return false;
  }));
  EXPECT_EQ(calls, 1);
  // The first report comes before any tile starts: cancelling there leaves every tile
  // unrendered (background, where the full render has paint).
  ASSERT_EQ(done_at_cancel, 0);
  int untouched = 0;
  for (int t = done_at_cancel; t < cancelled.tile_count(); ++t) {
    const PixelRect tile = TileGrid(cancelled.window(), 8).tile(t);
    const Vec4f full = all.combined().at(tile.x0, tile.y0);
    const Vec4f left = cancelled.combined().at(tile.x0, tile.y0);
    if (full != settings.background) {
      EXPECT_EQ(left, settings.background) << "tile " << t;
      ++untouched;
    }
  }
  EXPECT_GT(untouched, 0);
}

TEST(FrameRenderer, ProgressExceptionCancelsAndPropagates) {
  FrameRenderer renderer(painting_camera(), painting(), two_brushes(), std::nullopt,
                         settings_with_tile(8));
  EXPECT_THROW(renderer.render([](int, int) -> bool { throw std::runtime_error("stop"); }),
               std::runtime_error);
}

TEST(FrameRenderer, ConstantCanvasTextureScalesAlpha) {
  const Strokes strokes = painting();
  RenderSettings settings = settings_with_tile(32);
  settings.background = Vec4f(0.0f);
  const FrameRenderer plain = render(strokes, settings);
  const FrameRenderer unit = render(strokes, settings, {}, CanvasTexture::from_alpha(ImageFloat(4, 4, 1.0f), 10.0));
  EXPECT_TRUE(test::bitwise_equal(plain.combined(), unit.combined()));
  // A canvas of alpha 0.5 is the same as half the flow on every splat.
  Strokes half_flow = strokes;
  for (float& f : half_flow.flow) f *= 0.5f;
  const FrameRenderer half = render(half_flow, settings);
  const FrameRenderer canvas = render(strokes, settings, {}, CanvasTexture::from_alpha(ImageFloat(4, 4, 0.5f), 10.0));
  double worst = 0.0;
  for (size_t i = 0; i < half.combined().pixel_count(); ++i)
    for (int c = 0; c < 4; ++c)
      worst = std::max(worst, double(std::abs(half.combined().data()[i][c] - canvas.combined().data()[i][c])));
  EXPECT_LT(worst, 1e-5);
}

// Strokes on two planes half a unit apart (depths 4.5 and 5 from the camera), painted in
// alternation so that later strokes of the far plane follow earlier ones of the near plane;
// every point jittered in depth by up to 0.005, so splat depths differ.
Strokes two_surface_painting() {
  std::mt19937 rng(31);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Strokes strokes;
  for (int k = 0; k < 80; ++k) {
    const float plane = k % 2 ? 0.5f : 0.0f;
    std::vector<Vec3f> points;
    Vec3f p(-2.0f + 4.0f * u(rng), -1.5f + 3.0f * u(rng), plane);
    for (int i = 0; i < 4; ++i) {
      points.push_back(Vec3f(p.x, p.y, plane + 0.005f * u(rng)));
      p += Vec3f(0.3f * (u(rng) - 0.5f), 0.3f * (u(rng) - 0.5f), 0.0f);
    }
    test::StrokeStyleParams style;
    style.color = Vec3f(u(rng), u(rng), u(rng));
    style.flow = 0.4f + 0.6f * u(rng);
    style.stroke_number = k;
    style.seed = uint32_t(k + 1);
    test::add_stroke(strokes, points, {0.12f}, style);
  }
  return strokes;
}

double largest_difference(const ImageRGBA& a, const ImageRGBA& b) {
  double largest = 0.0;
  for (size_t i = 0; i < a.pixel_count(); ++i)
    for (int c = 0; c < 4; ++c)
      largest = std::max(largest, double(std::abs(a.data()[i][c] - b.data()[i][c])));
  return largest;
}

RenderSettings method_settings(CompositeMethod method, double paint_order_window) {
  RenderSettings s = settings_with_tile(32);
  s.method = method;
  s.paint_order_window = paint_order_window;
  return s;
}

TEST(FrameRenderer, MixedOrderSpansDepthOrderToPaintOrder) {
  const Strokes strokes = two_surface_painting();
  // Each compositor stops at a transmittance of kOpaqueTransmittance: both are that close.
  const double tolerance = 2.0 * double(kOpaqueTransmittance) + 1e-5;
  // d below the float spacing of the depths: depth order, equal depths in paint order, which
  // is the depth offset method with an offset too small to reorder distinct depths.
  RenderSettings depth_order = method_settings(CompositeMethod::DepthOffset, 0.05);
  depth_order.depth_offset_per_stroke = 1e-12;
  const FrameRenderer by_depth = render(strokes, depth_order);
  const FrameRenderer tiny = render(strokes, method_settings(CompositeMethod::MixedOrder, 1e-7));
  EXPECT_LT(largest_difference(tiny.combined(), by_depth.combined()), tolerance);
  // d beyond the depth range: paint order, the depth offset method with an offset per stroke
  // larger than the depth range.
  RenderSettings paint_order = method_settings(CompositeMethod::DepthOffset, 0.05);
  paint_order.depth_offset_per_stroke = 1.0;
  const FrameRenderer by_paint = render(strokes, paint_order);
  const FrameRenderer huge = render(strokes, method_settings(CompositeMethod::MixedOrder, 1e3));
  EXPECT_LT(largest_difference(huge.combined(), by_paint.combined()), tolerance);
  // The two orders do differ on this scene, and a window between the planes' separation and
  // their thickness keeps the near plane in front: close to depth order of the planes.
  EXPECT_GT(largest_difference(by_depth.combined(), by_paint.combined()), 0.3);
  // The Depth pass is the depth order's wherever the alpha crosses 1/255 at the same fragment.
  int same_depth = 0;
  for (size_t i = 0; i < tiny.depth().pixel_count(); ++i)
    same_depth += tiny.depth().data()[i] == by_depth.depth().data()[i];
  EXPECT_GT(same_depth, int(tiny.depth().pixel_count() * 99 / 100));
}

TEST(FrameRenderer, DepthOnlyHasTheAlphaOfMixedOrder) {
  // The final composite's alpha depends on the fragments' alphas alone.
  const Strokes strokes = two_surface_painting();
  const FrameRenderer mixed = render(strokes, method_settings(CompositeMethod::MixedOrder, 0.05));
  const FrameRenderer depth_only = render(strokes, method_settings(CompositeMethod::DepthOnly, 0.05));
  double largest_alpha = 0.0;
  for (size_t i = 0; i < mixed.combined().pixel_count(); ++i) {
    const Vec4f p = depth_only.combined().data()[i];
    for (int c = 0; c < 4; ++c) EXPECT_TRUE(std::isfinite(p[c]));
    largest_alpha = std::max(largest_alpha, double(std::abs(p.w - mixed.combined().data()[i].w)));
  }
  EXPECT_LT(largest_alpha, 1e-6);
  EXPECT_GT(largest_difference(mixed.combined(), depth_only.combined()), 0.01);
}

TEST(FrameRenderer, MixedOrderPixelsIgnoreTilesThreadsAndMemoryBudget) {
  const Strokes strokes = painting();
  RenderSettings settings = method_settings(CompositeMethod::MixedOrder, 0.2);
  const FrameRenderer reference = render(strokes, settings);
  const auto same = [&](const FrameRenderer& other) {
    EXPECT_TRUE(test::bitwise_equal(reference.combined(), other.combined()));
    EXPECT_TRUE(test::bitwise_equal(reference.depth(), other.depth()));
  };
  for (const int tile : {7, 64}) {
    RenderSettings tiled = settings;
    tiled.tile_size = tile;
    same(render(strokes, tiled));
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    same(render(strokes, settings));
  }
  // A budget too small for any tile: tiles split down to single pixels, and the pixels still
  // over it composite in depth slices, the same picture to rounding. (Two threads, each with
  // a share of the budget.)
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    RenderSettings tight = settings;
    tight.fragment_memory_budget = 2 * 100 * TileABuffer::kBytesPerFragment;
    const FrameRenderer sliced = render(strokes, tight);
    EXPECT_LT(largest_difference(reference.combined(), sliced.combined()), 1e-5);
    // Too small for the fragments within one paint-order window: a clear error.
    tight.fragment_memory_budget = 2 * 8 * TileABuffer::kBytesPerFragment;
    EXPECT_THROW(render(strokes, tight), std::length_error);
  }
  // The border window crops the full frame.
  const PixelRect window{37, 21, 91, 67};
  const FrameRenderer border = render(strokes, settings, window);
  for (int y = 0; y < window.height; ++y)
    for (int x = 0; x < window.width; ++x)
      ASSERT_EQ(border.combined().at(x, y),
                reference.combined().at(window.x0 + x, window.y0 + y));
}

}  // namespace
}  // namespace impasto
