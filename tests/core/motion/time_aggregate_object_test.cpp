#include "motion/time_aggregate_object.h"

#include "motion/adaptive_sampling.h"
#include "motion_test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace impasto {
namespace {

std::vector<std::vector<Vec3>> triangle_samples(int count) {
  std::vector<std::vector<Vec3>> s;
  for (int i = 0; i < count; ++i) s.push_back({{0.0 + i, 0, 0}, {1.0 + i, 0, 0}, {0.0 + i, 1, 0}});
  return s;
}

void expect_invalid(const std::function<void()>& f, const std::string& fragment) {
  try {
    f();
    FAIL() << "no exception; expected one mentioning '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(TimeAggregateObject, CountsEdgesAndAdjacency) {
  const test::MeshData sphere = test::uv_sphere(6, 8, 1.0);
  std::vector<std::vector<Vec3>> samples(3, sphere.vertices);
  const TimeAggregateObject tao({0, 1, 2}, samples, sphere.triangles);
  // A closed mesh: E = 3F / 2, and every edge has two triangles.
  EXPECT_EQ(tao.edge_count() * 2, tao.triangle_count() * 3);
  for (int e = 0; e < tao.edge_count(); ++e)
    EXPECT_EQ(tao.edge_triangle_start()[size_t(e) + 1] - tao.edge_triangle_start()[size_t(e)], 2);
  for (int f = 0; f < tao.triangle_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto& edge = tao.edges()[size_t(tao.triangle_edges(f)[size_t(k)])];
      const int a = tao.triangles()[size_t(f)][size_t(k)], b = tao.triangles()[size_t(f)][size_t(k + 1) % 3];
      EXPECT_EQ(edge[0], std::min(a, b));
      EXPECT_EQ(edge[1], std::max(a, b));
    }
  // Outward normals of a sphere are the positions.
  for (int j = 0; j < tao.vertex_count(); ++j)
    EXPECT_GT(glm::dot(Vec3(tao.normal(1, j)), sphere.vertices[size_t(j)]), 0.95);
}

TEST(TimeAggregateObject, MotionVectorIsTheCentralDifference) {
  // x = 0, 1, 2 at t = 0, 0.5, 2: one-sided at the ends, central in between.
  const TimeAggregateObject tao({0.0, 0.5, 2.0}, triangle_samples(3), {{0, 1, 2}});
  EXPECT_NEAR(tao.motion_vector(0, 1).x, 2.0, 1e-15);
  EXPECT_NEAR(tao.motion_vector(1, 1).x, 1.0, 1e-15);
  EXPECT_NEAR(tao.motion_vector(2, 1).x, 1.0 / 1.5, 1e-15);
  EXPECT_EQ(tao.motion_vector(1, 2).y, 0.0);
  EXPECT_EQ(tao.interval_at(0.7), 1);
  EXPECT_EQ(tao.interval_at(5.0), 1);
  EXPECT_EQ(tao.interval_at(-1.0), 0);
}

TEST(TimeAggregateObject, RejectsBadInput) {
  auto samples = triangle_samples(3);
  samples[2].push_back({0, 0, 1});
  expect_invalid([&] { TimeAggregateObject({0, 1, 2}, samples, {{0, 1, 2}}); }, "sample 2");
  expect_invalid([&] { TimeAggregateObject({1, 1, 1}, triangle_samples(3), {{0, 1, 2}}); },
                 "zero-length");
  expect_invalid([&] { TimeAggregateObject({0, 1, 0.5}, triangle_samples(3), {{0, 1, 2}}); },
                 "increase");
  expect_invalid([&] { TimeAggregateObject({0}, triangle_samples(1), {{0, 1, 2}}); },
                 "at least 2");
  auto nan = triangle_samples(2);
  nan[1][2].y = std::numeric_limits<double>::quiet_NaN();
  expect_invalid([&] { TimeAggregateObject({0, 1}, nan, {{0, 1, 2}}); }, "non-finite");
  expect_invalid([&] { TimeAggregateObject({0, std::nan("")}, triangle_samples(2), {{0, 1, 2}}); },
                 "not finite");
  expect_invalid([&] { TimeAggregateObject({0, 1}, triangle_samples(2), {{0, 1, 3}}); },
                 "out of range");
  expect_invalid([&] { TimeAggregateObject({0, 1}, triangle_samples(2), {{0, 1, 2}}, {{0, 0}}); },
                 "uv");
  expect_invalid([] { uniform_sample_times(1.0, 1.0, 4); }, "positive length");
}

TEST(AdaptiveSampling, LinearMotionCoarsensToTheEnds) {
  const auto linear = [](double t) {
    return std::vector<Vec3>{{t, 0, 0}, {1 + 2 * t, t, 0}, {0, 1, -t}};
  };
  AdaptiveSamplingSettings s;
  const std::vector<double> times = adaptive_sample_times(linear, 0.0, 1.0, s);
  ASSERT_EQ(times.size(), 2u);
  EXPECT_EQ(times.front(), 0.0);
  EXPECT_EQ(times.back(), 1.0);
}

TEST(AdaptiveSampling, RefinesWhereTheMotionTurnsUpToTheCap) {
  // Still until t = 0.5, then a fast rotation: samples gather in the second half.
  const auto motion = [](double t) {
    const double angle = t < 0.5 ? 0.0 : 20.0 * (t - 0.5);
    return std::vector<Vec3>{test::rotate_z({1, 0, 0}, angle), test::rotate_z({0, 1, 0}, angle),
                             {0, 0, 0}};
  };
  AdaptiveSamplingSettings s;
  s.initial_count = 9;
  s.max_samples = 60;
  s.refine_threshold_rad = 0.05;
  const std::vector<double> times = adaptive_sample_times(motion, 0.0, 1.0, s);
  EXPECT_LE(int(times.size()), s.max_samples);
  EXPECT_GT(times.size(), 30u);
  EXPECT_TRUE(std::is_sorted(times.begin(), times.end()));
  int late = 0;
  for (double t : times) late += t > 0.5;
  EXPECT_GT(late, int(times.size()) * 3 / 4);
  // Eq. 5.1 on the result: every interior sample is within the refinement threshold, or the cap
  // stopped the refinement.
  double worst = 0.0;
  for (size_t i = 1; i + 1 < times.size(); ++i)
    worst = std::max(worst, path_nonlinearity(motion(times[i - 1]), motion(times[i]),
                                              motion(times[i + 1]), {}));
  EXPECT_TRUE(worst <= s.refine_threshold_rad || int(times.size()) + 2 > s.max_samples);
}

TEST(AdaptiveSampling, PathNonlinearityIsTheTurningAngle) {
  const std::vector<Vec3> a{{0, 0, 0}}, b{{1, 0, 0}}, c{{1, 1, 0}};
  EXPECT_NEAR(path_nonlinearity(a, b, c, {}), 3.14159265358979 / 2, 1e-12);
  EXPECT_NEAR(path_nonlinearity(a, b, {{2, 0, 0}}, {0}), 0.0, 1e-12);
}

}  // namespace
}  // namespace impasto
