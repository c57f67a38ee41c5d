#include "stroke/stamping.h"

#include "../test_util.h"
#include "render/frame_renderer.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

namespace impasto {
namespace {

using test::add_stroke;
using test::StrokeStyleParams;

StampedStrokes stamp(const Strokes& strokes, const Camera& camera,
                     const StampingSettings& settings = {}) {
  validate_strokes(strokes, 4);
  return stamp_strokes(strokes, camera, settings);
}

// Arc-length position of `p` along the screen polyline `line`, and its distance from it.
struct OnPolyline {
  double arc;
  double distance;
  int segment;
  double fraction;
};
OnPolyline locate(const std::vector<Vec2>& line, const Vec2& p) {
  OnPolyline best{0.0, 1e300, 0, 0.0};
  double start = 0.0;
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const Vec2 d = line[i + 1] - line[i];
    const double length = glm::length(d);
    const double f = std::clamp(glm::dot(p - line[i], d) / (length * length), 0.0, 1.0);
    const double distance = glm::length(line[i] + f * d - p);
    if (distance < best.distance) best = {start + f * length, distance, int(i), f};
    start += length;
  }
  return best;
}

std::vector<Vec2> project_points(const Camera& camera, const std::vector<Vec3f>& points) {
  std::vector<Vec2> screen;
  for (const Vec3f& p : points) screen.push_back(camera.project(Vec3(p)).pixel);
  return screen;
}

double max_abs_difference(const ImageRGBA& a, const ImageRGBA& b) {
  double m = 0.0;
  for (size_t i = 0; i < a.pixel_count(); ++i)
    for (int c = 0; c < 4; ++c) m = std::max(m, double(std::abs(a.data()[i][c] - b.data()[i][c])));
  return m;
}

// --- (a) end-point coherence -------------------------------------------------------------

// A straight stroke tilted in depth, seen by a camera dollying along its view axis: the ratio
// of projected length to splat width changes, so Algorithm 2's splat count changes.
struct DollyScene {
  Strokes strokes;
  DollyScene() {
    StrokeStyleParams style;
    style.flow = 0.5f;
    style.spacing = 0.15f;
    // Off-axis, nearly along the view axis: its screen length grows faster than its width as
    // the camera comes closer.
    add_stroke(strokes, {Vec3f(0.3f, 0.05f, -2.0f), Vec3f(0.3f, -0.05f, 1.0f)}, {0.05f}, style);
  }
  Camera camera(double distance) const { return test::camera_at(Vec3(0.0, 0.0, distance), 128, 96); }
  ImageRGBA render(double distance) const {
    FrameRenderer renderer(camera(distance), strokes, {Brush::soft_round(64)}, std::nullopt,
                           RenderSettings());
    renderer.render();
    return renderer.combined();
  }
};

// Largest change of any pixel between consecutive camera positions in [d0, d1], `steps` steps.
double largest_step_change(const DollyScene& scene, double d0, double d1, int steps,
                           std::set<size_t>* splat_counts = nullptr) {
  double largest = 0.0;
  ImageRGBA previous = scene.render(d0);
  for (int i = 1; i <= steps; ++i) {
    const double d = d0 + (d1 - d0) * i / steps;
    if (splat_counts) splat_counts->insert(stamp(scene.strokes, scene.camera(d)).splats.size());
    ImageRGBA image = scene.render(d);
    largest = std::max(largest, max_abs_difference(previous, image));
    previous = std::move(image);
  }
  return largest;
}

TEST(Stamping, ImageChangesContinuouslyAsSplatCountChanges) {
  const DollyScene scene;
  const double d0 = 2.5, d1 = 3.0;
  std::set<size_t> counts;
  const double coarse = largest_step_change(scene, d0, d1, 50, &counts);
  // The range must actually see splats appear: otherwise this test could not fail.
  EXPECT_GE(counts.size(), 4u);
  const double fine = largest_step_change(scene, d0, d1, 100);
  // O(step): small, and halving the step halves the largest change (a popping splat would
  // keep it constant).
  EXPECT_LT(coarse, 0.06);
  EXPECT_LT(fine, 0.65 * coarse) << "coarse " << coarse << " fine " << fine;
  EXPECT_GT(fine, 0.0);
}

TEST(Stamping, LastSplatIsAtEndPointAndSecondLastFadesWithItsDistance) {
  // A stroke parallel to the image plane: constant width R, constant step sigma * 2R.
  const Camera camera = test::camera_at(Vec3(0.0, 0.0, 5.0), 320, 240);
  const float world_radius = 0.05f, spacing = 0.2f, flow = 0.8f;
  const double radius_px = world_radius * camera.pixels_per_unit(5.0);
  const double step = spacing * 2.0 * radius_px;
  for (const double remainder : {0.9, 0.5, 0.1, 0.01, 0.001}) {
    const int k = 20;
    // Length k steps plus `remainder` of a step, in pixels, then in world units.
    const double length_px = (k + remainder) * step;
    const float x1 = float(-0.5 + length_px / camera.pixels_per_unit(5.0));
    StrokeStyleParams style;
    style.spacing = spacing;
    style.flow = flow;
    Strokes strokes;
    const std::vector<Vec3f> points = {Vec3f(-0.5f, 0.1f, 0.0f), Vec3f(x1, 0.1f, 0.0f)};
    add_stroke(strokes, points, {world_radius}, style);
    const SplatList splats = stamp(strokes, camera).splats;
    ASSERT_EQ(splats.size(), size_t(k + 2)) << remainder;
    const Splat& last = splats.back();
    EXPECT_EQ(last.center, Vec2f(camera.project(Vec3(points[1])).pixel)) << remainder;
    EXPECT_EQ(last.alpha, flow);
    const Splat& second_last = splats[splats.size() - 2];
    const double distance = glm::length(Vec2(last.center) - Vec2(second_last.center));
    const double actual_length = glm::length(project_points(camera, points)[1] -
                                             project_points(camera, points)[0]);
    EXPECT_NEAR(distance, actual_length - k * step, 1e-3);
    EXPECT_NEAR(second_last.alpha, flow * distance / step, 1e-4) << remainder;
    // Every other splat has the full flow.
    for (size_t j = 0; j + 2 < splats.size(); ++j) EXPECT_EQ(splats[j].alpha, flow);
  }
  // As the second-last splat reaches P_N its alpha goes to 0: the limit, not just small.
  StrokeStyleParams style;
  style.spacing = spacing;
  Strokes strokes;
  const double length_px = 20 * step + 1e-4;
  add_stroke(strokes,
             {Vec3f(-0.5f, 0.1f, 0.0f),
              Vec3f(float(-0.5 + length_px / camera.pixels_per_unit(5.0)), 0.1f, 0.0f)},
             {world_radius}, style);
  const SplatList splats = stamp(strokes, camera).splats;
  EXPECT_LT(splats[splats.size() - 2].alpha, 2e-3f);
}

// --- (b) width follows depth, (c) spacing -----------------------------------------------

TEST(Stamping, SplatRadiusFollowsDepth) {
  const Camera camera = test::camera_at(Vec3(0.0, 0.0, 5.0), 320, 240);
  const float world_radius = 0.04f;
  // Straight and tilted in depth: depths 8 -> 3.
  const std::vector<Vec3f> line = {Vec3f(-1.0f, -0.2f, -3.0f), Vec3f(0.0f, 0.0f, -0.5f),
                                   Vec3f(1.0f, 0.2f, 2.0f)};
  Strokes strokes;
  add_stroke(strokes, line, {world_radius});
  const SplatList splats = stamp(strokes, camera).splats;
  ASSERT_GT(splats.size(), 20u);
  for (size_t j = 0; j < splats.size(); ++j) {
    const Splat& s = splats[j];
    const double expected = world_radius * camera.pixels_per_unit(s.depth);
    EXPECT_NEAR(s.radius, expected, 1e-4 * expected) << "splat " << j;
    // The splat sits on the 3D stroke at its depth.
    const Vec3 world = camera.unproject(Vec2(s.center), s.depth);
    const Vec3 a(line.front()), b(line.back());
    const double along = glm::dot(world - a, b - a) / glm::dot(b - a, b - a);
    EXPECT_LT(glm::length(a + along * (b - a) - world), 1e-4) << "splat " << j;
    if (j > 0) {
      EXPECT_GT(s.radius, splats[j - 1].radius) << "splat " << j;
      EXPECT_LT(s.depth, splats[j - 1].depth) << "splat " << j;
    }
  }
  EXPECT_NEAR(splats.back().depth, 3.0, 1e-5);
  EXPECT_NEAR(splats.front().depth, 8.0, 1e-5);
  // A bent polyline in depth: the same rule splat by splat.
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<Vec3f> bent;
  for (int i = 0; i < 7; ++i) bent.push_back(Vec3f(u(rng), u(rng), 2.0f * u(rng)));
  Strokes bent_strokes;
  add_stroke(bent_strokes, bent, {world_radius});
  for (const Splat& s : stamp(bent_strokes, camera).splats) {
    const double expected = world_radius * camera.pixels_per_unit(s.depth);
    EXPECT_NEAR(s.radius, expected, 1e-4 * expected);
  }
  // Orthographic: the width does not depend on depth.
  const Camera ortho = test::camera_at(Vec3(0.0, 0.0, 5.0), 320, 240, false);
  for (const Splat& s : stamp(strokes, ortho).splats)
    EXPECT_NEAR(s.radius, world_radius * ortho.pixels_per_unit(1.0), 1e-4 * s.radius);
}

TEST(Stamping, ConstantWidthSplatsAreEvenlySpacedAlongPolyline) {
  const Camera camera = test::camera_at(Vec3(0.0, 0.0, 5.0), 320, 240);
  const std::vector<Vec3f> points = {Vec3f(-1.0f, -0.5f, 0.0f), Vec3f(0.5f, -0.5f, 0.0f),
                                     Vec3f(0.5f, 0.8f, 0.0f), Vec3f(-0.3f, 0.25f, 0.0f)};
  for (const float spacing : {0.05f, 0.3f, 1.0f}) {
    StrokeStyleParams style;
    style.spacing = spacing;
    Strokes strokes;
    add_stroke(strokes, points, {0.05f}, style);
    const SplatList splats = stamp(strokes, camera).splats;
    const std::vector<Vec2> line = project_points(camera, points);
    const double radius = 0.05 * camera.pixels_per_unit(5.0), step = spacing * 2.0 * radius;
    double length = 0.0;
    for (size_t i = 0; i + 1 < line.size(); ++i) length += glm::length(line[i + 1] - line[i]);
    ASSERT_EQ(splats.size(), size_t(std::ceil(length / step)) + 1) << spacing;
    EXPECT_LT(glm::length(Vec2(splats.front().center) - line.front()), 1e-4);
    for (size_t j = 0; j < splats.size(); ++j) {
      const OnPolyline at = locate(line, Vec2(splats[j].center));
      EXPECT_LT(at.distance, 1e-3) << "splat " << j;
      EXPECT_NEAR(splats[j].radius, radius, 1e-4 * radius);
      // Every splat but the last (which sits at P_N) is j steps along the polyline.
      if (j + 1 < splats.size()) {
        EXPECT_NEAR(at.arc, j * step, 2e-3) << "splat " << j;
      }
    }
    EXPECT_NEAR(locate(line, Vec2(splats.back().center)).arc, length, 1e-3);
  }
}

TEST(Stamping, VariableWidthSpacingFollowsAlgorithm2) {
  // Constant depth, radii varying point by point: radius linear along each segment, and the
  // step after splat j is sigma x 2 x radius_j.
  const Camera camera = test::camera_at(Vec3(0.0, 0.0, 5.0), 320, 240);
  const std::vector<Vec3f> points = {Vec3f(-1.0f, -0.5f, 0.0f), Vec3f(0.3f, -0.4f, 0.0f),
                                     Vec3f(0.6f, 0.7f, 0.0f)};
  const std::vector<float> radii = {0.02f, 0.09f, 0.035f};
  StrokeStyleParams style;
  style.spacing = 0.15f;
  Strokes strokes;
  add_stroke(strokes, points, radii, style);
  const SplatList splats = stamp(strokes, camera).splats;
  const std::vector<Vec2> line = project_points(camera, points);
  const double ppu = camera.pixels_per_unit(5.0);
  ASSERT_GT(splats.size(), 10u);
  for (size_t j = 0; j < splats.size(); ++j) {
    const OnPolyline at = locate(line, Vec2(splats[j].center));
    ASSERT_LT(at.distance, 1e-3);
    const double expected_radius =
        ((1.0 - at.fraction) * radii[size_t(at.segment)] + at.fraction * radii[size_t(at.segment) + 1]) * ppu;
    EXPECT_NEAR(splats[j].radius, expected_radius, 1e-3 * expected_radius) << "splat " << j;
    if (j + 2 < splats.size()) {
      const double next = locate(line, Vec2(splats[j + 1].center)).arc;
      EXPECT_NEAR(next - at.arc, 0.15 * 2.0 * splats[j].radius, 2e-3) << "splat " << j;
    }
  }
}

TEST(Stamping, MinimumStepBoundsSplatCount) {
  // A stroke whose splats are far below a pixel: the step is min_step_px, not sigma x 2r.
  const Camera camera = test::camera_at(Vec3(0.0, 0.0, 5.0), 320, 240);
  const double ppu = camera.pixels_per_unit(5.0);
  Strokes strokes;
  add_stroke(strokes, {Vec3f(0.0f, 0.0f, 0.0f), Vec3f(float(40.0 / ppu), 0.0f, 0.0f)},
             {float(0.05 / ppu)});
  StampingSettings settings;
  settings.min_step_px = 0.25f;
  const SplatList splats = stamp(strokes, camera, settings).splats;
  ASSERT_EQ(splats.size(), 160u + 1u);
  for (size_t j = 1; j + 1 < splats.size(); ++j)
    EXPECT_NEAR(splats[j].center.x - splats[j - 1].center.x, 0.25, 1e-3);
}

// --- (d) degenerate strokes ---------------------------------------------------------------

TEST(Stamping, SinglePointStrokeIsOneSplatAtThePoint) {
  const Camera camera = test::camera_at(Vec3(0.0, 0.0, 5.0), 320, 240);
  StrokeStyleParams style;
  style.flow = 0.7f;
  style.color = Vec3f(0.1f, 0.2f, 0.3f);
  style.stroke_number = 42;
  Strokes strokes;
  add_stroke(strokes, {Vec3f(0.3f, -0.2f, 1.0f)}, {0.06f}, style);
  const SplatList splats = stamp(strokes, camera).splats;
  ASSERT_EQ(splats.size(), 1u);
  const ScreenPoint s = camera.project(Vec3(Vec3f(0.3f, -0.2f, 1.0f)));
  EXPECT_EQ(splats[0].center, Vec2f(s.pixel));
  EXPECT_FLOAT_EQ(splats[0].depth, float(s.depth));
  EXPECT_NEAR(splats[0].radius, 0.06 * camera.pixels_per_unit(s.depth), 1e-5);
  EXPECT_EQ(splats[0].alpha, 0.7f);
  EXPECT_EQ(splats[0].color, style.color);
  EXPECT_EQ(splats[0].stroke_number, 42);
  EXPECT_EQ(splats[0].stroke, 0);
}

TEST(Stamping, ZeroLengthStrokeHasOneSplatsAlpha) {
  const Camera camera = test::camera_at(Vec3(0.0, 0.0, 5.0), 320, 240);
  StrokeStyleParams style;
  style.flow = 0.6f;
  Strokes strokes;
  const Vec3f p(0.1f, 0.1f, 0.0f);
  add_stroke(strokes, {p, p, p}, {0.05f}, style);
  const SplatList splats = stamp(strokes, camera).splats;
  ASSERT_FALSE(splats.empty());
  double total = 0.0;
  for (const Splat& s : splats) {
    ASSERT_TRUE(std::isfinite(s.center.x) && std::isfinite(s.center.y) && std::isfinite(s.radius) &&
                std::isfinite(splat_rotation(s)) && std::isfinite(s.alpha));
    EXPECT_EQ(s.center, Vec2f(camera.project(Vec3(p)).pixel));
    total += s.alpha;
  }
  EXPECT_NEAR(total, 0.6, 1e-6);
  // And strokes that shrink towards zero length approach that result.
  for (const float length : {1e-2f, 1e-3f, 1e-5f}) {
    Strokes short_stroke;
    add_stroke(short_stroke, {p, p + Vec3f(length, 0.0f, 0.0f)}, {0.05f}, style);
    double sum = 0.0;
    for (const Splat& s : stamp(short_stroke, camera).splats) sum += s.alpha;
    // The first splat fades by length / step, the step being sigma x 2 r = 0.01 world units.
    EXPECT_NEAR(sum, 0.6 + 0.6 * std::min(1.0, length / 0.01), 1e-4) << length;
  }
}

// --- (e) pressure ------------------------------------------------------------------------

TEST(Stamping, PressureScalesWidthAndFlow) {
  const Camera camera = test::camera_at(Vec3(0.0, 0.0, 5.0), 320, 240);
  const double ppu = camera.pixels_per_unit(5.0);
  // One point: width x (1 - pw + pw p), flow x (1 - pf + pf p).
  for (const auto& [pw, pf, p] : {std::tuple{0.6f, 0.8f, 0.5f}, std::tuple{0.0f, 1.0f, 0.25f},
                                  std::tuple{1.0f, 0.0f, 0.1f}}) {
    StrokeStyleParams style;
    style.flow = 0.9f;
    style.pressure_width = pw;
    style.pressure_flow = pf;
    Strokes strokes;
    add_stroke(strokes, {Vec3f(0.0f)}, {0.05f}, style, {p});
    const Splat s = stamp(strokes, camera).splats.at(0);
    EXPECT_NEAR(s.radius, 0.05 * ppu * (1.0 - pw + pw * p), 1e-4) << pw << " " << p;
    EXPECT_NEAR(s.alpha, 0.9 * (1.0 - pf + pf * p), 1e-6) << pf << " " << p;
  }
  // Along a stroke, pressure is interpolated linearly to the splats.
  StrokeStyleParams style;
  style.flow = 0.9f;
  style.pressure_width = 0.5f;
  style.pressure_flow = 1.0f;
  Strokes strokes;
  const std::vector<Vec3f> points = {Vec3f(-1.0f, 0.0f, 0.0f), Vec3f(1.0f, 0.0f, 0.0f)};
  add_stroke(strokes, points, {0.05f}, style, {0.2f, 1.0f});
  const SplatList splats = stamp(strokes, camera).splats;
  const std::vector<Vec2> line = project_points(camera, points);
  ASSERT_GT(splats.size(), 10u);
  for (size_t j = 0; j < splats.size(); ++j) {
    if (j + 2 == splats.size()) continue;  // the faded second-last splat
    const double f = locate(line, Vec2(splats[j].center)).fraction;
    const double pressure = 0.2 + 0.8 * f;
    EXPECT_NEAR(splats[j].radius, 0.05 * ppu * (0.5 + 0.5 * pressure), 1e-3) << j;
    EXPECT_NEAR(splats[j].alpha, 0.9 * pressure, 1e-5) << j;
  }
}

// --- (f) jitter ------------------------------------------------------------------------

Strokes jittered_strokes(uint32_t seed) {
  StrokeStyleParams style;
  style.seed = seed;
  style.flow = 0.8f;
  style.spacing = 0.2f;
  style.jitter_rotation = 0.8f;
  style.jitter_width = 0.3f;
  style.jitter_flow = 0.4f;
  Strokes strokes;
  add_stroke(strokes,
             {Vec3f(-1.0f, -0.3f, 0.0f), Vec3f(-0.2f, 0.1f, 0.4f), Vec3f(0.6f, 0.3f, -0.3f),
              Vec3f(1.0f, -0.2f, 0.1f)},
             {0.04f, 0.06f, 0.05f, 0.03f}, style);
  return strokes;
}

Camera looking_at_origin(const Vec3& eye, int width, int height) {
  BlenderCameraParams p = test::camera_params_at(eye, width, height);
  const Vec3 back = glm::normalize(eye);  // camera +z points away from the target
  const Vec3 right = glm::normalize(glm::cross(Vec3(0.0, 1.0, 0.0), back));
  const Vec3 up = glm::cross(back, right);
  p.world_from_camera[0] = Vec4(right, 0.0);
  p.world_from_camera[1] = Vec4(up, 0.0);
  p.world_from_camera[2] = Vec4(back, 0.0);
  return Camera::from_blender(p);
}

TEST(Stamping, JitteredSplatsStayFixedIn3D) {
  const Strokes strokes = jittered_strokes(7);
  const Camera a = looking_at_origin(Vec3(0.0, 0.0, 5.0), 320, 240);
  const Camera b = looking_at_origin(Vec3(2.0, 1.0, 4.0), 400, 300);
  const SplatList sa = stamp(strokes, a).splats, sb = stamp(strokes, b).splats;
  ASSERT_EQ(sa.size(), sb.size());
  ASSERT_GT(sa.size(), 10u);
  for (size_t j = 0; j < sa.size(); ++j) {
    const Vec3 wa = a.unproject(Vec2(sa[j].center), sa[j].depth);
    const Vec3 wb = b.unproject(Vec2(sb[j].center), sb[j].depth);
    EXPECT_LT(glm::length(wa - wb), 1e-4) << "splat " << j;
    // The jittered width and flow belong to the splat, not to the view.
    EXPECT_NEAR(sa[j].radius / a.pixels_per_unit(sa[j].depth),
                sb[j].radius / b.pixels_per_unit(sb[j].depth), 1e-4 * sa[j].radius / a.pixels_per_unit(sa[j].depth));
    EXPECT_FLOAT_EQ(sa[j].alpha, sb[j].alpha);
  }
  // Splats fixed in 3D keep their place when the camera moves: the last is at P_N.
  EXPECT_EQ(sa.back().center, Vec2f(a.project(Vec3(strokes.position.back())).pixel));
}

TEST(Stamping, JitterIsDeterministicPerSeedAndBounded) {
  const Camera camera = test::camera_at(Vec3(0.0, 0.0, 5.0), 320, 240);
  const SplatList first = stamp(jittered_strokes(7), camera).splats;
  const SplatList again = stamp(jittered_strokes(7), camera).splats;
  const SplatList other = stamp(jittered_strokes(8), camera).splats;
  ASSERT_EQ(first.size(), again.size());
  for (size_t j = 0; j < first.size(); ++j) EXPECT_TRUE(test::same_splat(first[j], again[j]));
  ASSERT_EQ(first.size(), other.size());  // positions do not depend on the seed
  int rotation_differs = 0, width_differs = 0, flow_differs = 0;
  for (size_t j = 0; j < first.size(); ++j) {
    EXPECT_LT(glm::length(Vec2(first[j].center) - Vec2(other[j].center)), 1e-4);
    rotation_differs += std::abs(splat_rotation(first[j]) - splat_rotation(other[j])) > 1e-3f;
    width_differs += std::abs(first[j].radius - other[j].radius) > 1e-3f;
    flow_differs += std::abs(first[j].alpha - other[j].alpha) > 1e-4f;
  }
  EXPECT_GT(rotation_differs, int(first.size()) / 2);
  EXPECT_GT(width_differs, int(first.size()) / 2);
  EXPECT_GT(flow_differs, int(first.size()) / 2);
  // Flow jitter of 0.4 keeps each splat's alpha in [60 %, 100 %] of the flow (the faded
  // second-last splat aside).
  for (size_t j = 0; j < first.size(); ++j) {
    if (j + 2 == first.size()) continue;
    EXPECT_GE(first[j].alpha, 0.8f * 0.6f - 1e-6f) << j;
    EXPECT_LE(first[j].alpha, 0.8f + 1e-6f) << j;
  }
}

TEST(Stamping, JitterRotationAndWidthStayWithinAmplitude) {
  // A straight stroke along +x at constant depth and radius: unjittered rotation 0, radius R.
  const Camera camera = test::camera_at(Vec3(0.0, 0.0, 5.0), 320, 240);
  StrokeStyleParams style;
  style.jitter_rotation = 0.5f;
  style.jitter_width = 0.25f;
  style.seed = 99;
  Strokes strokes;
  add_stroke(strokes, {Vec3f(-1.0f, 0.0f, 0.0f), Vec3f(1.0f, 0.0f, 0.0f)}, {0.05f}, style);
  const SplatList splats = stamp(strokes, camera).splats;
  const double radius = 0.05 * camera.pixels_per_unit(5.0);
  double min_rotation = 1.0, max_rotation = -1.0;
  for (const Splat& s : splats) {
    EXPECT_LE(std::abs(splat_rotation(s)), 0.5f + 1e-5f);
    EXPECT_GE(s.radius, 0.75 * radius - 1e-4);
    EXPECT_LE(s.radius, 1.25 * radius + 1e-4);
    min_rotation = std::min(min_rotation, double(splat_rotation(s)));
    max_rotation = std::max(max_rotation, double(splat_rotation(s)));
  }
  EXPECT_GT(max_rotation - min_rotation, 0.5);  // it does jitter
}

// --- (g) the camera inside the painting -------------------------------------------------

TEST(Stamping, StrokesBehindTheCameraGiveFiniteSplatsInFrontOfNearPlane) {
  BlenderCameraParams p = test::camera_params_at(Vec3(0.0), 64, 48);
  p.clip_start = 0.5;
  const Camera camera = Camera::from_blender(p);
  Strokes strokes;
  add_stroke(strokes, {Vec3f(0.2f, 0.1f, -5.0f), Vec3f(0.2f, 0.1f, 5.0f)}, {0.05f});
  add_stroke(strokes, {Vec3f(0.0f, 0.0f, 1.0f), Vec3f(0.5f, 0.0f, 3.0f)}, {0.05f});  // behind
  add_stroke(strokes,
             {Vec3f(0.1f, 0.0f, -3.0f), Vec3f(-0.1f, 0.2f, 2.0f), Vec3f(0.3f, -0.1f, -2.0f),
              Vec3f(0.0f, 0.0f, 0.0f), Vec3f(0.1f, 0.1f, -0.5f), Vec3f(0.2f, 0.3f, 4.0f)},
             {0.05f});
  StrokeStyleParams jittered;
  jittered.jitter_rotation = 1.0f;
  jittered.jitter_width = 0.5f;
  add_stroke(strokes, {Vec3f(-0.2f, 0.0f, -4.0f), Vec3f(-0.2f, 0.1f, 3.0f)}, {0.05f}, jittered);
  add_stroke(strokes, {Vec3f(0.0f, 0.0f, 0.0f)}, {0.05f});  // at the eye
  const SplatList splats = stamp(strokes, camera).splats;
  std::set<int> strokes_seen;
  bool reaches_near_plane = false;
  for (const Splat& s : splats) {
    ASSERT_TRUE(std::isfinite(s.center.x) && std::isfinite(s.center.y)) << "stroke " << s.stroke;
    ASSERT_TRUE(std::isfinite(s.radius) && std::isfinite(s.depth) && std::isfinite(s.alpha) &&
                std::isfinite(splat_rotation(s)))
        << "stroke " << s.stroke;
    EXPECT_GE(s.depth, 0.5f) << "stroke " << s.stroke;
    EXPECT_GE(s.radius, 0.0f);
    EXPECT_GE(s.alpha, 0.0f);
    EXPECT_LE(s.alpha, 1.0f);
    strokes_seen.insert(s.stroke);
    if (s.stroke == 0 && std::abs(s.depth - 0.5f) < 1e-4f) reaches_near_plane = true;
  }
  EXPECT_LT(splats.size(), 100000u);
  EXPECT_TRUE(strokes_seen.count(0) && strokes_seen.count(2) && strokes_seen.count(3));
  EXPECT_FALSE(strokes_seen.count(1));  // entirely behind
  EXPECT_FALSE(strokes_seen.count(4));  // at the eye, depth 0
  EXPECT_TRUE(reaches_near_plane);      // cut at the near plane, not before
  // And the frame renders to finite pixels.
  FrameRenderer renderer(camera, strokes, {Brush::soft_round(32)}, std::nullopt, RenderSettings());
  renderer.render();
  for (size_t i = 0; i < renderer.combined().pixel_count(); ++i)
    for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(renderer.combined().data()[i][c]));
}

