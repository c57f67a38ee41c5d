#include "embedding/embedding_initialization.h"

#include "../test_util.h"
#include "embedding/analytic_fields.h"

#include <gtest/gtest.h>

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
