#include "motion/back_faces.h"

#include "../test_util.h"
#include "motion/adaptive_sampling.h"
#include "motion/tao_intersector.h"
#include "motion/traces.h"
#include "motion_test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>
#include <type_traits>

namespace impasto {
namespace {

const double kPi = 3.14159265358979323846;

std::shared_ptr<TimeAggregateObject> still(const test::MeshData& mesh) {
  return test::sample_motion(mesh, uniform_sample_times(0.0, 1.0, 3),
                             [](const Vec3& p, double) { return p; });
}

test::MeshData mirrored(test::MeshData mesh) {
  for (Vec3& v : mesh.vertices) v.x = -v.x;
  return mesh;
}

TEST(BackFaces, SolidOrientationOfClosedOpenAndInsideOutMeshes) {
  const test::MeshData rod = test::cylinder(8, 4, 0.15, 3.0);
  EXPECT_EQ(solid_orientation(*still(rod)), 1);
  EXPECT_EQ(solid_orientation(*still(test::uv_sphere(6, 8, 1.0))), 1);
  EXPECT_EQ(solid_orientation(*still(mirrored(rod))), -1);  // inside out
  // Open: the cylinder without its last cap triangle.
  test::MeshData open = rod;
  open.triangles.pop_back();
  EXPECT_EQ(solid_orientation(*still(open)), 0);
  // One triangle turned over: its neighbours disagree with it on every edge.
  test::MeshData flipped = rod;
  std::swap(flipped.triangles[5][1], flipped.triangles[5][2]);
  EXPECT_EQ(solid_orientation(*still(flipped)), 0);
  // Two shells, one inside out: no single side faces away for both.
  test::MeshData pair = rod;
  const test::MeshData other = mirrored(rod);
  const int offset = int(pair.vertices.size());
  for (const Vec3& v : other.vertices) pair.vertices.push_back(v + Vec3(0, 2, 0));
  for (const Vec2& uv : other.uvs) pair.uvs.push_back(uv);
  for (const auto& t : other.triangles)
    pair.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  EXPECT_EQ(solid_orientation(*still(pair)), 0);
  // Turned inside out over time (squashed through x = 0): the sign changes between samples.
  const auto squashed = test::sample_motion(rod, uniform_sample_times(0.0, 1.0, 5),
                                            [](const Vec3& p, double t) {
                                              return Vec3((1.0 - 2.0 * t) * p.x, p.y, p.z);
                                            });
  EXPECT_EQ(solid_orientation(*squashed), 0);
}

// One triangle whose corners slide through each other: e1 = (1 - 2s, -0.1, 0) and
// e2 = (e2x, 1 - 2s, 0), so that its normal along z is (1 - 2s)^2 + 0.1 e2x, the same at both
// samples and, for e2x < 0, negative in between.
std::shared_ptr<TimeAggregateObject> sliding_triangle(double e2x) {
  const std::vector<std::vector<Vec3>> samples = {{{0, 0, 0}, {1, -0.1, 0}, {e2x, 1, 0}},
                                                  {{0, 0, 0}, {-1, -0.1, 0}, {e2x, -1, 0}}};
  return std::make_shared<TimeAggregateObject>(std::vector<double>{0.0, 1.0}, samples,
                                               std::vector<std::array<int, 3>>{{0, 1, 2}});
}

TEST(BackFaces, BackFacingThroughoutTheIntervalNotJustAtItsSamples) {
  const auto dipping = sliding_triangle(-0.2), staying = sliding_triangle(0.2);
  for (const auto& tao : {dipping, staying}) {
    const Vec3 e1 = tao->position(0, 1) - tao->position(0, 0), e2 = tao->position(0, 2) - tao->position(0, 0);
    const Vec3 f1 = tao->position(1, 1) - tao->position(1, 0), f2 = tao->position(1, 2) - tao->position(1, 0);
    ASSERT_GT(glm::cross(e1, e2).z, 0.0);  // back facing at both samples for rays along +z
    ASSERT_GT(glm::cross(f1, f2).z, 0.0);
  }
  EXPECT_FALSE(back_facing_throughout(*dipping, 0, 0, {0, 0, 1}));
  EXPECT_TRUE(back_facing_throughout(*staying, 0, 0, {0, 0, 1}));
  EXPECT_FALSE(back_facing_throughout(*staying, 0, 0, {0, 0, -1}));  // front facing
  // Seen exactly edge on at the samples: not back facing.
  EXPECT_FALSE(back_facing_throughout(*staying, 0, 0, {1, 0, 0}));
}

// The spinning rod of scripts/bench motion, seen from z = 10.
std::shared_ptr<TimeAggregateObject> spinning_rod(bool inside_out) {
  return test::sample_motion(test::cylinder(8, 4, 0.15, 3.0), uniform_sample_times(0.0, 1.0, 100),
                             [inside_out](const Vec3& p, double t) {
                               const Vec3 along_x(p.z - 0.3, p.y, inside_out ? p.x : -p.x);
                               return test::rotate_z(along_x, 2.5 * kPi * t * t);
                             });
}

TEST(BackFaces, SkippingRaysKeepEverySegmentOfTheTvesThatFaceThem) {
  // For every ray of a coarse frame: the segments traced with back faces skipped are exactly
  // the full trace's segments of the TVEs that are not back facing throughout, bit for bit,
  // and those are about half of them.
  const Camera camera = test::camera_at({0, 0, 10}, 128, 72);
  for (bool inside_out : {false, true}) {
    const auto tao = spinning_rod(inside_out);
    const int orientation = solid_orientation(*tao);
    ASSERT_EQ(orientation, inside_out ? -1 : 1);
    const TaoIntersector intersector(*tao);
    size_t kept = 0, all = 0;
    for (int y = 0; y < camera.height(); ++y)
      for (int x = 0; x < camera.width(); ++x) {
        const Vec2 pixel(x + 0.5, y + 0.5);
        const Vec3 origin = camera.unproject(pixel, 0.0);
        const Vec3 direction = camera.unproject(pixel, 1.0) - origin;
        const auto segments = [&](int skip) {
          TaoRay ray{origin, direction, camera.clip_start(), camera.clip_end(), 49, 98, skip};
          std::vector<TaoHit> hits;
          std::vector<TaoHit>* out = &hits;
          intersector.intersect_packet(&ray, 1, &out);
          std::vector<std::tuple<int, int, double, double, double, double>> s;
          for (const TraceSegment& g : build_trace_segments(*tao, hits))
            s.emplace_back(g.interval, g.triangle, g.time0, g.time1, g.depth0, g.depth1);
          std::sort(s.begin(), s.end());
          return s;
        };
        const auto full = segments(0), skipping = segments(orientation);
        std::remove_const_t<decltype(full)> facing;
        for (const auto& s : full)
          if (!back_facing_throughout(*tao, std::get<1>(s), std::get<0>(s),
                                      double(orientation) * direction))
            facing.push_back(s);
        EXPECT_EQ(skipping, facing) << x << ", " << y;
        kept += skipping.size();
        all += full.size();
      }
    EXPECT_GT(all, 10000u);
    EXPECT_GT(kept, all * 4 / 10);
    EXPECT_LT(kept, all * 6 / 10);
  }
}

}  // namespace
}  // namespace impasto