TEST(Stamping, SplatsBeyondFarPlaneAreDropped) {
  BlenderCameraParams p = test::camera_params_at(Vec3(0.0, 0.0, 5.0), 320, 240);
  p.clip_end = 10.0;
  const Camera camera = Camera::from_blender(p);
  Strokes strokes;
  add_stroke(strokes, {Vec3f(0.0f, 0.0f, 0.0f), Vec3f(0.0f, 1.0f, -10.0f)}, {0.05f});
  StrokeStyleParams jittered;
  jittered.jitter_rotation = 0.3f;
  add_stroke(strokes, {Vec3f(0.2f, 0.0f, 0.0f), Vec3f(0.2f, 1.0f, -10.0f)}, {0.05f}, jittered);
  const SplatList splats = stamp(strokes, camera).splats;
  std::set<int> seen;
  for (const Splat& s : splats) {
    EXPECT_LE(s.depth, 10.0f);
    seen.insert(s.stroke);
  }
  EXPECT_EQ(seen.size(), 2u);
}

// --- (h) determinism ------------------------------------------------------------------------

TEST(Stamping, ResultDoesNotDependOnThreadCount) {
  std::mt19937 rng(12);
  Strokes strokes = test::random_strokes(rng, 300, Vec3(-2.0, -1.5, -2.0), Vec3(2.0, 1.5, 2.0),
                                         0.01f, 0.08f, 2);
  for (int k = 0; k < strokes.stroke_count(); k += 7) strokes.jitter_rotation[size_t(k)] = 0.5f;
  for (int k = 0; k < strokes.stroke_count(); ++k)
    strokes.reference_screen[size_t(strokes.stroke_start[size_t(k)])] = Vec2f(float(k), 3.0f);
  const Camera camera = test::camera_at(Vec3(0.0, 0.0, 6.0), 320, 240);
  StampingSettings settings;
  settings.canvas_texture = true;
  const auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    return stamp(strokes, camera, settings);
  };
  const StampedStrokes one = run(1), two = run(2), two_again = run(2);
  ASSERT_EQ(one.splats.size(), two.splats.size());
  ASSERT_EQ(two.splats.size(), two_again.splats.size());
  ASSERT_GT(one.splats.size(), 1000u);
  for (size_t j = 0; j < one.splats.size(); ++j) {
    ASSERT_TRUE(test::same_splat(one.splats[j], two.splats[j])) << "splat " << j;
    ASSERT_TRUE(test::same_splat(two.splats[j], two_again.splats[j])) << "splat " << j;
  }
  ASSERT_EQ(one.canvas_mapping.size(), size_t(strokes.stroke_count()));
  for (size_t k = 0; k < one.canvas_mapping.size(); ++k) {
    EXPECT_EQ(one.canvas_mapping[k].rotated.z, two.canvas_mapping[k].rotated.z);
    EXPECT_EQ(one.canvas_mapping[k].scale_only_weight, two.canvas_mapping[k].scale_only_weight);
  }
  // Splats come stroke after stroke, in stroke order.
  for (size_t j = 1; j < one.splats.size(); ++j)
    ASSERT_LE(one.splats[j - 1].stroke, one.splats[j].stroke);
}

