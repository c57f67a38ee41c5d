#include "embedding/embedding_initialization.h"

#include "../canvas/test_meshes.h"
#include "../test_util.h"
#include "canvas/proxy_distance.h"
#include "canvas/sculpted_canvas.h"
#include "embedding/analytic_fields.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>

namespace impasto {
namespace {

LevelTrace hit_at(double t) {
  LevelTrace trace;
  trace.hit = true;
  trace.t = trace.closest_t = t;
  return trace;
}
LevelTrace miss_closest_at(double t) {
  LevelTrace trace;
  trace.t = trace.closest_t = t;
  trace.closest_distance = 0.5;
  return trace;
}

TEST(LevelTraceInit, FindsTheFirstIntersectionAlongTheRay) {
  const SphereField sphere(Vec3(0.0), 1.0);
  const Camera camera = test::camera_at(Vec3(0, 0, 5), 320, 240);
  const ViewRay centre = view_ray(camera, {160.0, 120.0});
  for (double level : {0.0, 0.5, -0.5}) {
    const LevelTrace trace = trace_to_level(sphere, centre, level, {});
    ASSERT_TRUE(trace.hit);
    EXPECT_NEAR(trace.t, 5.0 - (1.0 + level), 1e-6);  // the near side, not the far one
  }
  // From inside a sphere of radius 3, the ray meets it once, ahead.
  const SphereField big(Vec3(0.0), 3.0);
  const Camera inside = test::camera_at(Vec3(0, 0, 1), 320, 240);
  const LevelTrace trace = trace_to_level(big, view_ray(inside, {160.0, 120.0}), 0.0, {});
  ASSERT_TRUE(trace.hit);
  EXPECT_NEAR(trace.t, 4.0, 1e-6);
  // A ray past the sphere misses; its closest approach is where it passes the centre's depth.
  const ViewRay past = view_ray(camera, {5.0, 120.0});
  const LevelTrace miss = trace_to_level(sphere, past, 0.0, {});
  EXPECT_FALSE(miss.hit);
  const double perpendicular = glm::dot(Vec3(0.0) - past.origin, past.direction);
  EXPECT_NEAR(miss.closest_t, perpendicular, 0.2);
  EXPECT_NEAR(miss.closest_distance, glm::length(past.at(perpendicular)) - 1.0, 1e-2);
}

// The first t > 0 where origin + t d crosses a triangle of `mesh` (Möller-Trumbore over all of
// them), or infinity.
double first_mesh_crossing(const ProxyMesh& mesh, const Vec3& origin, const Vec3& d) {
  double first = INFINITY;
  for (const ProxyTriangle& tri : mesh.triangles()) {
    const Vec3 a = mesh.vertices()[size_t(tri[0])], b = mesh.vertices()[size_t(tri[1])],
               c = mesh.vertices()[size_t(tri[2])];
    const Vec3 e1 = b - a, e2 = c - a, p = glm::cross(d, e2);
    const double det = glm::dot(e1, p);
    if (std::abs(det) < 1e-14) continue;
    const Vec3 s = origin - a;
    const double u = glm::dot(s, p) / det;
    const Vec3 q = glm::cross(s, e1);
    const double v = glm::dot(d, q) / det;
    const double t = glm::dot(e2, q) / det;
    if (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0) first = std::min(first, t);
  }
  return first;
}

// Rays from the camera's distance onto random points of a unit sphere proxy, meeting it at
// angles whose cosine to the normal is drawn from [cos_low, cos_high].
std::vector<ViewRay> rays_onto_sphere(std::mt19937& rng, int count, double cos_low, double cos_high) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(cos_low, cos_high);
  std::vector<ViewRay> rays;
  for (int i = 0; i < count; ++i) {
    const Vec3 normal = glm::normalize(Vec3(n(rng), n(rng), n(rng)));
    Vec3 tangent = glm::cross(normal, Vec3(n(rng), n(rng), n(rng)));
    tangent = glm::normalize(tangent);
    const double c = u(rng);
    const Vec3 direction = -c * normal + std::sqrt(1.0 - c * c) * tangent;
    rays.push_back({normal - 6.0 * direction, direction, 0.1, 100.0});
  }
  return rays;
}

// A ray meeting the level set at a grazing angle approaches it by a factor 1 - cos θ per
// sphere-tracing step (1 - cos θ / L on a sculpted canvas): at cos θ = 0.1 that took about 130
// steps to reach 1e-6, more than the 96 the initialisation allows, and such points (about one
// in ten on the painted head's skin) fell to the fill rules, off their level.
TEST(LevelTraceInit, GrazingRaysReachAMeshProxyWithinTheStepBudget) {
  const ProxyMesh mesh = test::geodesic_sphere(16).mesh();
  const ProxySignedDistance proxy(mesh);
  std::mt19937 rng(21);
  for (const ViewRay& ray : rays_onto_sphere(rng, 60, 0.06, 0.2)) {
    const double exact = first_mesh_crossing(mesh, ray.origin, ray.direction);
    ASSERT_TRUE(std::isfinite(exact));
    const LevelTrace trace = trace_to_level(proxy, ray, 0.0, {});
    ASSERT_TRUE(trace.hit) << "closest approach " << trace.closest_distance;
    EXPECT_LE(std::abs(proxy.value(ray.at(trace.t))), TraceSettings().tolerance);
    // The first crossing, not a later one: within the tolerance's reach along the ray.
    EXPECT_NEAR(trace.t, exact, 2.0 * TraceSettings().tolerance / 0.06);
  }
}

TEST(LevelTraceInit, SculptedMeshProxyIsReachedWithoutCrossingTheLevelSet) {
  auto proxy = std::make_shared<const ProxySignedDistance>(test::geodesic_sphere(16).mesh());
  SculptedCanvas canvas(proxy);
  // Two strong outward strokes over the pole at +z (Lipschitz bound well above 1).
  for (double radius : {0.3, 0.35}) {
    SculptStroke stroke;
    for (int i = 0; i < 6; ++i) {
      const Vec3 d = glm::normalize(Vec3(0.08 * (i - 2.5), 0.0, 1.0));
      stroke.points.push_back((1.0 - proxy->value(d)) * d);
    }
    stroke.radius = radius;
    stroke.strength = 0.5;
    canvas.add_sculpt_stroke(stroke);
  }
  ASSERT_GT(canvas.lipschitz_bound(), 2.0);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.12, 0.6);
  int hits = 0;
  for (int i = 0; i < 60; ++i) {
    // Onto the bump: towards a point inside it near the pole (so the ray must cross), at
    // angles with cosine 0.12 to 0.6 to +z.
    const Vec3 target(0.1 * n(rng), 0.1 * n(rng), 0.9);
    ASSERT_LT(canvas.value(target), 0.0);
    const double c = u(rng);
    const Vec3 side = glm::normalize(Vec3(n(rng), n(rng), 0.0));
    const Vec3 direction = -c * Vec3(0, 0, 1) + std::sqrt(1.0 - c * c) * side;
    const ViewRay ray{target - 5.0 * direction, direction, 0.1, 100.0};
    for (double level : {0.0, 0.02}) {
      const LevelTrace trace = trace_to_level(canvas, ray, level, {});
      ASSERT_TRUE(trace.hit) << "ray " << i << " level " << level;
      ++hits;
      EXPECT_LE(std::abs(canvas.value(ray.at(trace.t)) - level), TraceSettings().tolerance);
      // Nothing before t is on the other side of the level set.
      for (double t = ray.t_near; t < trace.t - 1e-4; t += 2e-3)
        EXPECT_GT(canvas.value(ray.at(t)), level - 1e-7) << "ray " << i << " at " << t;
    }
  }
  EXPECT_EQ(hits, 120);
}

