// The proxy distance remembers, per thread, its previous answer and a local set of leaves
// around recent queries (proxy_distance.cpp, QueryCache). Whatever the order of the queries,
// every answer must be the exact closest point: these tests feed query sequences built to
// break such memory (steps of every length, jumps, points crossing the medial axis,
// alternation between distant points, several proxies and threads) and compare each answer
// with brute force.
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
// order; the sign agrees with the exact winding number away from the surface.
void expect_exact_in_order(const ProxySignedDistance& proxy, const std::vector<Vec3>& points,
                           const char* what) {
  const ProxyMesh& mesh = proxy.mesh();
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    const double reference = test::brute_force_distance(mesh, p);
    const FieldSample s = proxy.sample(p);
    ASSERT_NEAR(std::abs(s.value), reference, 1e-12 * (1.0 + reference))
        << what << ", point " << i << " at " << p.x << " " << p.y << " " << p.z;
    const ClosestPoint c = proxy.closest_point(p);
    ASSERT_NEAR(c.distance, reference, 1e-12 * (1.0 + reference)) << what << ", point " << i;
    if (reference > 1e-6) {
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

}  // namespace
}  // namespace impasto
