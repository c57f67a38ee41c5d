#include "motion/bilinear_patch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace impasto {
namespace {

// Brute force: the ruling P(r, 0) -> P(r, 1) meets the ray's line where the triple product
// det[d, L(r), P(r, 0) - o] changes sign; dense sampling of r, then bisection.
std::vector<PatchHit> brute_force_hits(const BilinearPatch& p, const Vec3& o, const Vec3& d,
                                       bool& near_boundary) {
  const auto g = [&](double r) {
    const Vec3 p0 = p.at(r, 0.0), l = p.at(r, 1.0) - p0;
    return glm::dot(d, glm::cross(l, p0 - o));
  };
  std::vector<PatchHit> hits;
  const int n = 20000;
  near_boundary = false;
  double previous = g(0.0);
  for (int k = 1; k <= n; ++k) {
    double a = double(k - 1) / n, b = double(k) / n;
    const double gb = g(b);
    if ((previous < 0) != (gb < 0)) {
      double ga = previous;
      for (int it = 0; it < 80; ++it) {
        const double m = 0.5 * (a + b), gm = g(m);
        if ((ga < 0) != (gm < 0)) b = m; else a = m, ga = gm;
      }
      const double r = 0.5 * (a + b);
      const Vec3 p0 = p.at(r, 0.0), l = p.at(r, 1.0) - p0;
      const Vec3 lxd = glm::cross(l, d);
      const double s = glm::dot(glm::cross(o - p0, d), lxd) / glm::dot(lxd, lxd);
      const Vec3 dxl = glm::cross(d, l);
      const double lambda = glm::dot(glm::cross(p0 - o, l), dxl) / glm::dot(dxl, dxl);
      if (std::abs(s) < 1e-4 || std::abs(s - 1) < 1e-4 || r < 1e-4 || r > 1 - 1e-4)
        near_boundary = true;
      if (s >= 0 && s <= 1 && lambda > 0) hits.push_back({lambda, r, s});
    }
    previous = gb;
  }
  return hits;
}

TEST(BilinearPatch, MatchesBruteForceRootSearchOnRandomPatchesBothRoots) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0, two_roots = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const BilinearPatch p{{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)},
                          {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}};
    const Vec3 o(3 * u(rng), 3 * u(rng), 4.0 + u(rng));
    // Aim at a point of the patch so that most rays hit it.
    const Vec3 target = p.at(0.5 + 0.5 * u(rng), 0.5 + 0.5 * u(rng));
    const Vec3 d = (target - o) * (1.0 + 0.5 * u(rng));
    bool near_boundary = false;
    const std::vector<PatchHit> expected = brute_force_hits(p, o, d, near_boundary);
    if (near_boundary) continue;
    PatchHit hits[2];
    const int n = intersect_bilinear_patch(p, o, d, 0.0, 1e30, hits);
    ASSERT_EQ(n, int(expected.size())) << "trial " << trial;
    std::vector<PatchHit> sorted = expected;
    if (sorted.size() == 2 && sorted[1].distance < sorted[0].distance) std::swap(sorted[0], sorted[1]);
    for (int k = 0; k < n; ++k) {
      EXPECT_NEAR(hits[k].distance, sorted[size_t(k)].distance, 1e-7 * (1 + sorted[size_t(k)].distance));
      EXPECT_NEAR(hits[k].r, sorted[size_t(k)].r, 1e-7);
      EXPECT_NEAR(hits[k].s, sorted[size_t(k)].s, 1e-7);
      // The reported point lies on the ray.
      const Vec3 on_patch = p.at(hits[k].r, hits[k].s), on_ray = o + hits[k].distance * d;
      EXPECT_LT(glm::length(on_patch - on_ray), 1e-9);
    }
    ++compared;
    if (n == 2) ++two_roots;
  }
  EXPECT_GT(compared, 300);
  EXPECT_GT(two_roots, 10);  // the second root is exercised
}

TEST(BilinearPatch, RespectsTheRayInterval) {
  const BilinearPatch p{{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}, {1, 1, 0}};
  PatchHit hits[2];
  EXPECT_EQ(intersect_bilinear_patch(p, {0.2, 0.3, 5}, {0, 0, -1}, 0.0, 10.0, hits), 1);
  EXPECT_NEAR(hits[0].distance, 5.0, 1e-12);
  EXPECT_NEAR(hits[0].r, 0.65, 1e-12);
  EXPECT_NEAR(hits[0].s, 0.6, 1e-12);
  EXPECT_EQ(intersect_bilinear_patch(p, {0.2, 0.3, 5}, {0, 0, -1}, 0.0, 4.9, hits), 0);
  EXPECT_EQ(intersect_bilinear_patch(p, {0.2, 0.3, 5}, {0, 0, 1}, 0.0, 10.0, hits), 0);
}

TEST(BilinearPatch, DegeneratePatchOfAStillEdgeHasNoHits) {
  const BilinearPatch p{{-1, 0, 0}, {1, 0, 0}, {-1, 0, 0}, {1, 0, 0}};
  PatchHit hits[2];
  EXPECT_EQ(intersect_bilinear_patch(p, {0, 0, 5}, {0, 0, -1}, 0.0, 10.0, hits), 0);
}

}  // namespace
}  // namespace impasto