// The rays of a stroke traced together (each skipping what its predecessors' clearance balls
// cover) find what each traced alone finds: the same hits, at the first crossing. A small
// sphere in front of a large one, strokes across both and off both silhouettes: a ray that
// passes the front sphere's outline must still find the front sphere where it crosses it, and
// the back one behind where it does not.
TEST(LevelTraceInit, StrokeRaysTracedTogetherFindTheSameFirstCrossings) {
  const SphereField front(Vec3(-0.3, 0.1, 1.5), 0.4), back(Vec3(0.3, 0.0, -1.0), 1.2);
  const SphereUnionField field({front, back});
  const Camera camera = test::camera_at(Vec3(0, 0, 5), 320, 240);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long together_queries = 0, alone_queries = 0;
  for (int stroke = 0; stroke < 12; ++stroke) {
    const Vec2 a(320.0 * u(rng), 240.0 * u(rng)), b(320.0 * u(rng), 240.0 * u(rng));
    std::vector<ViewRay> rays;
    for (int i = 0; i < 150; ++i) rays.push_back(view_ray(camera, a + (i / 149.0) * (b - a)));
    for (double level : {0.0, 0.1}) {
      const std::vector<LevelTrace> together = trace_rays_to_level(field, rays, level, {});
      ASSERT_EQ(together.size(), rays.size());
      for (size_t i = 0; i < rays.size(); ++i) {
        const LevelTrace alone = trace_to_level(field, rays[i], level, {});
        together_queries += together[i].queries, alone_queries += alone.queries;
        EXPECT_EQ(together[i].queries, int(together[i].samples.size()));
        // Rays that graze an outline can run out of steps either way; elsewhere the answers
        // agree.
        if (alone.hit && alone.queries < TraceSettings().max_steps / 2) {
          ASSERT_TRUE(together[i].hit) << "stroke " << stroke << " ray " << i;
          // The same crossing (|f - l| <= 1e-6 leaves 1e-5 along a ray at a grazing angle).
          EXPECT_NEAR(together[i].t, alone.t, 1e-3) << "stroke " << stroke << " ray " << i;
        }
        if (together[i].hit) {
          EXPECT_LE(std::abs(field.value(rays[i].at(together[i].t)) - level), TraceSettings().tolerance);
        }
        if (!alone.hit && alone.closest_distance > 1e-2) {
          EXPECT_FALSE(together[i].hit) << "stroke " << stroke << " ray " << i;
          // The closest approach is one the ray's samples saw (near a local minimum of
          // |f - l| along it, not always the global one).
          EXPECT_NEAR(std::abs(field.value(rays[i].at(together[i].closest_t)) - level),
                      together[i].closest_distance, 1e-12);
          EXPECT_EQ(together[i].t, together[i].closest_t);
        }
      }
    }
  }
  EXPECT_LT(together_queries, alone_queries / 2);
}

