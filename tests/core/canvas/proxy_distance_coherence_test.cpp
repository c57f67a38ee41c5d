// The proxy distance remembers, per thread, its previous answer and a local set of leaves
// around recent queries (proxy_distance.cpp, QueryCache), and skips a triangle's exact test
// when a single-precision lower bound (its plane and smallest enclosing disk, LeafBounds)
// exceeds the best distance so far. Whatever the order of the queries and the shape of the
// triangles, every answer must be the exact closest point: these tests feed query sequences
// built to break such memory (steps of every length, jumps, points crossing the medial axis,
// alternation between distant points, several proxies and threads) and triangles whose disks
// are the hardest to get right (needles, slivers, zero-area triangles, triangles obtuse at a
// split point), and compare each answer with brute force.
#include "canvas/proxy_distance.h"

#include "reference_distance.h"
#include "test_meshes.h"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <random>
#include <vector>

namespace impasto {
namespace {

using test::MeshArrays;

// |f(x)| and the closest point's distance equal the brute-force distance, for each point in
// order; with `check_sign`, the sign agrees with the exact winding number away from the surface.
void expect_exact_in_order(const ProxySignedDistance& proxy, const std::vector<Vec3>& points,
                           const char* what, bool check_sign = true) {
  const ProxyMesh& mesh = proxy.mesh();
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    const double reference = test::brute_force_distance(mesh, p);
    const FieldSample s = proxy.sample(p);
    ASSERT_NEAR(std::abs(s.value), reference, 1e-12 * (1.0 + reference))
        << what << ", point " << i << " at " << p.x << " " << p.y << " " << p.z;
    const ClosestPoint c = proxy.closest_point(p);
    ASSERT_NEAR(c.distance, reference, 1e-12 * (1.0 + reference)) << what << ", point " << i;
    if (check_sign && reference > 1e-6) {
      ASSERT_EQ(s.value < 0.0, test::brute_force_winding_number(mesh, p) > 0.5) << what << ", point " << i;
    }
  }
}

// A box [-1, 1]³ whose faces are split into n x n squares (12 n² triangles): flat faces and
// sharp edges, so that the closest triangle jumps across the medial axis inside.
MeshArrays tessellated_box(int n) {
  MeshArrays m;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = -1; side <= 1; side += 2) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int32_t base = int32_t(m.vertices.size());
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          Vec3 p(0.0);
          p[axis] = side;
          p[u] = -1.0 + 2.0 * i / n;
          p[v] = -1.0 + 2.0 * j / n;
          m.vertices.push_back(p);
        }
      auto at = [&](int i, int j) { return base + int32_t(i * (n + 1) + j); };
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis.
          if (side > 0) {
            m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
          } else {
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
            m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
          }
        }
    }
  // Merge the duplicated vertices along the box's edges.
  std::vector<int32_t> remap(m.vertices.size());
  std::vector<Vec3> unique;
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    remap[i] = -1;
    for (size_t k = 0; k < unique.size() && remap[i] < 0; ++k)
      if (unique[k] == m.vertices[i]) remap[i] = int32_t(k);
    if (remap[i] < 0) remap[i] = int32_t(unique.size()), unique.push_back(m.vertices[i]);
  }
  for (ProxyTriangle& t : m.triangles)
    for (int32_t& v : t) v = remap[size_t(v)];
  m.vertices = unique;
  return m;
}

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

// Walks of `count` points from random starts, each step of random direction and of a length
// drawn log-uniformly from [min_step, max_step] (from far below to far above the triangles'
// size), within the box [-extent, extent]³.
std::vector<Vec3> random_walk(std::mt19937& rng, int count, double min_step, double max_step, double extent) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<Vec3> points;
  Vec3 p(0.0);
  for (int i = 0; i < count; ++i) {
    const double length = min_step * std::pow(max_step / min_step, uniform(rng));
    p += length * glm::normalize(Vec3(normal(rng), normal(rng), normal(rng)));
    p = glm::clamp(p, Vec3(-extent), Vec3(extent));
    points.push_back(p);
  }
  return points;
}

