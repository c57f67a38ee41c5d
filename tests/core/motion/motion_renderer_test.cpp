#include "motion/motion_renderer.h"

#include "../test_util.h"
#include "motion/adaptive_sampling.h"
#include "motion/coverage_composite.h"
#include "motion_test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace impasto {
namespace {

// A unit square at z = 0 sliding along x from -2 to 2 over t in [0, 1], seen from z = 5.
test::MeshData unit_square() {
  test::MeshData m;
  m.vertices = {{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  return m;
}
Vec3 slide(const Vec3& p, double t) { return p + Vec3(-2 + 4 * t, 0, 0); }

// The times at which the sliding square covers the point q of the plane z = 0, within [0, 1].
std::pair<double, double> covered_times(const Vec3& q) {
  if (std::abs(q.y) > 0.5) return {0.0, 0.0};
  return {std::clamp((q.x + 1.5) / 4, 0.0, 1.0), std::clamp((q.x + 2.5) / 4, 0.0, 1.0)};
}

SurfaceShader lit_shader() {
  SurfaceShader s;
  s.base_color = Vec3(0.9, 0.6, 0.3);
  s.ambient = Vec3(0.2);
  s.lights.push_back({true, glm::normalize(Vec3(0.3, 0.5, 1.0)), Vec3(0.8)});
  s.lights.push_back({false, Vec3(2, -1, 3), Vec3(0.3, 0.3, 0.5)});
  return s;
}

TEST(MotionRenderer, BoxMotionBlurCoverageIsTheFractionOfTimeCovered) {
  const Camera camera = test::camera_at({0, 0, 5}, 48, 36);
  MotionObject square;
  square.tao = test::sample_motion(unit_square(), uniform_sample_times(0.0, 1.0, 100), slide);
  square.shader.base_color = Vec3(1.0);
  square.shader.ambient = Vec3(1.0);
  MotionEffect blur;
  blur.kind = MotionEffectKind::MotionBlur;
  blur.time_begin = 0.0;
  blur.time_end = 1.0;
  blur.weights = {1.0, 1.0};  // box of height 1 / (time_end - time_begin)
  square.effects = {blur};
  MotionRenderSettings settings;
  settings.trace_time_step = 0.003;
  MotionRenderer renderer(camera, {square}, settings);
  ASSERT_TRUE(renderer.render());
  int covered = 0;
  for (int y = 0; y < camera.height(); ++y)
    for (int x = 0; x < camera.width(); ++x) {
      const Vec3 q = camera.unproject({x + 0.5, y + 0.5}, 5.0);
      if (std::abs(std::abs(q.y) - 0.5) < 1e-6) continue;
      const auto [t0, t1] = covered_times(q);
      const Vec4f p = renderer.combined().at(x, y);
      EXPECT_NEAR(p.a, t1 - t0, 1e-3) << x << ", " << y;
      EXPECT_NEAR(p.r, p.a, 1e-5);  // white, unlit: colour = coverage
      covered += p.a > 0.0f;
    }
  EXPECT_GT(covered, 100);
  // The uncomposited fragments of one pixel add up to what the frame shows there.
  const std::vector<CoverageFragment> fragments = renderer.coverage_fragments({20.5, 18.5});
  double sum = 0.0;
  for (const CoverageFragment& f : fragments) sum += f.coverage;
  EXPECT_GT(fragments.size(), 10u);
  EXPECT_NEAR(sum, renderer.combined().at(20, 18).a, 1e-5);
}

TEST(MotionRenderer, BlurWeightsShapeTheCoverage) {
  // A ramp w(t) = t over [0, 1]: the coverage is the integral of t over the covered times.
  const Camera camera = test::camera_at({0, 0, 5}, 24, 18);
  MotionObject square;
  square.tao = test::sample_motion(unit_square(), uniform_sample_times(0.0, 1.0, 20), slide);
  square.shader.ambient = Vec3(1.0);
  MotionEffect blur;
  blur.kind = MotionEffectKind::MotionBlur;
  blur.time_begin = 0.0;
  blur.time_end = 1.0;
  blur.weights = {0.0, 0.5, 1.0};
  square.effects = {blur};
  MotionRenderer renderer(camera, {square}, {});
  renderer.render();
  for (int y = 0; y < camera.height(); ++y)
    for (int x = 0; x < camera.width(); ++x) {
      const Vec3 q = camera.unproject({x + 0.5, y + 0.5}, 5.0);
      if (std::abs(std::abs(q.y) - 0.5) < 1e-6) continue;
      const auto [t0, t1] = covered_times(q);
      EXPECT_NEAR(renderer.combined().at(x, y).a, 0.5 * (t1 * t1 - t0 * t0), 1e-5);
    }
}

// The plain static render of sample `i`: nearest triangle hit per pixel in double precision,
// normal from the sample's vertex normals, the same shader.
TEST(MotionRenderer, InstantRenderAtASampleTimeEqualsTheStaticRender) {
  const Camera camera = test::camera_at({0, 0, 6}, 64, 48);
  const test::MeshData ball = test::uv_sphere(10, 16, 0.8);
  const auto motion = [](const Vec3& p, double t) {
    return test::rotate_y(test::rotate_z(p, 2.0 * t), 1.0 * t) + Vec3(-1.0 + 2.0 * t, 0.2 * t, 0.0);
  };
  const std::vector<double> times = uniform_sample_times(0.0, 1.0, 21);
  MotionObject object;
  object.tao = test::sample_motion(ball, times, motion);
  object.shader = lit_shader();
  const int sample = 8;
  MotionEffect instant;
  instant.time = times[sample];
  object.effects = {instant};
  MotionRenderer renderer(camera, {object}, {});
  renderer.render();
  const TimeAggregateObject& tao = *object.tao;
  int hit_pixels = 0, mismatches = 0;
  for (int y = 0; y < camera.height(); ++y)
    for (int x = 0; x < camera.width(); ++x) {
      const Vec3 o = camera.unproject({x + 0.5, y + 0.5}, 0.0);
      const Vec3 d = camera.unproject({x + 0.5, y + 0.5}, 1.0) - o;
      double best = 1e30;
      TracePoint point;
      for (const auto& t : tao.triangles()) {
        const Vec3 p0 = tao.position(sample, t[0]);
        const Vec3 e1 = tao.position(sample, t[1]) - p0, e2 = tao.position(sample, t[2]) - p0;
        const Vec3 pv = glm::cross(d, e2);
        const double det = glm::dot(e1, pv);
        if (det == 0.0) continue;
        const Vec3 tv = o - p0, qv = glm::cross(tv, e1);
        const double u = glm::dot(tv, pv) / det, v = glm::dot(d, qv) / det;
        const double depth = glm::dot(e2, qv) / det;
        if (u < 0 || v < 0 || u + v > 1 || depth <= 0 || depth >= best) continue;
        best = depth;
        point.depth = depth;
        point.position = o + depth * d;
        point.normal = glm::normalize((1 - u - v) * Vec3(tao.normal(sample, t[0])) +
                                      u * Vec3(tao.normal(sample, t[1])) +
                                      v * Vec3(tao.normal(sample, t[2])));
      }
      const Vec4f p = renderer.combined().at(x, y);
      if (best == 1e30) {
        mismatches += p.a != 0.0f;
        continue;
      }
      ++hit_pixels;
      const Vec3 expected = shade(object.shader, point, d);
      const bool same = std::abs(p.a - 1.0f) < 1e-6f &&
                        glm::length(Vec3(Vec3f(p)) - expected) < 1e-5 &&
                        std::abs(renderer.depth().at(x, y) - point.depth) < 1e-5;
      mismatches += !same;
    }
  EXPECT_GT(hit_pixels, 300);
  EXPECT_EQ(mismatches, 0);
}

TEST(MotionRenderer, InstantRenderBetweenSamplesCoversTheInterpolatedMeshWithoutHoles) {
  // Between samples the TAO's vertices move linearly; the instant render must cover exactly the
  // pixels the linearly interpolated mesh covers, except right at its silhouette.
  const Camera camera = test::camera_at({0, 0, 6}, 96, 72);
  const test::MeshData ball = test::uv_sphere(12, 18, 0.9);
  const std::vector<double> times = uniform_sample_times(0.0, 1.0, 31);
  MotionObject object;
  object.tao = test::sample_motion(ball, times, [](const Vec3& p, double t) {
    return test::rotate_y(test::rotate_z(p, 3.0 * t), 2.0 * t) + Vec3(-1.5 + 3.0 * t, 0.0, 0.5 * t);
  });
  const double t = 0.4371;
  MotionEffect instant;
  instant.time = t;
  object.effects = {instant};
  MotionRenderer renderer(camera, {object}, {});
  renderer.render();
  const TimeAggregateObject& tao = *object.tao;
  const int i = tao.interval_at(t);
  const double r = (t - times[size_t(i)]) / (times[size_t(i) + 1] - times[size_t(i)]);
  std::vector<Vec3> mesh;
  for (int j = 0; j < tao.vertex_count(); ++j)
    mesh.push_back((1 - r) * tao.position(i, j) + r * tao.position(i + 1, j));
  Image<int> covered(camera.width(), camera.height(), 0);
  for (int y = 0; y < camera.height(); ++y)
    for (int x = 0; x < camera.width(); ++x) {
      const Vec3 o = camera.unproject({x + 0.5, y + 0.5}, 0.0);
      const Vec3 d = camera.unproject({x + 0.5, y + 0.5}, 1.0) - o;
      for (const auto& f : tao.triangles()) {
        const Vec3 e1 = mesh[size_t(f[1])] - mesh[size_t(f[0])], e2 = mesh[size_t(f[2])] - mesh[size_t(f[0])];
        const Vec3 pv = glm::cross(d, e2);
        const double det = glm::dot(e1, pv);
        if (det == 0.0) continue;
        const Vec3 tv = o - mesh[size_t(f[0])], qv = glm::cross(tv, e1);
        const double u = glm::dot(tv, pv) / det, v = glm::dot(d, qv) / det;
        if (u >= 0 && v >= 0 && u + v <= 1 && glm::dot(e2, qv) / det > 0) covered.at(x, y) = 1;
      }
    }
  int inside = 0, holes = 0, extra = 0;
  for (int y = 1; y + 1 < camera.height(); ++y)
    for (int x = 1; x + 1 < camera.width(); ++x) {
      const int c = covered.at(x, y);
      if (covered.at(x - 1, y) != c || covered.at(x + 1, y) != c || covered.at(x, y - 1) != c ||
          covered.at(x, y + 1) != c)
        continue;  // silhouette
      const float alpha = renderer.combined().at(x, y).a;
      if (c) {
        ++inside;
        holes += alpha < 1.0f;
      } else {
        extra += alpha > 0.0f;
      }
    }
  EXPECT_GT(inside, 500);
  EXPECT_EQ(holes, 0);
  EXPECT_EQ(extra, 0);
}

TEST(MotionRenderer, StroboscopicImagesAreInstantRendersAtTheStrobeTimes) {
  const Camera camera = test::camera_at({0, 0, 5}, 48, 36);
  MotionObject square;
  square.tao = test::sample_motion(unit_square(), uniform_sample_times(0.0, 1.0, 11), slide);
  square.shader.ambient = Vec3(1.0);
  MotionEffect strobe;
  strobe.kind = MotionEffectKind::Stroboscopic;
  strobe.time = 1.0;
  strobe.strobe_length = 0.3;  // images earlier than t = 0.7 only (Algorithm 7)
  strobe.strobe_spacing = 0.25;
  square.effects = {strobe};
  MotionRenderer renderer(camera, {square}, {});
  renderer.render();
  int covered = 0;
  for (int y = 0; y < camera.height(); ++y)
    for (int x = 0; x < camera.width(); ++x) {
      const Vec3 q = camera.unproject({x + 0.5, y + 0.5}, 5.0);
      const auto [t0, t1] = covered_times(q);
      bool expected = false;
      for (double instant : {0.0, 0.25, 0.5}) expected |= t0 <= instant && instant <= t1 && t1 > t0;
      if (std::abs(std::abs(q.y) - 0.5) < 1e-6) continue;
      bool boundary = false;
      for (double instant : {0.0, 0.25, 0.5})
        boundary |= std::abs(t0 - instant) < 1e-6 || std::abs(t1 - instant) < 1e-6;
      if (boundary) continue;
      EXPECT_NEAR(renderer.combined().at(x, y).a, expected ? 1.0 : 0.0, 1e-6) << x << ", " << y;
      covered += expected;
    }
  EXPECT_GT(covered, 50);
}

TEST(MotionRenderer, SpeedLineFollowsTheSeedVertexAndFadesWithAge) {
  const Camera camera = test::camera_at({0, 0, 5}, 96, 72);
  MotionObject square;
  square.tao = test::sample_motion(unit_square(), uniform_sample_times(0.0, 1.0, 11), slide);
  square.shader.ambient = Vec3(1.0);
  MotionEffect lines;
  lines.kind = MotionEffectKind::SpeedLines;
  lines.time = 1.0;
  lines.seed_vertices = {0};  // the corner (-0.5, -0.5): its path is the line y = -0.5
  lines.line_width = 0.1;
  lines.line_length = 1.0;
  square.effects = {lines};
  MotionRenderSettings settings;
  settings.trace_time_step = 0.002;
  MotionRenderer renderer(camera, {square}, settings);
  renderer.render();
  int on_line = 0;
  for (int y = 0; y < camera.height(); ++y)
    for (int x = 0; x < camera.width(); ++x) {
      const Vec3 q = camera.unproject({x + 0.5, y + 0.5}, 5.0);
      const double offset = q.y + 0.5;  // distance from the seed's path, inside the square
      const float alpha = renderer.combined().at(x, y).a;
      if (offset < 0.0 || offset >= lines.line_width) {
        EXPECT_EQ(alpha, 0.0f) << x << ", " << y;
        continue;
      }
      // The corner passed x = q.x at t = (q.x + 2.5) / 4; the nearest fragment lies
      // within the trace step of that time.
      const double t_pass = (q.x + 2.5) / 4;
      if (t_pass < 0.0 || t_pass > 1.0) continue;
      const double x_over_w = offset / lines.line_width;
      EXPECT_NEAR(alpha, (1 - x_over_w * x_over_w) * (1.0 - (1.0 - t_pass)), 0.02) << x << ", " << y;
      ++on_line;
    }
  EXPECT_GT(on_line, 10);
}

TEST(MotionRenderer, TimeShiftMovesFastPartsBackInTime) {
  // Uniform speed 4: a shift magnitude of -0.05 shows the square as it was 0.2 earlier.
  const Camera camera = test::camera_at({0, 0, 5}, 48, 36);
  MotionObject shifted, reference;
  shifted.tao = reference.tao =
      test::sample_motion(unit_square(), uniform_sample_times(0.0, 1.0, 11), slide);
  MotionEffect instant;
  instant.time = 0.6;
  instant.time_shift = -0.05;
  shifted.effects = {instant};
  instant.time = 0.4;
  instant.time_shift = 0.0;
  reference.effects = {instant};
  MotionRenderer a(camera, {shifted}, {}), b(camera, {reference}, {});
  a.render();
  b.render();
  int covered = 0;
  for (int y = 0; y < camera.height(); ++y)
    for (int x = 0; x < camera.width(); ++x) {
      const auto [t0, t1] = covered_times(camera.unproject({x + 0.5, y + 0.5}, 5.0));
      if (std::abs(t0 - 0.4) < 1e-9 || std::abs(t1 - 0.4) < 1e-9) continue;  // on the edge
      EXPECT_NEAR(a.combined().at(x, y).a, b.combined().at(x, y).a, 1e-6) << x << ", " << y;
      covered += b.combined().at(x, y).a > 0.5f;
    }
  EXPECT_GT(covered, 20);
}

TEST(MotionRenderer, MotionVectorsAreContinuousSoTimeShiftLeavesNoGaps) {
  // An accelerating square, x offset -2 + 4 t^2 (velocity 8 t), on 21 coarse samples: the
  // velocity of each sample interval jumps by 0.4 at every sample.
  const auto accelerate = [](const Vec3& p, double t) { return p + Vec3(-2 + 4 * t * t, 0, 0); };
  const auto tao = test::sample_motion(unit_square(), uniform_sample_times(0.0, 1.0, 21), accelerate);
  const Camera camera = test::camera_at({0, 0, 5}, 48, 36);
  MotionObject shifted, reference;
  shifted.tao = reference.tao = tao;
  MotionEffect instant;
  // Shifted time t + 0.01 * 8 t = 1.08 t, so the frame at 0.81 shows the sample at t = 0.75,
  // where the interval velocities 5.8 and 6.2 would leave the gap (0.808, 0.812).
  instant.time = 0.81;
  instant.time_shift = -0.01;
  shifted.effects = {instant};
  const double shown = 0.75;
  instant.time = shown;
  instant.time_shift = 0.0;
  reference.effects = {instant};
  MotionRenderSettings settings;
  settings.trace_time_step = 0.01;
  MotionRenderer a(camera, {shifted}, settings), b(camera, {reference}, settings);
  a.render();
  b.render();
  // Away from the first and last sample the central differences of t^2 are exact, and so is
  // their linear interpolation: the motion vector is 8 t all along the trace, with no jumps.
  const Vec2 pixel = camera.project({0.3, 0.1, 0.0}).pixel;
  const std::vector<TraceFragment> trace = a.trace_fragments(pixel);
  ASSERT_GT(trace.size(), 10u);
  for (const TraceFragment& f : trace)
    for (const TracePoint* p : {&f.left, &f.center, &f.right}) {
      EXPECT_NEAR(p->motion.x, 8 * p->time, 1e-9) << "t = " << p->time;
      EXPECT_NEAR(p->motion.y, 0.0, 1e-12);
    }
  // So the shifted frame is the square at exactly one earlier instant: no gaps at the samples.
  const double left = -2 + 4 * shown * shown - 0.5;
  int covered = 0;
  for (int y = 0; y < camera.height(); ++y)
    for (int x = 0; x < camera.width(); ++x) {
      const Vec3 q = camera.unproject({x + 0.5, y + 0.5}, 5.0);
      if (std::abs(q.x - left) < 0.02 || std::abs(q.x - left - 1) < 0.02) continue;  // edges
      EXPECT_NEAR(a.combined().at(x, y).a, b.combined().at(x, y).a, 1e-6) << x << ", " << y;
      covered += b.combined().at(x, y).a > 0.5f;
    }
  EXPECT_GT(covered, 50);
}

TEST(MotionRenderer, DefaultTraceStepIsTheMeanSampleSpacingNotAKinksSpacing) {
  // Adaptive sampling packs samples around a kink: here two samples 1e-9 apart at t = 0.5. The
  // smallest spacing as step would cut the 0.25 the square covers a pixel into 2.5e8
  // fragments; the mean spacing (range / (N_t - 1)) of the sparser TAO keeps a handful.
  const Camera camera = test::camera_at({0, 0, 5}, 48, 36);
  MotionObject kinked, sparse;
  kinked.tao = test::sample_motion(unit_square(), {0.0, 0.25, 0.5, 0.5 + 1e-9, 0.75, 1.0}, slide);
  sparse.tao = test::sample_motion(unit_square(), {0.0, 0.5, 1.0}, [](const Vec3& p, double t) {
    return slide(p, t) + Vec3(0, 0, -1);
  });
  MotionEffect blur;
  blur.kind = MotionEffectKind::MotionBlur;
  blur.time_begin = 0.0;
  blur.time_end = 1.0;
  blur.weights = {1.0, 1.0};
  kinked.effects = {blur};
  kinked.shader.ambient = Vec3(1.0);
  MotionRenderer renderer(camera, {kinked, sparse}, {});
  EXPECT_DOUBLE_EQ(renderer.trace_time_step(), 0.2);  // 1 / 5 for the kinked TAO, 1 / 2 for the other
  renderer.prepare();
  const Vec2 pixel(24.5, 18.5);
  const Vec3 q = camera.unproject(pixel, 5.0);
  const auto [t0, t1] = covered_times(q);
  ASSERT_GT(t1 - t0, 0.1);
  const std::vector<TraceFragment> fragments = renderer.trace_fragments(pixel);
  EXPECT_LT(fragments.size(), 40u);
  // The blur's coverage does not depend on the step: still the fraction of time covered.
  ASSERT_TRUE(renderer.render());
  EXPECT_NEAR(renderer.combined().at(24, 18).a, t1 - t0, 1e-6);
}

// What the renderer must write at pixel (x, y) of a one-ray-per-pixel frame without a
// background: every effect of every object run on all the ray's trace fragments
// (trace_fragments keeps them all, with every surface property), composited. `emitted` counts
// the pixels where each effect (flat index over the objects' stacks) emits.
CoveragePixel pixel_from_all_fragments(const MotionRenderer& renderer, const Camera& camera,
                                       const std::vector<MotionObject>& objects, int x, int y,
                                       std::vector<int>* emitted = nullptr) {
  const Vec2 pixel(x + 0.5, y + 0.5);
  const std::vector<TraceFragment> fragments = renderer.trace_fragments(pixel);
  const Vec3 direction = camera.unproject(pixel, 1.0) - camera.unproject(pixel, 0.0);
  std::vector<CoverageFragment> all;
  size_t flat = 0;
  for (size_t k = 0; k < objects.size(); ++k) {
    const TraceFragment* first = fragments.data();
    while (first != fragments.data() + fragments.size() && first->object != int(k)) ++first;
    const TraceFragment* last = first;
    while (last != fragments.data() + fragments.size() && last->object == int(k)) ++last;
    for (const MotionEffect& e : objects[k].effects) {
      const size_t before = all.size();
      run_motion_effect(e, *objects[k].tao, objects[k].shader, FragmentSpan(first, last), direction, all);
      if (emitted) {
        emitted->resize(std::max(emitted->size(), flat + 1));
        (*emitted)[flat] += all.size() > before;
      }
      ++flat;
    }
  }
  return composite_coverage(all, 1e10);
}

// Renders `objects` and checks every pixel against pixel_from_all_fragments, bit for bit;
// returns the per-effect counts of pixels where it emits.
std::vector<int> expect_frame_from_all_fragments(const Camera& camera,
                                                 const std::vector<MotionObject>& objects,
                                                 const MotionRenderSettings& settings = {}) {
  MotionRenderer renderer(camera, objects, settings);
  EXPECT_TRUE(renderer.render());
  std::vector<int> emitted;
  for (int y = 0; y < camera.height(); ++y)
    for (int x = 0; x < camera.width(); ++x) {
      const CoveragePixel expected = pixel_from_all_fragments(renderer, camera, objects, x, y, &emitted);
      EXPECT_EQ(renderer.combined().at(x, y), expected.rgba) << x << ", " << y;
      EXPECT_EQ(renderer.depth().at(x, y), float(expected.depth)) << x << ", " << y;
    }
  return emitted;
}

TEST(MotionRenderer, SkippingPixelsAndFragmentsNoEffectReadsChangesNoPixel) {
  // The renderer runs speed lines only near the screen paths of their seeds' triangles, and
  // evaluates only fragments some effect reads. Running every effect on every traced fragment
  // (trace_fragments keeps them all) must give the same frame, bit for bit.
  const Camera camera = test::camera_at({0, 0, 6}, 80, 60);
  const test::MeshData ball = test::uv_sphere(8, 12, 0.8);
  MotionObject object;
  object.tao = test::sample_motion(ball, uniform_sample_times(0.0, 1.0, 41), [](const Vec3& p, double t) {
    return test::rotate_y(test::rotate_z(p, 2.0 * t), 3.0 * t) + Vec3(-1.6 + 3.2 * t, 0.3 * t, 0.0);
  });
  object.shader = lit_shader();
  MotionEffect lines;
  lines.kind = MotionEffectKind::SpeedLines;
  lines.time = 0.8;
  lines.time_end = 0.8;
  lines.seed_vertices = {3, 17, 40, 61};
  lines.line_width = 0.06;
  lines.line_length = 0.6;
  MotionEffect instant;
  instant.time = 0.8;
  MotionEffect blur;
  blur.kind = MotionEffectKind::MotionBlur;
  blur.time_begin = 0.5;
  blur.time_end = 0.7;
  blur.weights = {0.5, 1.0, 2.0};
  blur.opacity = 0.5f;
  object.effects = {instant, lines, blur};
  const std::vector<int> emitted = expect_frame_from_all_fragments(camera, {object});
  ASSERT_EQ(emitted.size(), 3u);
  EXPECT_GT(emitted[0], 300);  // instant render
  EXPECT_GT(emitted[1], 20);   // speed lines
  EXPECT_GT(emitted[2], 300);  // blur
}

// Renders `objects` with and without skipping back faces: the number of pixels whose colour
// or depth differ at all, and in `covered` the number the full render covers.
int pixels_changed_by_skipping_back_faces(const Camera& camera, const std::vector<MotionObject>& objects,
                                          int& covered) {
  MotionRenderSettings settings;
  MotionRenderer skipping(camera, objects, settings);
  settings.skip_hidden_back_faces = false;
  MotionRenderer tracing_all(camera, objects, settings);
  EXPECT_TRUE(skipping.render());
  EXPECT_TRUE(tracing_all.render());
  int changed = 0;
  covered = 0;
  for (int y = 0; y < camera.height(); ++y)
    for (int x = 0; x < camera.width(); ++x) {
      const Vec4f a = skipping.combined().at(x, y), b = tracing_all.combined().at(x, y);
      changed += std::memcmp(&a, &b, sizeof a) != 0 ||
                 skipping.depth().at(x, y) != tracing_all.depth().at(x, y);
      covered += b.a > 0.0f;
    }
  return changed;
}

TEST(MotionRenderer, SkippingHiddenBackFacesChangesNoPixel) {
  // The rod of scripts/bench motion (a closed cylinder spinning about an axis near one end,
  // blur plus an instant render), as built and inside out, at the bench's 1280 x 720: the
  // back faces skipped are hidden wherever the trace has no hole, and it has none (before
  // the traces were made hole-free, 8 pixels changed here); skipping a face that some ray
  // sees would change thousands.
  const Camera camera = test::camera_at({0, 0, 10}, 1280, 720);
  for (bool inside_out : {false, true}) {
    MotionObject rod;
    rod.tao = test::spinning_rod(inside_out);
    rod.shader = lit_shader();
    MotionEffect blur;
    blur.kind = MotionEffectKind::MotionBlur;
    blur.time_begin = 0.5;
    blur.time_end = 1.0;
    blur.weights = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
    MotionEffect instant;
    instant.time = 1.0;
    rod.effects = {instant, blur};
    int covered = 0;
    const int changed = pixels_changed_by_skipping_back_faces(camera, {rod}, covered);
    EXPECT_GT(covered, camera.width() * camera.height() / 4);
    EXPECT_EQ(changed, 0) << (inside_out ? "inside out" : "as built");
  }
}

TEST(MotionRenderer, BackFacesAreNotSkippedWhereTheyCanShow) {
  // Where a back face may be the nearest surface, or an effect reads hidden surfaces or the
  // traces' connectivity, every TVE is traced: the frames are the same bit for bit.
  const Camera camera = test::camera_at({0, 0, 5}, 64, 48);
  MotionEffect blur;
  blur.kind = MotionEffectKind::MotionBlur;
  blur.time_begin = 0.0;
  blur.time_end = 1.0;
  blur.weights = {1.0, 1.0};
  const auto drifting = [](const Vec3& p, double t) { return p + Vec3(0.3 * t, 0.1 * t, 0); };
  // The camera inside a closed sphere: every face it sees faces away from it.
  MotionObject around;
  around.tao = test::sample_motion(test::uv_sphere(12, 16, 8.0), uniform_sample_times(0.0, 1.0, 20), drifting);
  around.shader = lit_shader();
  around.effects = {blur};
  // A closed sphere whose effect reads its hidden surfaces too.
  MotionObject seen_through;
  seen_through.tao = test::sample_motion(test::uv_sphere(12, 16, 1.0), uniform_sample_times(0.0, 1.0, 20), drifting);
  seen_through.shader = lit_shader();
  MotionEffect ghost = blur;
  ghost.include_occluded = true;
  ghost.opacity = 0.5f;
  seen_through.effects = {ghost};
  for (const MotionObject& object : {around, seen_through}) {
    int covered = 0;
    EXPECT_EQ(pixels_changed_by_skipping_back_faces(camera, {object}, covered), 0);
    EXPECT_GT(covered, 200);
  }
}

TEST(MotionRenderer, SpeedLinesDoNotDependOnTheTriangleOrder) {
  // The same mesh with its triangles listed in another order (as Blender gives a mesh built
  // twice by the same script) renders the same speed lines, bit for bit. A seed whose nearest
  // trace point is the end point two neighbouring fragments share lies equally close to both,
  // and several seeds emit at the same fragment's depth.
  const Camera camera = test::camera_at({0, 0, 6}, 96, 72);
  const test::MeshData ball = test::uv_sphere(12, 18, 0.8);
  test::MeshData reordered = ball;
  std::reverse(reordered.triangles.begin(), reordered.triangles.end());
  std::rotate(reordered.triangles.begin(), reordered.triangles.begin() + 7, reordered.triangles.end());
  const auto motion = [](const Vec3& p, double t) {
    return test::rotate_y(test::rotate_z(p, 1.5 * t), 4.0 * t) + Vec3(-1.8 + 3.0 * t, 0.2 * t, 0.0);
  };
  MotionEffect lines;
  lines.kind = MotionEffectKind::SpeedLines;
  lines.time = 0.9;
  lines.time_end = 0.9;
  for (int v = 1; v < int(ball.vertices.size()) - 1; v += 3) lines.seed_vertices.push_back(v);
  lines.line_width = 0.05;
  lines.line_length = 0.9;
  const auto render = [&](const test::MeshData& mesh) {
    MotionObject object;
    object.tao = test::sample_motion(mesh, uniform_sample_times(0.0, 1.0, 61), motion);
    object.shader = lit_shader();
    object.effects = {lines};
    MotionRenderer renderer(camera, {object}, {});
    renderer.render();
    return renderer.combined();
  };
  const ImageRGBA listed = render(ball), shuffled = render(reordered);
  int covered = 0, differing = 0;
  for (size_t i = 0; i < listed.pixel_count(); ++i) {
    covered += listed.data()[i].a > 0.0f;
    differing += std::memcmp(&listed.data()[i], &shuffled.data()[i], sizeof(Vec4f)) != 0;
  }
  EXPECT_GT(covered, 200);
  EXPECT_EQ(differing, 0);
}

TEST(MotionRenderer, ResamplingOnlyTheCellsAndFieldsEffectsReadChangesNoPixel) {
  // The renderer resamples only the time cells an active effect reads and evaluates only the
  // surface properties its object's effects read; trace_fragments keeps every cell and
  // property. Stacks with gaps between their effects' times, hidden surfaces, time shift,
  // stroboscopic images, speed lines and two objects that hide each other must give the same
  // frame both ways, bit for bit.
  const Camera camera = test::camera_at({0, 0, 6}, 64, 48);
  const test::MeshData ball = test::uv_sphere(8, 12, 0.7);
  auto textured = std::make_shared<ImageRGBA>(4, 4, Vec4f(0.0f));
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) textured->at(x, y) = Vec4f(float((x + y) % 2), 0.5f, 0.25f * float(y), 1.0f);
  MotionObject spinning;
  spinning.tao = test::sample_motion(ball, uniform_sample_times(0.0, 1.0, 33), [](const Vec3& p, double t) {
    return test::rotate_z(test::rotate_y(p, 5.0 * t), 1.5 * t * t) + Vec3(-1.5 + 3.0 * t, 0.2, 0.0);
  });
  spinning.shader = lit_shader();
  spinning.shader.texture = textured;
  MotionObject box;
  box.tao = test::sample_motion(test::box({-1.2, -0.2, -0.3}, {1.2, 0.2, 0.3}, 2),
                                uniform_sample_times(0.0, 1.0, 21), [](const Vec3& p, double t) {
                                  return test::rotate_z(p, 3.0 * t) + Vec3(0.0, 0.0, 0.5 - t);
                                });
  box.shader = lit_shader();
  MotionEffect early_instant;  // far from the blur's times: a gap of unread cells
  early_instant.time = 0.15;
  MotionEffect blur;
  blur.kind = MotionEffectKind::MotionBlur;
  blur.time_begin = 0.55;
  blur.time_end = 0.9;
  blur.weights = {0.2, 1.5, 0.0, 3.0};
  blur.include_occluded = true;
  MotionEffect lines;
  lines.kind = MotionEffectKind::SpeedLines;
  lines.time = 0.7;
  lines.time_end = 0.7;
  lines.seed_vertices = {5, 20, 33};
  lines.line_width = 0.08;
  lines.line_length = 0.5;
  lines.include_occluded = true;
  MotionEffect shifted_instant;
  shifted_instant.time = 0.6;
  shifted_instant.time_shift = -0.02;
  MotionEffect strobe;
  strobe.kind = MotionEffectKind::Stroboscopic;
  strobe.time = 0.9;
  strobe.strobe_spacing = 0.15;
  strobe.strobe_length = 0.1;
  strobe.strobe_fade_time = 0.7;
  strobe.angle_falloff = 0.5;
  strobe.opacity = 0.6f;
  MotionEffect shifted_strobe = strobe;
  shifted_strobe.time_shift = 0.01;
  shifted_strobe.include_occluded = true;

  spinning.effects = {early_instant, lines, blur};
  box.effects = {blur, early_instant};
  std::vector<int> emitted = expect_frame_from_all_fragments(camera, {spinning, box});
  ASSERT_EQ(emitted.size(), 5u);
  for (size_t e = 0; e < emitted.size(); ++e) EXPECT_GT(emitted[e], e == 1 ? 5 : 30) << "effect " << e;

  spinning.effects = {strobe, early_instant};
  box.effects = {shifted_strobe, shifted_instant};
  MotionRenderSettings fine;
  fine.trace_time_step = 0.0071;
  emitted = expect_frame_from_all_fragments(camera, {spinning, box}, fine);
  ASSERT_EQ(emitted.size(), 4u);
  for (size_t e = 0; e < emitted.size(); ++e) EXPECT_GT(emitted[e], 30) << "effect " << e;
}

TEST(CoverageComposite, AddsCoverageFrontToBackClampedAtOne) {
  std::vector<CoverageFragment> f = {{Vec3f(0, 0, 1), 0.5f, 3.0},
                                     {Vec3f(1, 0, 0), 0.4f, 1.0},
                                     {Vec3f(0, 1, 0), 0.4f, 2.0},
                                     {Vec3f(1, 1, 1), 1.0f, 0.5 + 3.0}};
  const CoveragePixel p = composite_coverage(f, 1e10);
  EXPECT_FLOAT_EQ(p.rgba.a, 1.0f);
  EXPECT_FLOAT_EQ(p.rgba.r, 0.4f);
  EXPECT_FLOAT_EQ(p.rgba.g, 0.4f);
  EXPECT_NEAR(p.rgba.b, 0.2f, 1e-6f);  // the third fragment is cut back to 0.2
  EXPECT_EQ(p.depth, 1.0);
  std::vector<CoverageFragment> none;
  EXPECT_EQ(composite_coverage(none, 1e10).depth, 1e10);
}

TEST(MotionRenderer, SubPixelRaysAverageCoverage) {
  // An edge of the still square through the middle of a pixel: 4 rays, 2 inside.
  const Camera camera = test::camera_at({0, 0, 5}, 40, 30);
  const Vec3 edge = camera.unproject({20.0, 15.5}, 5.0);  // pixel column 20's left side
  test::MeshData still = unit_square();
  MotionObject object;
  object.tao = test::sample_motion(still, {0.0, 1.0}, [&](const Vec3& p, double) {
    return p + Vec3(edge.x + 0.5, 0, 0);  // left side of the square at x = edge.x + 0 ... moved
  });
  MotionEffect instant;
  instant.time = 0.5;
  object.effects = {instant};
  MotionRenderSettings settings;
  settings.rays_per_pixel = 4;
  // The square spans x in [edge.x, edge.x + 1]: pixel 19 lies outside, pixel 20 inside.
  MotionRenderer renderer(camera, {object}, settings);
  renderer.render();
  EXPECT_EQ(renderer.combined().at(19, 15).a, 0.0f);
  EXPECT_EQ(renderer.combined().at(20, 15).a, 1.0f);
  // Shift by half a pixel: the pixel is half covered.
  const Vec3 half = camera.unproject({20.5, 15.5}, 5.0);
  object.tao = test::sample_motion(still, {0.0, 1.0}, [&](const Vec3& p, double) {
    return p + Vec3(half.x + 0.5, 0, 0);
  });
  MotionRenderer shifted(camera, {object}, settings);
  shifted.render();
  EXPECT_FLOAT_EQ(shifted.combined().at(20, 15).a, 0.5f);
}

// render() traces blocks of 4 x 4 pixels (or four pixels' sub-pixel rays) as ray packets;
// render_pixel traces one pixel's rays alone. Both give the same pixels, bit for bit, also
// in the partial blocks at the edges of odd-sized tiles and windows, and with speed lines,
// which only some pixels trace (TaoIntersector's packet test checks rays with different
// interval ranges in one packet).
TEST(MotionRenderer, PacketsOfNeighbouringPixelsGiveThePixelsOfEachAlone) {
  const Camera camera = test::camera_at({0, 0, 6}, 45, 33);
  const test::MeshData mesh = test::uv_sphere(6, 8, 0.7);
  MotionObject object;
  object.tao = test::sample_motion(mesh, uniform_sample_times(0.0, 1.0, 13),
                                   [](const Vec3& p, double t) {
                                     return test::rotate_z(p, 2.0 * t) + Vec3(-1.5 + 3.0 * t, 0.2, 0);
                                   });
  object.shader = lit_shader();
  MotionEffect instant;
  instant.time = 0.9;
  MotionEffect blur;
  blur.kind = MotionEffectKind::MotionBlur;
  blur.time_begin = 0.45;
  blur.time_end = 0.7;
  blur.weights = {1.0, 2.0, 1.5};
  // Speed lines read [0.05, 0.3]: pixels near them trace from 0.05, the others from 0.45.
  MotionEffect lines;
  lines.kind = MotionEffectKind::SpeedLines;
  lines.time = lines.time_end = 0.3;
  lines.seed_vertices = {3, 17, 30};
  lines.line_width = 0.08;
  lines.line_length = 0.25;
  object.effects = {instant, blur, lines};
  for (int rays : {1, 4}) {
    MotionRenderSettings settings;
    settings.rays_per_pixel = rays;
    settings.tile_size = 7;
    MotionRenderer renderer(camera, {object}, settings, PixelRect{2, 3, 41, 27});
    renderer.render();
    int covered = 0;
    for (int y = 3; y < 30; ++y)
      for (int x = 2; x < 43; ++x) {
        const CoveragePixel alone = renderer.render_pixel(x, y);
        ASSERT_EQ(renderer.combined().at(x - 2, y - 3), alone.rgba) << x << ", " << y;
        ASSERT_EQ(renderer.depth().at(x - 2, y - 3), float(alone.depth)) << x << ", " << y;
        covered += alone.rgba.a > 0.0f;
      }
    EXPECT_GT(covered, 100);
  }
}

// Where two fragments of a trace meet at a hit (the exit from one TVE is the entry into the
// next), they hold one and the same point: the trace is continuous, bit for bit, though the two
// TVEs interpolate over different triangles or samples (a hit at a sample time ends one
// interval at r = 1 and starts the next at r = 0, which round differently).
TEST(MotionRenderer, FragmentsMeetingAtAHitShareItsPoint) {
  const Camera camera = test::camera_at({0, 0, 6}, 40, 30);
  MotionObject object;
  const test::MeshData mesh = test::uv_sphere(6, 8, 0.7);
  object.tao = test::sample_motion(mesh, uniform_sample_times(0.0, 1.0, 13),
                                   [](const Vec3& p, double t) {
                                     return test::rotate_z(test::rotate_y(p, 3.0 * t), 2.0 * t) +
                                            Vec3(-1.5 + 3.0 * t, 0.2, 0);
                                   });
  MotionEffect blur;
  blur.kind = MotionEffectKind::MotionBlur;
  blur.time_begin = 0.0;
  blur.time_end = 1.0;
  blur.weights = {1.0, 1.0};
  blur.include_occluded = true;  // every fragment evaluated
  object.effects = {blur};
  MotionRenderer renderer(camera, {object}, {});
  renderer.prepare();
  size_t meetings = 0;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      const std::vector<TraceFragment> fragments = renderer.trace_fragments(Vec2(x + 0.5, y + 0.5));
      for (const TraceFragment& a : fragments)
        for (const TraceFragment& b : fragments) {
          // The same time at (nearly) the same depth: the same hit (triangle hits at one sample
          // time share that time, at other depths).
          if (&a == &b || a.right.time != b.left.time ||
              !(std::abs(a.right.depth - b.left.depth) < 1e-9))
            continue;
          ++meetings;
          ASSERT_EQ(a.right.depth, b.left.depth);
          ASSERT_EQ(a.right.position, b.left.position);
          ASSERT_EQ(a.right.normal, b.left.normal);
          ASSERT_EQ(a.right.uv, b.left.uv);
          ASSERT_EQ(a.right.motion, b.left.motion);
          ASSERT_EQ(a.right.reference, b.left.reference);
        }
    }
  EXPECT_GT(meetings, 2000u);
}

// The trace fragments of a packet of pixels (what Python effects read, a row of a block at a
// time) are those of each pixel traced alone, field for field.
TEST(MotionRenderer, TraceFragmentsOfAPacketAreThoseOfEachPixelAlone) {
  const Camera camera = test::camera_at({0, 0, 6}, 40, 30);
  MotionObject object;
  const test::MeshData mesh = test::uv_sphere(6, 8, 0.7);
  object.tao = test::sample_motion(mesh, uniform_sample_times(0.0, 1.0, 13),
                                   [](const Vec3& p, double t) {
                                     return test::rotate_z(p, 2.0 * t) + Vec3(-1.5 + 3.0 * t, 0.2, 0);
                                   });
  MotionEffect blur;
  blur.kind = MotionEffectKind::MotionBlur;
  blur.time_begin = 0.2;
  blur.time_end = 0.8;
  blur.weights = {1.0, 1.0};
  object.effects = {blur};
  MotionRenderer renderer(camera, {object}, {});
  renderer.prepare();
  size_t fragments = 0;
  for (int y = 0; y < 30; y += 3)
    for (int count = 1; count <= TaoIntersector::kPacketRays; ++count) {
      Vec2 pixels[TaoIntersector::kPacketRays];
      std::vector<TraceFragment> packet[TaoIntersector::kPacketRays];
      std::vector<TraceFragment>* out[TaoIntersector::kPacketRays];
      for (int i = 0; i < count; ++i) {
        pixels[i] = Vec2(count + i + 0.5, y + 0.5);
        out[i] = &packet[i];
      }
      renderer.trace_fragments(pixels, count, out);
      for (int i = 0; i < count; ++i) {
        const std::vector<TraceFragment> alone = renderer.trace_fragments(pixels[i]);
        ASSERT_EQ(packet[i].size(), alone.size());
        for (size_t k = 0; k < alone.size(); ++k) {
          const TraceFragment &a = alone[k], &b = packet[i][k];
          for (const auto& [p, q] : {std::pair(a.left, b.left), std::pair(a.right, b.right),
                                     std::pair(a.center, b.center)}) {
            ASSERT_EQ(p.time, q.time);
            ASSERT_EQ(p.depth, q.depth);
            ASSERT_EQ(p.position, q.position);
            ASSERT_EQ(p.normal, q.normal);
            ASSERT_EQ(p.uv, q.uv);
          }
          ASSERT_EQ(a.visible, b.visible);
          ASSERT_EQ(a.component, b.component);
          ASSERT_EQ(a.triangle, b.triangle);
        }
        fragments += alone.size();
      }
    }
  EXPECT_GT(fragments, 500u);
  constexpr int kTooMany = TaoIntersector::kPacketRays + 1;
  Vec2 too_many[kTooMany];
  std::vector<TraceFragment>* none[kTooMany] = {};
  EXPECT_THROW(renderer.trace_fragments(too_many, kTooMany, none), std::invalid_argument);
}

TEST(MotionRenderer, ReportsProgressAndCancels) {
  const Camera camera = test::camera_at({0, 0, 5}, 64, 64);
  MotionObject square;
  square.tao = test::sample_motion(unit_square(), uniform_sample_times(0.0, 1.0, 11), slide);
  square.effects = {MotionEffect{}};
  MotionRenderSettings settings;
  settings.tile_size = 16;
  MotionRenderer renderer(camera, {square}, settings);
  int calls = 0, last = -1;
  EXPECT_TRUE(renderer.render([&](int done, int total) {
    EXPECT_EQ(total, 16);
    EXPECT_GE(done, last);
    last = done;
    ++calls;
    return true;
  }));
  EXPECT_EQ(last, 16);
  EXPECT_GE(calls, 2);
  MotionRenderer cancelled(camera, {square}, settings);
  EXPECT_FALSE(cancelled.render([](int, int) { return false; }));
}

TEST(MotionRenderer, RejectsBadSettingsAndEffects) {
  const Camera camera = test::camera_at({0, 0, 5}, 16, 16);
  MotionObject square;
  square.tao = test::sample_motion(unit_square(), uniform_sample_times(0.0, 1.0, 3), slide);
  MotionRenderSettings settings;
  settings.rays_per_pixel = 3;
  EXPECT_THROW(MotionRenderer(camera, {square}, settings), std::invalid_argument);
  MotionEffect blur;
  blur.kind = MotionEffectKind::MotionBlur;  // infinite range, no weights
  square.effects = {blur};
  EXPECT_THROW(MotionRenderer(camera, {square}, {}), std::invalid_argument);
  MotionEffect lines;
  lines.kind = MotionEffectKind::SpeedLines;
  lines.seed_vertices = {7};
  square.effects = {lines};
  EXPECT_THROW(MotionRenderer(camera, {square}, {}), std::invalid_argument);
  MotionObject empty;
  EXPECT_THROW(MotionRenderer(camera, {empty}, {}), std::invalid_argument);
  EXPECT_THROW(parse_motion_effect_kind("BLUR"), std::invalid_argument);
}

}  // namespace
}  // namespace impasto