TEST(LevelTraceInit, MissedRunsCopyOrInterpolateTheirNeighbours) {
  const std::vector<double> arc{0, 1, 2, 3, 5, 6, 7};
  // misses at 0-1 (one hit neighbour: copy), 3-4 (between hits 2 and 5: linear in arc), 6 (copy)
  const std::vector<LevelTrace> traces{miss_closest_at(9), miss_closest_at(9), hit_at(2.0),
                                       miss_closest_at(9), miss_closest_at(9), hit_at(5.0),
                                       miss_closest_at(9)};
  const std::vector<double> t = fill_missed_depths(traces, arc);
  EXPECT_DOUBLE_EQ(t[0], 2.0);
  EXPECT_DOUBLE_EQ(t[1], 2.0);
  EXPECT_DOUBLE_EQ(t[2], 2.0);
  EXPECT_DOUBLE_EQ(t[3], 2.0 + 3.0 * (3.0 - 2.0) / (6.0 - 2.0));
  EXPECT_DOUBLE_EQ(t[4], 2.0 + 3.0 * (5.0 - 2.0) / (6.0 - 2.0));
  EXPECT_DOUBLE_EQ(t[5], 5.0);
  EXPECT_DOUBLE_EQ(t[6], 5.0);
}

TEST(LevelTraceInit, AllMissedTakeTheSmallestClosestApproach) {
  const std::vector<double> t =
      fill_missed_depths({miss_closest_at(4.0), miss_closest_at(3.5), miss_closest_at(4.2)}, {0, 1, 2});
  for (double ti : t) EXPECT_DOUBLE_EQ(ti, 3.5);
  EXPECT_THROW(fill_missed_depths({}, {}), std::invalid_argument);
  EXPECT_THROW(fill_missed_depths({hit_at(1.0)}, {0, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace impasto