// --- canvas texture mappings from stamping (§2.1.5) -----------------------------------------

TEST(Stamping, CanvasMappingIsIdentityInPaintViewAndFollowsZoom) {
  const Camera paint = test::camera_at(Vec3(0.0, 0.0, 5.0), 320, 240);
  const std::vector<Vec3f> points = {Vec3f(-0.8f, -0.2f, 0.0f), Vec3f(0.0f, 0.3f, 0.0f),
                                     Vec3f(0.7f, 0.1f, 0.0f)};
  const float radius = 0.05f;
  StrokeStyleParams style;
  style.width_px = float(2.0 * radius * paint.pixels_per_unit(5.0));
  Strokes strokes;
  add_stroke(strokes, points, {radius}, style);
  for (size_t i = 0; i < points.size(); ++i)
    strokes.reference_screen[i] = Vec2f(paint.project(Vec3(points[i])).pixel);
  StampingSettings settings;
  settings.canvas_texture = true;
  const CanvasTextureMapping same = stamp(strokes, paint, settings).canvas_mapping.at(0);
  EXPECT_NEAR(same.rotated.z.real(), 1.0, 1e-5);
  EXPECT_NEAR(same.rotated.z.imag(), 0.0, 1e-5);
  EXPECT_EQ(same.scale_only_weight, 0.0f);
  const Vec2 x(100.0, 50.0);
  EXPECT_LT(glm::length(same.rotated.apply(x) - x), 1e-3);
  // Twice as far: the stroke is half as large on screen, the texture maps 2 reference pixels
  // to each current one.
  const Camera far = test::camera_at(Vec3(0.0, 0.0, 10.0), 320, 240);
  const CanvasTextureMapping zoomed = stamp(strokes, far, settings).canvas_mapping.at(0);
  EXPECT_NEAR(std::abs(zoomed.rotated.z), 2.0, 1e-5);
  EXPECT_NEAR(std::arg(zoomed.rotated.z), 0.0, 1e-5);
}