TEST(ProxySignedDistance, StrokeRunsNearABumpySphereAreExact) {
  const ProxySignedDistance proxy(test::geodesic_sphere(16, 1.0, 0.08).mesh());
  std::mt19937 rng(21);
  for (double step : {0.003, 0.01, 0.03}) {
    const std::vector<Vec3> points = test::stroke_runs_near_sphere(
        rng, 20, 64, step, 0.15, [](const Vec3& d) { return 1.0 + test::sphere_noise(d, 0.08); });
    expect_exact_in_order(proxy, points, "stroke runs");
  }
}

TEST(ProxySignedDistance, WalksOfEveryStepLengthAreExact) {
  const ProxySignedDistance sphere(test::geodesic_sphere(12, 1.0, 0.1).mesh());
  const ProxySignedDistance box(tessellated_box(8).mesh());
  std::mt19937 rng(22);
  expect_exact_in_order(sphere, random_walk(rng, 1500, 1e-4, 1.0, 1.6), "walk near the sphere");
  expect_exact_in_order(box, random_walk(rng, 1500, 1e-4, 1.0, 1.6), "walk near the box");
}

TEST(ProxySignedDistance, LinesThroughTheMedialAxisAreExact) {
  // Straight lines across the box's and the sphere's insides in small steps: the closest
  // triangle jumps from one face to the opposite one halfway.
  const ProxySignedDistance box(tessellated_box(8).mesh());
  const ProxySignedDistance sphere(test::geodesic_sphere(12, 1.0, 0.1).mesh());
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  std::vector<Vec3> points;
  for (int line = 0; line < 12; ++line) {
    const Vec3 a(-1.3, u(rng), u(rng)), b(1.3, u(rng), u(rng));
    const Vec3 from = line % 3 == 0 ? a : line % 3 == 1 ? Vec3(a.y, a.x, a.z) : Vec3(a.z, a.y, a.x);
    const Vec3 to = line % 3 == 0 ? b : line % 3 == 1 ? Vec3(b.y, b.x, b.z) : Vec3(b.z, b.y, b.x);
    for (int i = 0; i <= 260; ++i) points.push_back(from + (i / 260.0) * (to - from));
  }
  // And the diagonal through the centre, where all six faces are equally far.
  for (int i = 0; i <= 200; ++i) points.push_back(Vec3(-1.2 + 2.4 * i / 200.0) * 0.999);
  expect_exact_in_order(box, points, "lines through the box");
  expect_exact_in_order(sphere, points, "lines through the sphere");
}

TEST(ProxySignedDistance, AlternatingAndJumpingQueriesAreExact) {
  const ProxySignedDistance proxy(test::geodesic_sphere(12, 1.0, 0.1).mesh());
  std::mt19937 rng(24);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Vec3> points;
  for (int pair = 0; pair < 20; ++pair) {
    const Vec3 p = (1.0 + 0.1 * normal(rng)) * glm::normalize(Vec3(normal(rng), normal(rng), normal(rng)));
    const Vec3 q = (1.0 + 0.1 * normal(rng)) * glm::normalize(Vec3(normal(rng), normal(rng), normal(rng)));
    // p, q, p, q, ...; then creeping pairs p + k e, q + k e; then runs that jump back.
    for (int k = 0; k < 10; ++k) points.push_back(k % 2 ? q : p);
    const Vec3 e = 0.004 * glm::normalize(Vec3(normal(rng), normal(rng), normal(rng)));
    for (int k = 0; k < 20; ++k) points.push_back(double(k / 2) * e + (k % 2 ? q : p));
    for (int k = 0; k < 12; ++k) points.push_back(double(k % 4) * e + (k < 6 ? p : q));
  }
  expect_exact_in_order(proxy, points, "alternating points");
}

