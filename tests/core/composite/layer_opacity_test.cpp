#include "composite/layer_opacity.h"
#include "render/frame_renderer.h"

#include "../test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace impasto {
namespace {

TEST(LayerOpacity, PassesAreTheDistinctOpacitiesInOrder) {
  const OpacityPasses passes = layer_opacity_passes({1.0f, 0.5f, 0.5f, 0.25f, 0.0f, 1.0f});
  ASSERT_EQ(passes.pass_count(), 3);
  EXPECT_FLOAT_EQ(passes.weights[0], 0.25f);  // α_1 - α_0
  EXPECT_FLOAT_EQ(passes.weights[1], 0.25f);  // α_2 - α_1
  EXPECT_FLOAT_EQ(passes.weights[2], 0.5f);   // α_3 - α_2
  EXPECT_EQ(passes.stroke_pass_count, (std::vector<uint16_t>{3, 2, 2, 1, 0, 3}));
  EXPECT_FALSE(passes.visible(4));
  EXPECT_FALSE(passes.single_opaque_pass());
  EXPECT_TRUE(layer_opacity_passes({1.0f, 1.0f, 0.0f}).single_opaque_pass());
  EXPECT_EQ(layer_opacity_passes({0.0f}).pass_count(), 0);
  EXPECT_THROW(layer_opacity_passes({0.5f, 1.5f}), std::invalid_argument);
  EXPECT_THROW(layer_opacity_passes({std::nanf("")}), std::invalid_argument);
}

// Two layers of overlapping strokes in front of a 120 x 90 camera: layer A (strokes 0..19)
// nearer the camera than layer B (strokes 20..39) by less than the paint-order window.
struct TwoLayers {
  Strokes a, b;
};
TwoLayers two_layers() {
  std::mt19937 rng(5);
  TwoLayers layers;
  layers.a = test::random_strokes(rng, 20, Vec3(-1.5, -1.0, 0.0), Vec3(1.5, 1.0, 0.02), 0.08f, 0.2f);
  layers.b = test::random_strokes(rng, 20, Vec3(-1.5, -1.0, -0.02), Vec3(1.5, 1.0, 0.0), 0.08f, 0.2f);
  for (int k = 0; k < 20; ++k) {
    layers.a.stroke_number[size_t(k)] = 2 * k;
    layers.b.stroke_number[size_t(k)] = 2 * k + 1;
    layers.a.flow[size_t(k)] = layers.b.flow[size_t(k)] = 0.9f;
  }
  return layers;
}

Strokes with_opacity(Strokes strokes, float opacity) {
  strokes.opacity.assign(size_t(strokes.stroke_count()), opacity);
  return strokes;
}
Strokes joined(Strokes first, const Strokes& second) {
  first.append(second);
  return first;
}

ImageRGBA render(const Strokes& strokes, CompositeMethod method, Vec4f background = Vec4f(0.0f)) {
  RenderSettings settings;
  settings.method = method;
  settings.background = background;
  settings.depth_offset_per_stroke = 1e-3;
  FrameRenderer renderer(test::camera_at(Vec3(0.0, 0.0, 4.0), 120, 90), strokes,
                         {Brush::soft_round(32)}, std::nullopt, settings);
  EXPECT_TRUE(renderer.render());
  return renderer.combined();
}

double max_difference(const ImageRGBA& x, const ImageRGBA& y) {
  double m = 0.0;
  for (size_t i = 0; i < x.pixel_count(); ++i)
    for (int c = 0; c < 4; ++c) m = std::max(m, double(std::abs(x.data()[i][c] - y.data()[i][c])));
  return m;
}

// The covered fraction of the frame, to make sure the layers overlap where it matters.
double mean_alpha(const ImageRGBA& image) {
  double sum = 0.0;
  for (size_t i = 0; i < image.pixel_count(); ++i) sum += image.data()[i].w;
  return sum / double(image.pixel_count());
}

constexpr CompositeMethod kMethods[] = {CompositeMethod::DepthOffset, CompositeMethod::MixedOrder,
                                        CompositeMethod::DepthOnly};

TEST(LayerOpacity, OneTranslucentLayerIsItsOpaqueCompositeScaled) {
  // Opacity applies after compositing: overlapping strokes of the layer do not show through
  // each other, unlike a lower flow would make them.
  const TwoLayers layers = two_layers();
  for (const CompositeMethod method : kMethods) {
    const ImageRGBA opaque = render(with_opacity(layers.a, 1.0f), method);
    ASSERT_GT(mean_alpha(opaque), 0.2);
    const ImageRGBA translucent = render(with_opacity(layers.a, 0.4f), method);
    ImageRGBA expected = opaque;
    for (size_t i = 0; i < expected.pixel_count(); ++i) expected.data()[i] *= 0.4f;
    EXPECT_LT(max_difference(translucent, expected), 1e-6);
    // The same 0.4 as flow lets the strokes show through each other: a different picture.
    Strokes thinner = with_opacity(layers.a, 1.0f);
    for (float& flow : thinner.flow) flow *= 0.4f;
    EXPECT_GT(max_difference(render(thinner, method), translucent), 0.05);
  }
}

TEST(LayerOpacity, TwoLayersFollowEquation4_2) {
  // α_A = 1, α_B = 0.3: I = 0.3 I({A, B}) + 0.7 I({A}), over the background.
  const TwoLayers layers = two_layers();
  const Vec4f background(0.1f, 0.2f, 0.3f, 1.0f);
  for (const CompositeMethod method : kMethods) {
    const ImageRGBA both = render(joined(with_opacity(layers.a, 1.0f), with_opacity(layers.b, 1.0f)), method);
    const ImageRGBA a_only = render(with_opacity(layers.a, 1.0f), method);
    ASSERT_GT(max_difference(both, a_only), 0.3);
    const ImageRGBA result =
        render(joined(with_opacity(layers.a, 1.0f), with_opacity(layers.b, 0.3f)), method, background);
    ImageRGBA expected = both;
    for (size_t i = 0; i < expected.pixel_count(); ++i) {
      Vec4f& e = expected.data()[i];
      e = 0.3f * e + 0.7f * a_only.data()[i];
      e += (1.0f - e.w) * background;
    }
    EXPECT_LT(max_difference(result, expected), 1e-5);
  }
}

TEST(LayerOpacity, ContinuousAsTwoOpacitiesCrossEachOther) {
  // The order of the passes swaps when α_B passes α_A; the image must not jump.
  const TwoLayers layers = two_layers();
  for (const CompositeMethod method : kMethods) {
    const ImageRGBA below = render(joined(with_opacity(layers.a, 0.6f), with_opacity(layers.b, 0.5999f)), method);
    const ImageRGBA equal = render(joined(with_opacity(layers.a, 0.6f), with_opacity(layers.b, 0.6f)), method);
    const ImageRGBA above = render(joined(with_opacity(layers.a, 0.6f), with_opacity(layers.b, 0.6001f)), method);
    EXPECT_LT(max_difference(below, equal), 2e-4);
    EXPECT_LT(max_difference(above, equal), 2e-4);
  }
}

TEST(LayerOpacity, ZeroOpacityHidesALayer) {
  const TwoLayers layers = two_layers();
  for (const CompositeMethod method : kMethods) {
    const ImageRGBA hidden = render(joined(with_opacity(layers.a, 1.0f), with_opacity(layers.b, 0.0f)), method);
    EXPECT_EQ(max_difference(hidden, render(with_opacity(layers.a, 1.0f), method)), 0.0);
    const ImageRGBA none = render(with_opacity(layers.a, 0.0f), method, Vec4f(0.5f));
    EXPECT_EQ(max_difference(none, ImageRGBA(120, 90, Vec4f(0.5f))), 0.0);
  }
}

}  // namespace
}  // namespace impasto
