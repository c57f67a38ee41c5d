#include "canvas/sculpted_canvas.h"

#include "test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>

namespace impasto {
namespace {

std::shared_ptr<const ProxySignedDistance> cube_proxy() {
  return std::make_shared<const ProxySignedDistance>(test::cube_mesh().mesh());
}
std::shared_ptr<const ProxySignedDistance> sphere_proxy() {
  return std::make_shared<const ProxySignedDistance>(test::geodesic_sphere(16, 1.0, 0.05).mesh());
}

// A straight sculpt stroke across the top face of the cube (z = 1).
SculptStroke top_face_stroke(double radius, double strength, bool outward, double z = 1.0) {
  SculptStroke s;
  for (int i = 0; i <= 6; ++i) s.points.push_back(Vec3(-0.3 + 0.1 * i, 0.05 * i * i * 0.1, z));
  s.radius = radius;
  s.strength = strength;
  s.outward = outward;
  return s;
}

TEST(WyvillContribution, IsOneAtTheCentreZeroAtTheRadiusAndSmooth) {
  EXPECT_EQ(wyvill_contribution(0.0, 0.5), 1.0);
  EXPECT_EQ(wyvill_contribution(0.5, 0.5), 0.0);
  EXPECT_EQ(wyvill_contribution(0.7, 0.5), 0.0);
  EXPECT_NEAR(wyvill_contribution(0.25, 0.5), 0.5, 1e-15);
  for (double r = 0.01; r < 0.5; r += 0.037) {
    const double h = 1e-7;
    EXPECT_NEAR(wyvill_contribution_derivative(r, 0.5),
                (wyvill_contribution(r + h, 0.5) - wyvill_contribution(r - h, 0.5)) / (2 * h), 1e-6);
  }
  // |C'| peaks at r = R/2 with 3 / (2R): the Lipschitz constant of §3.4.1.
  EXPECT_NEAR(wyvill_contribution_derivative(0.25, 0.5), -3.0 / (2.0 * 0.5), 1e-15);
}

TEST(SculptedCanvas, RejectsBadStrokes) {
  SculptedCanvas canvas(cube_proxy());
  SculptStroke none;
  none.points.clear();
  EXPECT_THROW(canvas.add_sculpt_stroke(none), std::invalid_argument);
  EXPECT_THROW(canvas.add_sculpt_stroke(top_face_stroke(0.0, 0.5, true)), std::invalid_argument);
  EXPECT_THROW(canvas.add_sculpt_stroke(top_face_stroke(0.2, 1.0, true)), std::invalid_argument);
  EXPECT_THROW(canvas.add_sculpt_stroke(top_face_stroke(0.2, -0.1, true)), std::invalid_argument);
  SculptStroke nan = top_face_stroke(0.2, 0.5, true);
  nan.points[2].x = std::nan("");
  EXPECT_THROW(canvas.add_sculpt_stroke(nan), std::invalid_argument);
  EXPECT_EQ(canvas.sculpt_stroke_count(), 0);
  EXPECT_THROW(SculptedCanvas(nullptr), std::invalid_argument);
}

// The height of the zero level set above (x, y) on the cube's top face, by sphere tracing
// down the normal.
double surface_height(const CanvasField& field, double x, double y) {
  const std::optional<double> t = sphere_trace(field, Vec3(x, y, 2.0), Vec3(0.0, 0.0, -1.0), 0.0,
                                               0.0, 2.0, 1e-9, 10000);
  EXPECT_TRUE(t.has_value());
  return 2.0 - t.value_or(0.0);
}

TEST(SculptedCanvas, OutwardAndInwardStrokesMoveTheSurfaceByStrengthTimesRadius) {
  const double radius = 0.2;
  for (double strength : {0.2, 0.5, 0.8}) {
    SculptedCanvas out(cube_proxy());
    out.add_sculpt_stroke(top_face_stroke(radius, strength, true));
    EXPECT_GT(out.magnitudes(0)[3], 0.0);
    // Above every stroke point, the zero level set is at d R: exactly, since the face is flat.
    for (const Vec3& p : top_face_stroke(radius, strength, true).points)
      EXPECT_NEAR(surface_height(out, p.x, p.y), 1.0 + strength * radius, 1e-7);
    // Beyond R from the stroke the surface has not moved.
    EXPECT_NEAR(surface_height(out, 0.0, 0.6), 1.0, 1e-7);

    SculptedCanvas in(cube_proxy());
    in.add_sculpt_stroke(top_face_stroke(radius, strength, false));
    EXPECT_LT(in.magnitudes(0)[3], 0.0);
    for (const Vec3& p : top_face_stroke(radius, strength, false).points) {
      const std::optional<double> t = sphere_trace(in, Vec3(p.x, p.y, 0.0), Vec3(0.0, 0.0, 1.0),
                                                   0.0, 0.0, 2.0, 1e-9, 10000);
      ASSERT_TRUE(t.has_value());
      EXPECT_NEAR(*t, 1.0 - strength * radius, 1e-7);
    }
  }
}

TEST(SculptedCanvas, AStrokeOnASculptedSurfaceAddsAnotherStrengthTimesRadius) {
  // K is measured on the field as sculpted so far (§3.4): a second stroke on top of the first
  // lifts the surface by another d R, not by the first stroke's K.
  SculptedCanvas canvas(cube_proxy());
  canvas.add_sculpt_stroke(top_face_stroke(0.2, 0.5, true));
  canvas.add_sculpt_stroke(top_face_stroke(0.2, 0.5, true, 1.1));
  EXPECT_NEAR(surface_height(canvas, 0.0, 0.045), 1.2, 1e-6);
}

TEST(SculptedCanvas, OutwardStrokeOnACurvedProxyMovesTheSurfaceByAboutStrengthTimesRadius) {
  SculptedCanvas canvas(sphere_proxy());
  // A stroke along a meridian on the surface.
  SculptStroke stroke;
  for (int i = 0; i < 8; ++i) {
    const Vec3 d = glm::normalize(Vec3(std::cos(0.05 * i), 0.0, std::sin(0.05 * i)));
    const std::optional<double> t = sphere_trace(canvas, 3.0 * d, -d, 0.0, 0.0, 3.0, 1e-10);
    ASSERT_TRUE(t);
    stroke.points.push_back((3.0 - *t) * d);
  }
  stroke.radius = 0.15;
  stroke.strength = 0.5;
  canvas.add_sculpt_stroke(stroke);
  for (const Vec3& p : stroke.points) {
    const Vec3 n = canvas.proxy().closest_point(p).pseudonormal;
    const std::optional<double> t = sphere_trace(canvas, p + 0.5 * n, -n, 0.0, 0.0, 1.0, 1e-10, 10000);
    ASSERT_TRUE(t);
    EXPECT_NEAR(0.5 - *t, stroke.strength * stroke.radius, 0.1 * stroke.strength * stroke.radius);
  }
}

TEST(SculptedCanvas, GradientMatchesFiniteDifferences) {
  SculptedCanvas canvas(cube_proxy());
  canvas.add_sculpt_stroke(top_face_stroke(0.3, 0.6, true));
  SculptStroke second = top_face_stroke(0.25, 0.4, false);
  for (Vec3& p : second.points) p = Vec3(p.y - 0.2, p.x, 1.0);  // crosses the first
  canvas.add_sculpt_stroke(second);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const double h = 1e-6;
  int checked = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec3 p(u(rng), u(rng), 1.0 + 0.6 * u(rng));
    if (std::abs(p.z - 1.0) < 1e-3 || p.z < 0.7) continue;  // f_proxy's kink, its medial axis
    const FieldSample s = canvas.sample(p);
    for (int axis = 0; axis < 3; ++axis) {
      Vec3 a = p, b = p;
      a[axis] -= h, b[axis] += h;
      EXPECT_NEAR(s.gradient[axis], (canvas.value(b) - canvas.value(a)) / (2.0 * h), 1e-5)
          << "axis " << axis << " at " << p.x << " " << p.y << " " << p.z;
    }
    ++checked;
  }
  EXPECT_GT(checked, 150);
}

TEST(SculptedCanvas, LipschitzBoundHoldsOnRandomPairs) {
  SculptedCanvas canvas(sphere_proxy());
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int j = 0; j < 6; ++j) {
    SculptStroke stroke;
    Vec3 d = glm::normalize(Vec3(n(rng), n(rng), n(rng)));
    const Vec3 heading = glm::normalize(glm::cross(d, Vec3(n(rng), n(rng), n(rng))));
    for (int i = 0; i < 5; ++i) stroke.points.push_back(d), d = glm::normalize(d + 0.05 * heading);
    stroke.radius = 0.1 + 0.05 * j;
    stroke.strength = 0.15 * j;
    stroke.outward = j % 2 == 0;
    canvas.add_sculpt_stroke(stroke);
  }
  const double lipschitz = canvas.lipschitz_bound();
  EXPECT_GT(lipschitz, 1.0);
  std::uniform_real_distribution<double> u(-1.3, 1.3);
  for (int i = 0; i < 3000; ++i) {
    const Vec3 a(u(rng), u(rng), u(rng));
    const double scale = i % 3 == 0 ? 1.0 : (i % 3 == 1 ? 0.05 : 1e-3);
    const Vec3 b = a + scale * Vec3(n(rng), n(rng), n(rng));
    EXPECT_LE(std::abs(canvas.value(a) - canvas.value(b)), lipschitz * glm::length(a - b) * (1.0 + 1e-9));
  }
}