TEST(ProxySignedDistance, InterleavedProxiesAnswerForTheirOwnMesh) {
  // Two proxies near each other, queried alternately on one thread with the same coherent
  // points: neither may answer with the other's memory.
  const ProxySignedDistance a(test::geodesic_sphere(12, 1.0, 0.1).mesh());
  const ProxySignedDistance b(test::geodesic_sphere(12, 1.05, 0.05).mesh());
  std::mt19937 rng(25);
  const std::vector<Vec3> points = test::stroke_runs_near_sphere(
      rng, 10, 64, 0.01, 0.1, [](const Vec3&) { return 1.0; });
  for (size_t i = 0; i < points.size(); ++i) {
    // Runs of 1 to 4 queries on each proxy in turn.
    const ProxySignedDistance& proxy = (i / (1 + i % 4)) % 2 ? a : b;
    const double reference = test::brute_force_distance(proxy.mesh(), points[i]);
    ASSERT_NEAR(std::abs(proxy.value(points[i])), reference, 1e-12) << "point " << i;
  }
  // A proxy destroyed and another built in its place (possibly at the same address).
  for (int round = 0; round < 3; ++round) {
    const ProxySignedDistance c(test::geodesic_sphere(8 + round, 1.0 + 0.2 * round).mesh());
    for (size_t i = 0; i < 200; ++i)
      ASSERT_NEAR(std::abs(c.value(points[i])), test::brute_force_distance(c.mesh(), points[i]), 1e-12)
          << "round " << round << " point " << i;
  }
}

TEST(ProxySignedDistance, StrokeRunsFromManyThreadsAreExact) {
  const ProxySignedDistance proxy(test::geodesic_sphere(12, 1.0, 0.1).mesh());
  std::mt19937 rng(26);
  const std::vector<Vec3> points = test::stroke_runs_near_sphere(
      rng, 64, 64, 0.01, 0.15, [](const Vec3& d) { return 1.0 + test::sphere_noise(d, 0.1); });
  std::vector<double> reference(points.size()), value(points.size());
  for (size_t i = 0; i < points.size(); ++i) reference[i] = test::brute_force_distance(proxy.mesh(), points[i]);
  // Small grains, interleaved: each thread jumps between runs at random.
  tbb::parallel_for(size_t(0), points.size() / 16, [&](size_t chunk) {
    for (size_t i = 16 * chunk; i < 16 * chunk + 16; ++i) value[i] = std::abs(proxy.value(points[i]));
  });
  for (size_t i = 0; i < points.size(); ++i) ASSERT_NEAR(value[i], reference[i], 1e-12) << "point " << i;
  // sample_many, as the embedding calls it.
  std::vector<FieldSample> many(points.size());
  proxy.sample_many(points.data(), points.size(), many.data());
  for (size_t i = 0; i < points.size(); ++i) ASSERT_NEAR(std::abs(many[i].value), reference[i], 1e-12);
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
    expect_exact_in_order(proxy, runs, "stroke runs");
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
  expect_exact_in_order(proxy, above, "above sides and split points");
  // Scattered points, near and far.
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<Vec3> scattered;
  for (int i = 0; i < 400; ++i) scattered.push_back(Vec3(u(rng), u(rng), u(rng)));
  expect_exact_in_order(proxy, scattered, "scattered points");
}

TEST(ProxySignedDistance, DistancesToASmallFarAwayMeshAreExact) {
  // The bounds are single precision relative to the mesh's centre, with slack proportional to
  // the distance from it: a small sphere far from the origin, queried from nearby and from a
  // distance 10⁴ times its radius; signs included (the mesh's signed volume, which orients
  // them, is summed about its bounding box's centre).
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
  expect_exact_in_order(proxy, points, "small far-away sphere");
}

}  // namespace
}  // namespace impasto
