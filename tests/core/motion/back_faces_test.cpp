#include "motion/back_faces.h"

#include "../test_util.h"
#include "motion/adaptive_sampling.h"
#include "motion/tao_intersector.h"
#include "motion/traces.h"
#include "motion_test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <tuple>
#include <type_traits>

namespace impasto {
namespace {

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

// The centre of projection of an orthographic camera whose rays run along `direction`.
Vec4 rays_along(const Vec3& direction) { return Vec4(-direction, 0.0); }

TEST(BackFaces, FacesAwayThroughoutTheIntervalNotJustAtItsSamples) {
  const auto dipping = sliding_triangle(-0.2), staying = sliding_triangle(0.2);
  for (const auto& tao : {dipping, staying}) {
    const Vec3 e1 = tao->position(0, 1) - tao->position(0, 0), e2 = tao->position(0, 2) - tao->position(0, 0);
    const Vec3 f1 = tao->position(1, 1) - tao->position(1, 0), f2 = tao->position(1, 2) - tao->position(1, 0);
    ASSERT_GT(glm::cross(e1, e2).z, 0.0);  // back facing at both samples for rays along +z
    ASSERT_GT(glm::cross(f1, f2).z, 0.0);
  }
  EXPECT_FALSE(faces_away_throughout(*dipping, 0, 0, rays_along({0, 0, 1}), 1));
  EXPECT_TRUE(faces_away_throughout(*staying, 0, 0, rays_along({0, 0, 1}), 1));
  EXPECT_FALSE(faces_away_throughout(*staying, 0, 0, rays_along({0, 0, -1}), 1));  // front facing
  EXPECT_FALSE(faces_away_throughout(*staying, 0, 0, rays_along({0, 0, 1}), -1));  // inside out
  // Seen exactly edge on at the samples: not facing away.
  EXPECT_FALSE(faces_away_throughout(*staying, 0, 0, rays_along({1, 0, 0}), 1));
}

TEST(BackFaces, FromAnEyeTheSideSeenChangesWhenThePlaneMovesPastIt) {
  // A triangle of normal +y translating along -y, seen from an eye at the origin: from
  // y = 0.5 to 0.2 every ray from the eye meets its back; to -0.5 its plane passes through the
  // eye and the rays meet its front afterwards, though its normal never turns. Rays along +y
  // from an orthographic camera meet its back throughout either way.
  const auto translating = [](double y1) {
    const std::vector<std::vector<Vec3>> samples = {{{0, 0.5, 0}, {0, 0.5, 1}, {1, 0.5, 0}},
                                                    {{0, y1, 0}, {0, y1, 1}, {1, y1, 0}}};
    return std::make_shared<TimeAggregateObject>(std::vector<double>{0.0, 1.0}, samples,
                                                 std::vector<std::array<int, 3>>{{0, 1, 2}});
  };
  const Vec4 eye(0, 0, 0, 1);
  EXPECT_TRUE(faces_away_throughout(*translating(0.2), 0, 0, eye, 1));
  EXPECT_FALSE(faces_away_throughout(*translating(-0.5), 0, 0, eye, 1));
  EXPECT_TRUE(faces_away_throughout(*translating(-0.5), 0, 0, rays_along({0, 1, 0}), 1));
}

TEST(BackFaces, TableMarksTheTvesEveryRayFromTheEyeMeetsFromBehind) {
  // Against the side each ray from an oblique eye meets at 65 instants of each interval
  // (n(s) . (p0(s) - eye), the corners interpolated): a TVE marked as facing away is met from
  // behind at each; one met from behind at each by a clear margin is marked.
  const Vec4 eye(3.0, -2.0, 10.0, 1.0);
  for (bool inside_out : {false, true}) {
    const auto tao = test::spinning_rod(inside_out);
    const int orientation = solid_orientation(*tao);
    const BackFacingTves table(*tao, eye, orientation, 49, 98);
    int marked = 0, clear = 0;
    for (int interval = 49; interval <= 98; ++interval)
      for (int f = 0; f < tao->triangle_count(); ++f) {
        double lowest = std::numeric_limits<double>::infinity();
        for (int k = 0; k <= 64; ++k) {
          const double s = k / 64.0;
          Vec3 p[3];
          for (int c = 0; c < 3; ++c) {
            const int v = tao->triangles()[size_t(f)][size_t(c)];
            p[c] = tao->position(interval, v) + s * (tao->position(interval + 1, v) - tao->position(interval, v));
          }
          const Vec3 n = glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
          lowest = std::min(lowest, orientation * glm::dot(n, glm::normalize(p[0] - Vec3(eye))));
        }
        const bool away = table.faces_away(f, interval);
        EXPECT_EQ(away, faces_away_throughout(*tao, f, interval, eye, orientation));
        if (away) {
          EXPECT_GT(lowest, 0.0) << interval << " " << f;
        }
        if (lowest > 1e-6) {
          EXPECT_TRUE(away) << interval << " " << f;
        }
        marked += away;
        clear += lowest > 1e-6;
      }
    EXPECT_GT(marked, 50 * tao->triangle_count() * 4 / 10);
    EXPECT_GE(marked, clear);
    EXPECT_FALSE(table.faces_away(0, 48));  // outside the table's intervals
    EXPECT_FALSE(table.faces_away(0, 99));
  }
}

TEST(BackFaces, SkippingRaysKeepEverySegmentOfTheTvesThatFaceThem) {
  // For every ray of a coarse frame: the segments traced with back faces skipped are exactly
  // the full trace's segments of the TVEs that do not face away from the camera, bit for bit,
  // and those are about half of them.
  const Camera camera = test::camera_at({0, 0, 10}, 128, 72);
  for (bool inside_out : {false, true}) {
    const auto tao = test::spinning_rod(inside_out);
    const int orientation = solid_orientation(*tao);
    ASSERT_EQ(orientation, inside_out ? -1 : 1);
    const BackFacingTves table(*tao, camera.center_of_projection(), orientation, 49, 98);
    const TaoIntersector intersector(*tao);
    size_t kept = 0, all = 0;
    for (int y = 0; y < camera.height(); ++y)
      for (int x = 0; x < camera.width(); ++x) {
        const Vec2 pixel(x + 0.5, y + 0.5);
        const Vec3 origin = camera.unproject(pixel, 0.0);
        const Vec3 direction = camera.unproject(pixel, 1.0) - origin;
        const auto segments = [&](const BackFacingTves* skip) {
          TaoRay ray{origin, direction, camera.clip_start(), camera.clip_end(), 49, 98, skip};
          std::vector<TaoHit> hits;
          std::vector<TaoHit>* out = &hits;
          intersector.intersect_packet(&ray, 1, &out);
          std::vector<std::tuple<int, int, double, double, double, double>> s;
          for (const TraceSegment& g : build_trace_segments(*tao, hits, origin, direction))
            s.emplace_back(g.interval, g.triangle, g.time0, g.time1, g.depth0, g.depth1);
          std::sort(s.begin(), s.end());
          return s;
        };
        const auto full = segments(nullptr), skipping = segments(&table);
        std::remove_const_t<decltype(full)> facing;
        for (const auto& s : full)
          if (!table.faces_away(std::get<1>(s), std::get<0>(s))) facing.push_back(s);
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