TEST(SculptedCanvas, LevelSetClearanceIsABallTheLevelSetDoesNotEnter) {
  // Many strong strokes make the global bound L large; away from them the clearance of
  // §3.4.1 is the proxy's |f - l|, but never a ball that reaches the level set.
  SculptedCanvas canvas(sphere_proxy());
  std::mt19937 rng(6);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int j = 0; j < 20; ++j) {
    SculptStroke stroke;
    const Vec3 d = glm::normalize(Vec3(n(rng), n(rng), std::abs(n(rng))));
    stroke.points = {d, glm::normalize(d + Vec3(0.05, 0.0, 0.0))};
    stroke.radius = 0.1;
    stroke.strength = 0.9;
    canvas.add_sculpt_stroke(stroke);
  }
  EXPECT_GT(canvas.lipschitz_bound(), 5.0);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  int larger = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec3 x(u(rng), u(rng), u(rng));
    for (double level : {0.0, 0.05}) {
      const double f = canvas.value(x);
      const double clearance = canvas.level_set_clearance(x, f, level);
      EXPECT_GE(clearance, std::abs(f - level) / canvas.lipschitz_bound() * (1.0 - 1e-12));
      if (clearance > 1.5 * std::abs(f - level) / canvas.lipschitz_bound()) ++larger;
      for (int k = 0; k < 20; ++k) {
        const Vec3 y = x + clearance * std::cbrt(std::uniform_real_distribution<double>(0.0, 1.0)(rng)) *
                               glm::normalize(Vec3(n(rng), n(rng), n(rng)));
        EXPECT_EQ(canvas.value(y) > level, f > level);
      }
    }
  }
  EXPECT_GT(larger, 100);
  // Sphere tracing from far away gets there in far fewer steps than L alone would allow.
  const std::optional<double> t = sphere_trace(canvas, Vec3(0.0, 0.0, -4.0), Vec3(0.0, 0.0, 1.0), 0.0,
                                               0.0, 10.0, 1e-9, 60);
  ASSERT_TRUE(t);
  EXPECT_NEAR(canvas.value(Vec3(0.0, 0.0, -4.0 + *t)), 0.0, 1e-9);
}

