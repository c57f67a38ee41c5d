#include "motion/tao_intersector.h"

#include "motion/adaptive_sampling.h"
#include "motion/bilinear_patch.h"
#include "motion_test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <tuple>
#include <vector>

namespace impasto {
namespace {

BilinearPatch edge_patch(const TimeAggregateObject& tao, int interval, int edge) {
  const auto& e = tao.edges()[size_t(edge)];
  return {tao.position(interval, e[0]), tao.position(interval, e[1]),
          tao.position(interval + 1, e[0]), tao.position(interval + 1, e[1])};
}

// Every root of every patch of intervals [first, last], by testing each patch in double
// precision: what intersect_all must report, bit for bit (it runs the same test on the patches
// whose bounding boxes the ray meets).
std::vector<std::tuple<int, int, double, double, double>> brute_force_patch_hits(
    const TimeAggregateObject& tao, const Vec3& origin, const Vec3& direction, int first,
    int last) {
  std::vector<std::tuple<int, int, double, double, double>> hits;
  const PatchRay ray(origin, direction);
  for (int i = first; i <= last; ++i)
    for (int e = 0; e < tao.edge_count(); ++e) {
      PatchHit found[2];
      const int n = intersect_bilinear_patch(edge_patch(tao, i, e), ray, 0.0, 1e30, found);
      for (int k = 0; k < n; ++k) hits.emplace_back(i, e, found[k].distance, found[k].r, found[k].s);
    }
  std::sort(hits.begin(), hits.end());
  return hits;
}

std::vector<std::tuple<int, int, double, double, double>> patch_hits(
    const TaoIntersector& intersector, const Vec3& origin, const Vec3& direction, int first,
    int last) {
  std::vector<TaoHit> hits;
  intersector.intersect_all(origin, direction, 0.0, 1e30, hits, first, last);
  EXPECT_TRUE(std::is_sorted(hits.begin(), hits.end(), [](const TaoHit& a, const TaoHit& b) {
    return a.distance < b.distance;
  }));
  std::vector<std::tuple<int, int, double, double, double>> out;
  for (const TaoHit& h : hits)
    if (h.on_patch) out.emplace_back(h.step, h.primitive, h.distance, h.a, h.b);
  std::sort(out.begin(), out.end());
  return out;
}

// A spinning, translating sphere, optionally far from the origin (large coordinates make the
// float rounding of Embree's boxes largest relative to the patches).
std::shared_ptr<TimeAggregateObject> moving_sphere(const Vec3& offset) {
  const test::MeshData mesh = test::uv_sphere(6, 8, 1.0);
  return test::sample_motion(mesh, uniform_sample_times(0.0, 1.0, 21),
                             [offset](const Vec3& p, double t) {
                               return test::rotate_z(test::rotate_y(p, 3.0 * t), 1.5 * t) +
                                      Vec3(-2.0 + 4.0 * t, 0.3 * std::sin(4.0 * t), 0.0) + offset;
                             });
}

// Rays aimed at points on patch boundaries (grazing the padded float bounding boxes): a vertex at a sample time (a corner of several patches), an edge's midpoint at a
// sample time (r = 0), a point of a vertex's path between samples (s = 0), and random points
// inside patches; from random origins in front of the object.
TEST(TaoIntersector, ReportsEveryPatchRootOnceEvenOnPatchBoundaries) {
  for (const Vec3& offset : {Vec3(0.0), Vec3(1000.0, -700.0, 300.0)}) {
    const auto tao = moving_sphere(offset);
    const TaoIntersector intersector(*tao);
    std::mt19937 random(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int checked = 0, roots = 0;
    for (int trial = 0; trial < 300; ++trial) {
      const int interval = int(unit(random) * (tao->sample_count() - 1));
      const int edge = int(unit(random) * tao->edge_count());
      const BilinearPatch p = edge_patch(*tao, interval, edge);
      Vec3 target;
      switch (trial % 4) {
        case 0: target = p.p00; break;
        case 1: target = p.at(0.0, 0.5); break;
        case 2: target = p.at(unit(random), 0.0); break;
        default: target = p.at(unit(random), unit(random)); break;
      }
      const Vec3 origin =
          offset + Vec3(4.0 * unit(random) - 2.0, 4.0 * unit(random) - 2.0, 6.0 + unit(random));
      const Vec3 direction = target - origin;
      const auto expected = brute_force_patch_hits(*tao, origin, direction, 0, tao->sample_count() - 2);
      const auto found = patch_hits(intersector, origin, direction, 0, tao->sample_count() - 2);
      EXPECT_EQ(found, expected) << "trial " << trial << ", offset " << offset.x;
      ++checked;
      roots += int(expected.size());
    }
    EXPECT_EQ(checked, 300);
    EXPECT_GT(roots, 300);  // the rays do hit (each aims at a patch)
  }
}

// A ray lying in the plane of a translating edge's patch, and one just off it: the grazing
// cases give the brute-force answer.
// An edge that turns about a point near its middle sweeps a planar patch folded over itself:
// points of the fold are covered twice, at two times, both at the same distance from a ray
// that sees the plane face on. Both roots are hits (not one hit reported twice), with packets
// and unsorted packets too.
TEST(TaoIntersector, BothRootsOfAFoldedPatchAtOneDistanceAreTwoHits) {
  test::MeshData triangle;
  triangle.vertices = {{-0.5, 0.1, 0.0}, {0.6, 0.1, 0.0}, {0.0, 0.8, 0.0}};
  triangle.triangles = {{0, 1, 2}};
  const auto tao = test::sample_motion(triangle, uniform_sample_times(0.0, 1.0, 2),
                                       [](const Vec3& p, double t) { return test::rotate_z(p, 1.2 * t); });
  const TaoIntersector intersector(*tao);
  int folded = 0;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      const Vec3 origin(-0.6 + 0.03 * i, -0.6 + 0.035 * j, 3.0), direction(0, 0, -1);
      const auto expected = brute_force_patch_hits(*tao, origin, direction, 0, 0);
      ASSERT_EQ(patch_hits(intersector, origin, direction, 0, 0), expected);
      for (size_t k = 1; k < expected.size(); ++k)
        folded += std::get<0>(expected[k]) == std::get<0>(expected[k - 1]) &&
                  std::get<1>(expected[k]) == std::get<1>(expected[k - 1]) &&
                  std::get<2>(expected[k]) == std::get<2>(expected[k - 1]);
      // Unsorted packet hits: the same set.
      const TaoRay ray{origin, direction, 0.0, 1e30, 0, 0};
      std::vector<TaoHit> unsorted;
      std::vector<TaoHit>* const out = &unsorted;
      intersector.intersect_packet(&ray, 1, &out, /*sorted=*/false);
      std::vector<std::tuple<int, int, double, double, double>> patch;
      for (const TaoHit& h : unsorted)
        if (h.on_patch) patch.emplace_back(h.step, h.primitive, h.distance, h.a, h.b);
      std::sort(patch.begin(), patch.end());
      patch.erase(std::unique(patch.begin(), patch.end()), patch.end());
      ASSERT_EQ(patch, expected);
    }
  EXPECT_GT(folded, 10);
}

TEST(TaoIntersector, GrazingRaysAlongAPlanarPatchMatchTheDoubleTest) {
  test::MeshData tri;
  tri.vertices = {{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0, 0.5, 0}};
  tri.triangles = {{0, 1, 2}};
  const auto tao = test::sample_motion(tri, uniform_sample_times(0.0, 1.0, 5),
                                       [](const Vec3& p, double t) { return p + Vec3(0, 2 * t, 0); });
  const TaoIntersector intersector(*tao);
  // The bottom edge y = -0.5 + 2 t sweeps the plane z = 0; rays in and near that plane.
  for (double z : {0.0, 1e-12, -1e-9, 1e-6}) {
    for (double y : {-0.5, -0.2, 0.0, 1.5}) {
      const Vec3 origin(-3.0, y, 5.0 + z), direction(1.0, 0.01, -1.0);
      EXPECT_EQ(patch_hits(intersector, origin, direction, 0, 3),
                brute_force_patch_hits(*tao, origin, direction, 0, 3))
          << "z " << z << " y " << y;
    }
  }
}

// Restricting the intervals reports exactly the patches of those intervals.
TEST(TaoIntersector, IntervalRangeKeepsOnlyItsPatches) {
  const auto tao = moving_sphere(Vec3(0.0));
  const TaoIntersector intersector(*tao);
  const Vec3 origin(0.1, 0.05, 8.0), direction(0.0, 0.0, -1.0);
  const int last = tao->sample_count() - 2;
  for (const auto& [first, end] : {std::pair{0, last}, std::pair{3, 9}, std::pair{8, 8}, std::pair{15, last}}) {
    EXPECT_EQ(patch_hits(intersector, origin, direction, first, end),
              brute_force_patch_hits(*tao, origin, direction, first, end))
        << first << ".." << end;
  }
}

// Rays of neighbouring pixels cast as one packet, each with its own interval range (some
// empty), report exactly the hits each ray reports alone, in the same order; 1 to
// kPacketRays rays.
TEST(TaoIntersector, PacketsReportTheHitsOfEachRayAlone) {
  for (const Vec3& offset : {Vec3(0.0), Vec3(1000.0, -700.0, 300.0)}) {
    const auto tao = moving_sphere(offset);
    const TaoIntersector intersector(*tao);
    const int last = tao->sample_count() - 2;
    const std::pair<int, int> ranges[] = {{0, last}, {3, 9}, {8, 8}, {5, 4}, {15, last}, {0, 2}};
    std::mt19937 random(11);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int hits_compared = 0;
    for (int trial = 0; trial < 400; ++trial) {
      // Rays from one eye through a block of a pixel grid (2 wide) over the object's path.
      const Vec3 eye = offset + Vec3(0.0, 0.0, 8.0);
      const Vec3 corner = offset + Vec3(-3.2 + 6.4 * unit(random), -1.5 + 3.0 * unit(random), 0.0);
      const double pixel = 0.01 + 0.05 * unit(random);
      const int count = 1 + trial % TaoIntersector::kPacketRays;
      TaoRay rays[TaoIntersector::kPacketRays];
      std::vector<TaoHit> packet[TaoIntersector::kPacketRays];
      std::vector<TaoHit>* out[TaoIntersector::kPacketRays];
      for (int i = 0; i < count; ++i) {
        const auto [first, end] = ranges[size_t(trial + 3 * i) % 6];
        rays[i] = {eye, corner + pixel * Vec3(i % 2, i / 2, 0.0) - eye, 1e-3, 1e30, first, end};
        packet[i] = {TaoHit{-1.0, 0.0, 0, 0, false, 0, 0.0, 0.0}};  // hits are appended
        out[i] = &packet[i];
      }
      intersector.intersect_packet(rays, count, out);
      for (int i = 0; i < count; ++i) {
        std::vector<TaoHit> alone;
        intersector.intersect_all(rays[i].origin, rays[i].direction, rays[i].t_min, rays[i].t_max,
                                  alone, rays[i].first_interval, rays[i].last_interval);
        ASSERT_EQ(packet[i].size(), alone.size() + 1) << "trial " << trial << " ray " << i;
        EXPECT_EQ(packet[i][0].distance, -1.0);
        for (size_t k = 0; k < alone.size(); ++k) {
          EXPECT_EQ(packet[i][k + 1], alone[k]);
          EXPECT_EQ(packet[i][k + 1].time, alone[k].time);
          EXPECT_EQ(packet[i][k + 1].a, alone[k].a);
          EXPECT_EQ(packet[i][k + 1].b, alone[k].b);
        }
        hits_compared += int(alone.size());
      }
    }
    EXPECT_GT(hits_compared, 2000);
  }
  const auto tao = moving_sphere(Vec3(0.0));
  const TaoIntersector intersector(*tao);
  constexpr int kTooMany = TaoIntersector::kPacketRays + 1;
  TaoRay rays[kTooMany] = {};
  std::vector<TaoHit> hits[kTooMany];
  std::vector<TaoHit>* out[kTooMany];
  for (int i = 0; i < kTooMany; ++i) out[i] = &hits[i];
  EXPECT_THROW(intersector.intersect_packet(rays, kTooMany, out), std::invalid_argument);
  EXPECT_THROW(intersector.intersect_packet(rays, 0, out), std::invalid_argument);
}

}  // namespace
}  // namespace impasto