TEST(Stamping, CanvasMappingEndOnUsesWidthScale) {
  // Looking along the stroke: delta ~ 1, so |z'| = s = rho / mean projected width and the
  // rotation-free transform takes over.
  const std::vector<Vec3f> points = {Vec3f(0.0f, 0.0f, 0.0f), Vec3f(0.5f, 0.0f, 0.0f),
                                     Vec3f(1.0f, 0.0f, 0.0f)};
  Strokes strokes;
  StrokeStyleParams style;
  style.width_px = 12.0f;
  add_stroke(strokes, points, {0.05f}, style);
  for (size_t i = 0; i < points.size(); ++i) strokes.reference_screen[i] = Vec2f(10.0f * i, 0.0f);
  BlenderCameraParams p = test::camera_params_at(Vec3(5.0, 0.01, 0.0), 320, 240);
  p.world_from_camera[0] = Vec4(0.0, 1.0, 0.0, 0.0);
  p.world_from_camera[1] = Vec4(0.0, 0.0, 1.0, 0.0);
  p.world_from_camera[2] = Vec4(1.0, 0.0, 0.0, 0.0);
  const Camera end_on = Camera::from_blender(p);
  StampingSettings settings;
  settings.canvas_texture = true;
  const CanvasTextureMapping m = stamp(strokes, end_on, settings).canvas_mapping.at(0);
  double mean_width = 0.0;
  for (const Vec3f& q : points)
    mean_width += 2.0 * 0.05 * end_on.pixels_per_unit(end_on.project(Vec3(q)).depth) / 3.0;
  EXPECT_NEAR(std::abs(m.rotated.z), 12.0 / mean_width, 1e-6 * 12.0 / mean_width);
  EXPECT_EQ(m.scale_only_weight, 1.0f);
}

}  // namespace
}  // namespace impasto