TEST(SculptedCanvas, DisplayVerticesLieOnTheSculptedZeroLevelSet) {
  SculptedCanvas canvas(sphere_proxy());
  SculptStroke stroke;
  for (int i = 0; i < 6; ++i) stroke.points.push_back(glm::normalize(Vec3(1.0, 0.06 * i, 0.0)));
  stroke.radius = 0.2;
  stroke.strength = 0.6;
  canvas.add_sculpt_stroke(stroke);
  SculptStroke dent = stroke;
  for (Vec3& p : dent.points) p = Vec3(-p.x, p.y, p.z);
  dent.outward = false;
  canvas.add_sculpt_stroke(dent);

  const std::vector<Vec3>& original = canvas.proxy().mesh().vertices();
  const std::vector<Vec3> display = canvas.display_vertices(1e-9);
  ASSERT_EQ(display.size(), original.size());
  int moved_out = 0, moved_in = 0;
  for (size_t v = 0; v < original.size(); ++v) {
    const Vec3 n = canvas.proxy().vertex_normals()[v];
    const double along = glm::dot(display[v] - original[v], n);
    EXPECT_NEAR(glm::length(display[v] - original[v]), std::abs(along), 1e-12);  // along n
    if (display[v] == original[v]) continue;
    EXPECT_NEAR(canvas.value(display[v]), 0.0, 1e-8);
    (along > 0.0 ? moved_out : moved_in)++;
    EXPECT_EQ(along > 0.0, original[v].x > 0.0);
  }
  EXPECT_GT(moved_out, 10);
  EXPECT_GT(moved_in, 10);
}

TEST(SculptedCanvas, SphereTraceHitsTheSculptedLevelSet) {
  SculptedCanvas canvas(cube_proxy());
  canvas.add_sculpt_stroke(top_face_stroke(0.3, 0.7, true));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  for (int i = 0; i < 50; ++i) {
    const Vec3 origin(u(rng), u(rng), 3.0);
    const Vec3 direction = glm::normalize(Vec3(u(rng), u(rng), -3.0));
    for (double level : {0.0, 0.05}) {
      const std::optional<double> t = sphere_trace(canvas, origin, direction, level, 0.0, 5.0, 1e-8, 10000);
      ASSERT_TRUE(t);
      EXPECT_NEAR(canvas.value(origin + *t * direction), level, 1e-8);
      for (double s = 0.0; s < *t; s += 0.005) EXPECT_GT(canvas.value(origin + s * direction), level - 1e-8);
    }
  }
}

}  // namespace
}  // namespace impasto
