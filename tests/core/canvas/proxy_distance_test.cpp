#include "canvas/proxy_distance.h"

#include "reference_distance.h"
#include "test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace impasto {
namespace {

using test::MeshArrays;

// Random points in the mesh's bounding box grown by half its size, and as many within 0.05
// of the surface (a random point of a random triangle moved off it).
std::vector<Vec3> points_around(const ProxyMesh& mesh, std::mt19937& rng, int count) {
  Vec3 lo(1e300), hi(-1e300);
  for (const Vec3& v : mesh.vertices()) lo = glm::min(lo, v), hi = glm::max(hi, v);
  const Vec3 margin = 0.5 * (hi - lo);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Vec3> points;
  for (int i = 0; i < count; ++i)
    points.push_back(lo - margin + (hi - lo + 2.0 * margin) * Vec3(u(rng), u(rng), u(rng)));
  for (int i = 0; i < count; ++i) {
    const ProxyTriangle& t = mesh.triangles()[rng() % mesh.triangles().size()];
    double a = u(rng), b = u(rng);
    if (a + b > 1.0) a = 1.0 - a, b = 1.0 - b;
    const Vec3 on = mesh.vertices()[size_t(t[0])] +
                    a * (mesh.vertices()[size_t(t[1])] - mesh.vertices()[size_t(t[0])]) +
                    b * (mesh.vertices()[size_t(t[2])] - mesh.vertices()[size_t(t[0])]);
    points.push_back(on + 0.05 * u(rng) * glm::normalize(Vec3(n(rng), n(rng), n(rng))));
  }
  return points;
}

// |f| is the brute-force distance; the sign says inside exactly where the exact winding
// number does (away from the surface, where the sign is decided).
void expect_matches_brute_force(const MeshArrays& arrays, ClosestPointMethod method, unsigned seed) {
  const ProxyMesh mesh = arrays.mesh();
  const ProxySignedDistance proxy(mesh, method);
  std::mt19937 rng(seed);
  int signs_checked = 0;
  for (const Vec3& p : points_around(mesh, rng, 400)) {
    Vec3 reference_closest;
    const double reference = test::brute_force_distance(mesh, p, &reference_closest);
    const FieldSample s = proxy.sample(p);
    ASSERT_NEAR(std::abs(s.value), reference, 1e-9) << "at " << p.x << " " << p.y << " " << p.z;
    const ClosestPoint c = proxy.closest_point(p);
    EXPECT_NEAR(c.distance, reference, 1e-9);
    EXPECT_NEAR(glm::length(c.point - p), reference, 1e-9);
    EXPECT_NEAR(glm::length(s.gradient), 1.0, 1e-9);
    if (reference > 1e-6) {
      const bool inside = test::brute_force_winding_number(mesh, p) > 0.5;
      EXPECT_EQ(s.value < 0.0, inside) << "at " << p.x << " " << p.y << " " << p.z << " f " << s.value;
      ++signs_checked;
    }
  }
  EXPECT_GT(signs_checked, 700);
}

TEST(ProxySignedDistance, MatchesBruteForceOnCubeSphereAndConcaveShape) {
  for (ClosestPointMethod method : {ClosestPointMethod::Bvh, ClosestPointMethod::EmbreePointQuery}) {
    expect_matches_brute_force(test::cube_mesh(), method, 1);
    expect_matches_brute_force(test::geodesic_sphere(6, 1.0, 0.1), method, 2);
    expect_matches_brute_force(test::l_shape_mesh(), method, 3);
  }
}

TEST(ProxySignedDistance, CubeValuesAreTheAnalyticSignedDistance) {
  const ProxySignedDistance proxy(test::cube_mesh().mesh());
  EXPECT_NEAR(proxy.value(Vec3(0.0)), -1.0, 1e-12);
  EXPECT_NEAR(proxy.value(Vec3(0.5, 0.2, -0.1)), -0.5, 1e-12);
  EXPECT_NEAR(proxy.value(Vec3(3.0, 0.0, 0.0)), 2.0, 1e-12);
  EXPECT_NEAR(proxy.value(Vec3(2.0, 2.0, 2.0)), std::sqrt(3.0), 1e-12);  // a vertex region
  EXPECT_NEAR(proxy.value(Vec3(2.0, 2.0, 0.0)), std::sqrt(2.0), 1e-12);  // an edge region
  const FieldSample edge = proxy.sample(Vec3(2.0, 2.0, 0.0));
  EXPECT_NEAR(edge.gradient.x, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(edge.gradient.y, std::sqrt(0.5), 1e-12);
  EXPECT_EQ(proxy.closest_point(Vec3(2.0, 2.0, 0.0)).feature, TriangleFeature::Edge);
  EXPECT_EQ(proxy.closest_point(Vec3(2.0, 2.0, 2.0)).feature, TriangleFeature::Vertex);
  EXPECT_EQ(proxy.closest_point(Vec3(0.2, 0.3, 5.0)).feature, TriangleFeature::Face);
}

TEST(ProxySignedDistance, GradientMatchesFiniteDifferencesAwayFromTheMedialAxis) {
  for (const MeshArrays& arrays : {test::geodesic_sphere(8, 1.0, 0.1), test::l_shape_mesh()}) {
    const ProxyMesh mesh = arrays.mesh();
    const ProxySignedDistance proxy(mesh);
    std::mt19937 rng(4);
    int checked = 0;
    const double h = 1e-6;
    for (const Vec3& p : points_around(mesh, rng, 200)) {
      // Away from the medial axis: the closest points of p ± 1e-3 along each axis stay close
      // to that of p (brute force), so f is smooth over the finite-difference stencil.
      Vec3 c(0.0);
      if (test::brute_force_distance(mesh, p, &c) < 1e-3) continue;
      bool smooth = true;
      for (int axis = 0; axis < 3 && smooth; ++axis)
        for (double side : {-1.0, 1.0}) {
          Vec3 q = p, cq(0.0);
          q[axis] += side * 1e-3;
          test::brute_force_distance(mesh, q, &cq);
          smooth = smooth && glm::length(cq - c) < 1e-2;
        }
      if (!smooth) continue;
      const FieldSample s = proxy.sample(p);
      for (int axis = 0; axis < 3; ++axis) {
        Vec3 a = p, b = p;
        a[axis] -= h, b[axis] += h;
        EXPECT_NEAR(s.gradient[axis], (proxy.value(b) - proxy.value(a)) / (2.0 * h), 1e-5);
      }
      ++checked;
    }
    EXPECT_GT(checked, 200);
  }
}

TEST(ProxySignedDistance, OnTheSurfaceValueIsZeroAndGradientThePseudonormal) {
  const ProxySignedDistance proxy(test::cube_mesh().mesh());
  for (const Vec3& p : {Vec3(1.0, 0.2, 0.3), Vec3(1.0, 1.0, 0.0), Vec3(1.0, 1.0, 1.0)}) {
    const FieldSample s = proxy.sample(p);
    EXPECT_EQ(s.value, 0.0);
    EXPECT_NEAR(glm::length(s.gradient), 1.0, 1e-12);
    EXPECT_GT(s.gradient.x, 0.5);  // outward: x = 1 face, edge and corner pseudonormals
  }
  EXPECT_NEAR(proxy.sample(Vec3(1.0, 1.0, 0.0)).gradient.y, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(proxy.sample(Vec3(1.0, 1.0, 1.0)).gradient.z, std::sqrt(1.0 / 3.0), 1e-12);
}

TEST(ProxySignedDistance, InwardNormalsAreTurnedAround) {
  MeshArrays inverted = test::cube_mesh();
  for (ProxyTriangle& t : inverted.triangles) std::swap(t[1], t[2]);
  const ProxySignedDistance proxy(inverted.mesh());
  EXPECT_LT(proxy.topology().signed_volume, 0.0);
  EXPECT_FALSE(proxy.sign_from_winding_number());
  EXPECT_NEAR(proxy.value(Vec3(0.0)), -1.0, 1e-12);
  EXPECT_NEAR(proxy.value(Vec3(0.0, 0.0, 2.5)), 1.5, 1e-12);
  EXPECT_GT(proxy.sample(Vec3(0.0, 0.0, 1.0)).gradient.z, 0.99);
}

TEST(ProxySignedDistance, OpenMeshTakesItsSignFromTheWindingNumber) {
  MeshArrays open = test::cube_mesh();
  // Remove the top face (z = 1): quad {4, 5, 7, 6}, triangles 2 and 3.
  open.triangles.erase(open.triangles.begin() + 2, open.triangles.begin() + 4);
  const ProxyMesh mesh = open.mesh();
  EXPECT_FALSE(mesh.topology().closed_manifold());
  EXPECT_EQ(mesh.topology().boundary_edges, 4);
  const ProxySignedDistance proxy(mesh);
  EXPECT_TRUE(proxy.sign_from_winding_number());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  int inside = 0, outside = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    if (p.z > 0.3) continue;  // away from the hole
    const Vec3 a = glm::abs(p);
    const double box = std::max({a.x, a.y, a.z});
    if (std::abs(box - 1.0) < 0.02) continue;
    const FieldSample s = proxy.sample(p);
    EXPECT_NEAR(std::abs(s.value), test::brute_force_distance(mesh, p), 1e-9);
    EXPECT_EQ(s.value < 0.0, box < 1.0) << p.x << " " << p.y << " " << p.z;
    (box < 1.0 ? inside : outside)++;
  }
  EXPECT_GT(inside, 50);
  EXPECT_GT(outside, 500);
}

TEST(ProxySignedDistance, WindingNumberMatchesTheExactSum) {
  MeshArrays open = test::geodesic_sphere(10, 1.0, 0.1);
  open.triangles.resize(open.triangles.size() - 150);  // a hole
  for (const MeshArrays& arrays : {test::geodesic_sphere(10, 1.0, 0.1), open}) {
    const ProxyMesh mesh = arrays.mesh();
    const ProxySignedDistance proxy(mesh);
    std::mt19937 rng(6);
    for (const Vec3& p : points_around(mesh, rng, 100))
      EXPECT_NEAR(proxy.winding_number(p), test::brute_force_winding_number(mesh, p), 0.02);
  }
}

TEST(ProxySignedDistance, ZeroAreaTrianglesGiveFiniteCorrectValues) {
  // A cube whose triangle (0, 3, 1) is split at the midpoint m of its side (0, 1), with a
  // sliver (0, m, 1)... closing the T-junction: still a closed manifold, with one zero-area
  // triangle, plus a separate degenerate triangle far away (a repeated vertex).
  MeshArrays m = test::cube_mesh();
  const int32_t mid = int32_t(m.vertices.size());
  m.vertices.push_back(0.5 * (m.vertices[0] + m.vertices[1]));
  // Triangle 1 is (0, 3, 1) (quad {0, 2, 3, 1}); its side 1 -> 0 gets the midpoint.
  ASSERT_EQ(m.triangles[1], (ProxyTriangle{0, 3, 1}));
  m.triangles[1] = {0, 3, mid};
  m.triangles.push_back({mid, 3, 1});
  m.triangles.push_back({0, mid, 1});  // zero area, on the side (0, 1)
  const ProxyMesh mesh = m.mesh();
  EXPECT_EQ(mesh.topology().degenerate_triangles, 1);
  EXPECT_TRUE(mesh.topology().closed_manifold());
  const ProxySignedDistance proxy(mesh);
  std::mt19937 rng(7);
  for (const Vec3& p : points_around(mesh, rng, 300)) {
    const FieldSample s = proxy.sample(p);
    ASSERT_TRUE(std::isfinite(s.value) && std::isfinite(s.gradient.x) && std::isfinite(s.gradient.y) &&
                std::isfinite(s.gradient.z));
    EXPECT_NEAR(std::abs(s.value), test::brute_force_distance(mesh, p), 1e-9);
    const Vec3 a = glm::abs(p);
    const double box = std::max({a.x, a.y, a.z});
    if (std::abs(box - 1.0) > 1e-6) {
      EXPECT_EQ(s.value < 0.0, box < 1.0);
    }
  }
  // Points right next to the sliver's side.
  for (const Vec3& p : {Vec3(-0.5, -1.2, -1.2), Vec3(-0.5, -0.9, -0.95), Vec3(0.3, -1.0 - 1e-3, -1.0 - 1e-3)}) {
    const double box = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    EXPECT_EQ(proxy.value(p) < 0.0, box < 1.0);
  }

  MeshArrays loose = test::cube_mesh();
  loose.vertices.push_back(Vec3(5.0, 0.0, 0.0));
  loose.triangles.push_back({8, 8, 8});  // a single point
  const ProxySignedDistance with_point(loose.mesh());
  EXPECT_NEAR(with_point.value(Vec3(5.0, 0.0, 0.5)), 0.5, 1e-12);
  EXPECT_TRUE(std::isfinite(with_point.sample(Vec3(5.0, 0.0, 0.0)).gradient.x));
}

TEST(ProxySignedDistance, SingleTriangleAndManyPointsAtOnce) {
  const ProxyMesh triangle({Vec3(0.0), Vec3(1.0, 0.0, 0.0), Vec3(0.0, 1.0, 0.0)}, {{0, 1, 2}});
  const ProxySignedDistance proxy(triangle);
  EXPECT_NEAR(std::abs(proxy.value(Vec3(0.2, 0.2, -0.7))), 0.7, 1e-12);
  const ProxySignedDistance sphere(test::geodesic_sphere(12, 1.0, 0.05).mesh());
  std::mt19937 rng(8);
  const std::vector<Vec3> points = points_around(sphere.mesh(), rng, 3000);
  std::vector<FieldSample> many(points.size());
  sphere.sample_many(points.data(), points.size(), many.data());
  for (size_t i = 0; i < points.size(); ++i) {
    const FieldSample one = sphere.sample(points[i]);
    EXPECT_EQ(many[i].value, one.value);
    EXPECT_EQ(many[i].gradient, one.gradient);
  }
}

TEST(CanvasField, SphereTraceStopsOnTheLevelSetWithoutCrossingIt) {
  const ProxySignedDistance proxy(test::geodesic_sphere(10, 1.0, 0.1).mesh());
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  int hits = 0;
  for (int i = 0; i < 200; ++i) {
    const Vec3 origin = 3.0 * glm::normalize(Vec3(n(rng), n(rng), n(rng)));
    const Vec3 direction = glm::normalize(-origin + 0.5 * Vec3(n(rng), n(rng), n(rng)));
    for (double level : {0.0, 0.1}) {
      const std::optional<double> t = sphere_trace(proxy, origin, direction, level, 0.0, 10.0, 1e-7);
      if (!t) continue;
      ++hits;
      EXPECT_NEAR(proxy.value(origin + *t * direction), level, 1e-7);
      for (double s = 0.0; s < *t; s += 0.01) EXPECT_GT(proxy.value(origin + s * direction), level - 1e-7);
    }
  }
  EXPECT_GT(hits, 200);
}

}  // namespace
}  // namespace impasto
