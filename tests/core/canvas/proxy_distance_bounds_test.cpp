// The proxy distance skips the exact point-triangle test of a triangle when a single-precision
// lower bound (its plane and its smallest enclosing disk, proxy_distance.cpp LeafBounds)
// exceeds the best distance so far, and tests the rest lowest bound first. A bound that is not
// below the true distance would skip the closest triangle: these tests build triangles whose
// disks are the hardest to get right (needles, slivers nearly collinear, zero-area triangles,
// obtuse triangles whose circumcentre lies far outside) and compare every answer with brute
// force.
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

// Each triangle (a, b, c) of `m` split into three around a point p near its side ab:
// p = (1 - e) (a + s (b - a)) + e c, so that (a, b, p) is a sliver of relative height e (zero
// for e = 0: a zero-area triangle on the side), (b, c, p) and (c, a, p) obtuse at p. The mesh
// stays a closed manifold.
MeshArrays split_near_sides(const MeshArrays& m, const std::vector<double>& heights) {
  MeshArrays out;
  out.vertices = m.vertices;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const ProxyTriangle& tri = m.triangles[t];
    const Vec3 a = m.vertices[size_t(tri[0])], b = m.vertices[size_t(tri[1])], c = m.vertices[size_t(tri[2])];
    const double s = 0.1 + 0.8 * double(t % 7) / 6.0;
    const double e = heights[t % heights.size()];
    const int32_t p = int32_t(out.vertices.size());
    out.vertices.push_back((1.0 - e) * (a + s * (b - a)) + e * c);
    out.triangles.push_back({tri[0], tri[1], p});
    out.triangles.push_back({tri[1], tri[2], p});
    out.triangles.push_back({tri[2], tri[0], p});
  }
  return out;
}

// |f(x)| and the closest point's distance equal the brute-force distance; with `check_sign`,
// the sign agrees with the exact winding number away from the surface.
void expect_exact(const ProxySignedDistance& proxy, const std::vector<Vec3>& points, const char* what,
                  bool check_sign = true) {
  const ProxyMesh& mesh = proxy.mesh();
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    const double reference = test::brute_force_distance(mesh, p);
    const FieldSample s = proxy.sample(p);
    ASSERT_NEAR(std::abs(s.value), reference, 1e-12 * (1.0 + reference))
        << what << ", point " << i << " at " << p.x << " " << p.y << " " << p.z << " ref " << reference;
    ASSERT_NEAR(proxy.closest_point(p).distance, reference, 1e-12 * (1.0 + reference)) << what << ", point " << i;
    if (check_sign && reference > 1e-6) {
      ASSERT_EQ(s.value < 0.0, test::brute_force_winding_number(mesh, p) > 0.5) << what << ", point " << i;
    }
  }
}

TEST(ProxySignedDistance, NeedlesSliversAndObtuseTrianglesAreExact) {
  const MeshArrays sphere = test::geodesic_sphere(6, 1.0, 0.1);
  const ProxySignedDistance proxy(split_near_sides(sphere, {1e-2, 1e-5, 0.0, 0.3, 1e-3}).mesh());
  EXPECT_TRUE(proxy.mesh().topology().closed_manifold());
  std::mt19937 rng(31);
  // Stroke runs along the surface at levels within ±0.15, steps from a tenth to a whole
  // original edge (the slivers' sides), in order, so that the remembered set of leaves serves.
  for (double step : {0.02, 0.1, 0.3}) {
    const std::vector<Vec3> runs = test::stroke_runs_near_sphere(
        rng, 12, 48, step, 0.15, [](const Vec3& d) { return 1.0 + test::sphere_noise(d, 0.1); });
    expect_exact(proxy, runs, "stroke runs");
  }
  // Points exactly above the slivers' sides and the split points, where the sliver, its two
  // obtuse neighbours and the next triangle across the side are nearly equally close.
  std::vector<Vec3> above;
  const auto& V = proxy.mesh().vertices();
  const auto& F = proxy.mesh().triangles();
  for (size_t k = 0; k < F.size(); k += 3) {  // the slivers (a, b, p)
    const Vec3 a = V[size_t(F[k][0])], b = V[size_t(F[k][1])], p = V[size_t(F[k][2])];
    const Vec3 outward = glm::normalize(a + b + p);
    for (double level : {-0.05, 1e-5, 0.02, 0.2}) {
      above.push_back(0.5 * (a + b) + level * outward);
      above.push_back(p + level * outward);
    }
  }
  expect_exact(proxy, above, "above sides and split points");
  // Scattered points, near and far.
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<Vec3> scattered;
  for (int i = 0; i < 400; ++i) scattered.push_back(Vec3(u(rng), u(rng), u(rng)));
  expect_exact(proxy, scattered, "scattered points");
}

TEST(ProxySignedDistance, DistancesToASmallFarAwayMeshAreExact) {
  // The bounds are single precision relative to the mesh's centre, with slack proportional to
  // the distance from it: a small sphere far from the origin, queried from nearby and from a
  // distance 10⁴ times its radius. (Distances only: the mesh's signed volume, which orients
  // the sign, is computed about the origin and loses this sphere's volume to rounding.)
  MeshArrays m = test::geodesic_sphere(8, 1e-3, 0.1);
  for (Vec3& v : m.vertices) v += Vec3(1e3, -2e3, 5e2);
  const ProxySignedDistance proxy(m.mesh());
  std::mt19937 rng(32);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Vec3> points;
  for (int i = 0; i < 300; ++i) {
    const Vec3 d = glm::normalize(Vec3(normal(rng), normal(rng), normal(rng)));
    const double r = i % 3 == 0 ? 1e-3 * (1.0 + 0.05 * normal(rng)) : i % 3 == 1 ? 3e-3 : 10.0;
    points.push_back(Vec3(1e3, -2e3, 5e2) + r * d);
  }
  expect_exact(proxy, points, "small far-away sphere", false);
}

}  // namespace
}  // namespace impasto
