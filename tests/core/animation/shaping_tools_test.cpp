#include "animation/shaping_tools.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace impasto {
namespace {

TEST(ShapingFalloff, IsOneOnThePathAndFallsSmoothlyToZeroAtTheRadius) {
  EXPECT_EQ(shaping_falloff(0.0), 1.0);
  EXPECT_EQ(shaping_falloff(1.0), 0.0);
  EXPECT_EQ(shaping_falloff(1.5), 0.0);
  const double h = 1e-6;
  EXPECT_NEAR((shaping_falloff(h) - shaping_falloff(0.0)) / h, 0.0, 1e-5);
  EXPECT_NEAR((shaping_falloff(1.0) - shaping_falloff(1.0 - h)) / h, 0.0, 1e-5);
  double previous = 1.0;
  for (double r = 1e-3; r <= 1.2; r += 1e-3) {
    const double c = shaping_falloff(r);
    EXPECT_LE(c, previous);
    EXPECT_LT(previous - c, 2e-3);  // slope at most 1.5
    previous = c;
  }
}

TEST(Smudge, MovesPointsAlongThePathByTheFalloffAndLeavesFarPointsAlone) {
  const ToolPath path({{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {2.0, 1.0, 0.0}});
  const double radius = 0.3, distance = 0.05;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.5, 2.5);
  std::vector<Vec3f> points;
  for (int k = 0; k < 4000; ++k) points.emplace_back(u(rng), u(rng) * 0.5, u(rng) * 0.2);
  const std::vector<Vec3f> moved = smudge_points(points, path, radius, distance);
  for (size_t k = 0; k < points.size(); ++k) {
    const ToolPathPoint c = path.closest(Vec3(points[k]), radius);
    const Vec3 d = Vec3(moved[k]) - Vec3(points[k]);
    if (c.distance >= radius) {
      EXPECT_EQ(moved[k], points[k]);
    } else {
      EXPECT_NEAR(glm::length(d), distance * shaping_falloff(c.distance / radius), 1e-6);
      EXPECT_GT(glm::dot(d, c.direction), -1e-9);
    }
  }
  // Along a straight path the direction is the path's.
  const ToolPath straight({{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {2.0, 0.0, 0.0}});
  const std::vector<Vec3f> on = smudge_points({Vec3f(0.3f, 0.0f, 0.0f)}, straight, radius, distance);
  EXPECT_NEAR(on[0].x, 0.35f, 1e-6f);
}

TEST(Smudge, DisplacementIsContinuousAcrossTheRadiusAndAlongThePath) {
  const ToolPath path({{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {1.5, 0.8, 0.0}});
  // A line of points crossing the tool's radius, and one running along the bent path.
  for (double y0 : {0.0, 0.1}) {
    std::vector<Vec3f> line;
    for (double s = -1.0; s <= 2.5; s += 1e-3) line.emplace_back(float(s), float(y0 + 0.2 * s), 0.05f);
    const std::vector<Vec3f> moved = smudge_points(line, path, 0.4, 0.1);
    for (size_t k = 1; k < line.size(); ++k) {
      const double jump = glm::length((moved[k] - line[k]) - (moved[k - 1] - line[k - 1]));
      ASSERT_LT(jump, 2e-3) << k;
    }
  }
}

TEST(Expansion, MovesAlongTheGivenNormals) {
  const ToolPath brush({{0.0, 0.0, 0.0}});  // a one-point path: a spherical brush
  std::vector<Vec3f> points, normals;
  for (double x = -1.0; x <= 1.0; x += 1e-3) points.emplace_back(float(x), 0.0f, 0.0f), normals.emplace_back(0.0f, 0.0f, 2.0f);
  const std::vector<Vec3f> moved = expand_points(points, normals, brush, 0.5, 0.2);
  for (size_t k = 0; k < points.size(); ++k) {
    EXPECT_EQ(moved[k].x, points[k].x);
    EXPECT_NEAR(moved[k].z, 0.2 * shaping_falloff(std::abs(points[k].x) / 0.5), 1e-6);
    if (k > 0) {
      ASSERT_LT(std::abs(moved[k].z - moved[k - 1].z), 1e-3);
    }
  }
}

TEST(ShapingTools, BadInputIsRejected) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(ToolPath({}), std::invalid_argument);
  EXPECT_THROW(ToolPath({{0.0, double(nan), 0.0}}), std::invalid_argument);
  const ToolPath point({{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}});
  EXPECT_FALSE(point.has_direction());
  EXPECT_THROW(smudge_points({Vec3f(0.0f)}, point, 1.0, 1.0), std::invalid_argument);
  const ToolPath path({{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}});
  EXPECT_THROW(smudge_points({Vec3f(0.0f)}, path, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(smudge_points({Vec3f(0.0f)}, path, 1.0, double(nan)), std::invalid_argument);
  EXPECT_THROW(smudge_points({Vec3f(nan)}, path, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(expand_points({Vec3f(0.0f)}, {}, path, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(expand_points({Vec3f(0.0f)}, {Vec3f(0.0f)}, path, 1.0, 1.0), std::invalid_argument);
  // A zero normal far from the tool does not matter.
  EXPECT_NO_THROW(expand_points({Vec3f(5.0f)}, {Vec3f(0.0f)}, path, 1.0, 1.0));
}

}  // namespace
}  // namespace impasto
