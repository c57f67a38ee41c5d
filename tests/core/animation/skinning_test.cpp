#include "animation/skinning.h"

#include "proxy_meshes.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <tuple>

namespace impasto {
namespace {

using test::bend_at;
using test::bent;
using test::cylinder;

glm::dmat3 random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const Vec3 axis = glm::normalize(Vec3(normal(rng), normal(rng), normal(rng)));
  return glm::dmat3(glm::rotate(glm::dmat4(1.0), 0.5 + 2.0 * std::abs(normal(rng)), axis));
}

// Points on, near and away from the cylinder of radius 0.5 and length 4 (z in [0, 4]).
std::vector<Vec3f> points_around_cylinder(std::mt19937& rng, int count, double max_offset) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3f> points;
  for (int k = 0; k < count; ++k) {
    const double angle = 2.0 * std::acos(-1.0) * u(rng), z = 0.1 + 3.8 * u(rng);
    const double radius = 0.5 + max_offset * (k % 3 == 0 ? 0.0 : (2.0 * u(rng) - 0.6));
    points.emplace_back(radius * std::cos(angle), radius * std::sin(angle), z);
  }
  return points;
}

double max_distance(const std::vector<Vec3f>& a, const std::vector<Vec3>& b) {
  double m = 0.0;
  for (size_t k = 0; k < a.size(); ++k) m = std::max(m, glm::length(Vec3(a[k]) - b[k]));
  return m;
}

TEST(ClosestTriangle, MatchesBruteForce) {
  const test::TriangleMesh mesh = cylinder(0.5, 4.0, 16, 12);
  const TriangleTree tree(mesh.vertices, mesh.triangles);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.5, 5.5);
  for (int s = 0; s < 500; ++s) {
    const Vec3 p(u(rng) * 0.4, u(rng) * 0.4, u(rng));
    double best = std::numeric_limits<double>::infinity();
    for (const auto& t : mesh.triangles) {
      const Vec3 &a = mesh.vertices[size_t(t[0])], &b = mesh.vertices[size_t(t[1])], &c = mesh.vertices[size_t(t[2])];
      const Vec3 w = closest_barycentric(p, a, b, c);
      best = std::min(best, glm::length(w.x * a + w.y * b + w.z * c - p));
    }
    const ClosestTriangle hit = tree.closest(p);
    EXPECT_NEAR(hit.distance, best, 1e-12);
    EXPECT_NEAR(hit.barycentric.x + hit.barycentric.y + hit.barycentric.z, 1.0, 1e-12);
    EXPECT_GE(std::min({hit.barycentric.x, hit.barycentric.y, hit.barycentric.z}), 0.0);
  }
}

TEST(Procrustes, RecoversRigidMotionsAndNeverReflects) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const glm::dmat3 rotation = random_rotation(rng);
    const Vec3 translation(u(rng), u(rng), u(rng));
    std::vector<Vec3> rest, posed, mirrored;
    const int count = 3 + trial % 6;
    for (int k = 0; k < count; ++k) {
      rest.emplace_back(u(rng), u(rng), trial % 2 ? 0.0 : u(rng));  // planar rings too
      posed.push_back(rotation * rest.back() + translation);
      mirrored.push_back(Vec3(-posed.back().x, posed.back().y, posed.back().z));
    }
    const Affine3 m = procrustes_rigid_motion(rest.data(), posed.data(), count);
    for (int k = 0; k < count; ++k) EXPECT_LT(glm::length(m * Vec4(rest[size_t(k)], 1.0) - posed[size_t(k)]), 1e-9);
    const Affine3 r = procrustes_rigid_motion(rest.data(), mirrored.data(), count);
    EXPECT_NEAR(glm::determinant(glm::dmat3(r[0], r[1], r[2])), 1.0, 1e-12);
  }
  // Noisy, planar, isotropic and mirrored rings: the same rotation as Kabsch by Eigen's
  // JacobiSVD with the determinant correction.
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Vec3> rest, posed;
    const int count = 4 + trial % 7;
    const glm::dmat3 rotation = random_rotation(rng);
    for (int k = 0; k < count; ++k) {
      const double angle = 6.283185307179586 * k / count;
      rest.push_back(trial % 3 == 0 ? Vec3(std::cos(angle), std::sin(angle), 0.0)  // regular ring
                                    : Vec3(u(rng), u(rng), trial % 3 == 1 ? 0.0 : u(rng)));
      posed.push_back(rotation * rest.back() + 0.3 * Vec3(u(rng), u(rng), u(rng)));
      if (trial % 4 == 3) posed.back().x = -posed.back().x;  // mirrored: det H < 0
    }
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    Vec3 cr(0.0), cp(0.0);
    for (int k = 0; k < count; ++k) cr += rest[size_t(k)] / double(count), cp += posed[size_t(k)] / double(count);
    for (int k = 0; k < count; ++k) {
      const Vec3 r = rest[size_t(k)] - cr, p = posed[size_t(k)] - cp;
      h += Eigen::Vector3d(r.x, r.y, r.z) * Eigen::Vector3d(p.x, p.y, p.z).transpose();
    }
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
    d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
    const Eigen::Matrix3d expected = svd.matrixV() * d * svd.matrixU().transpose();
    const Affine3 m = procrustes_rigid_motion(rest.data(), posed.data(), count);
    for (int c = 0; c < 3; ++c)
      for (int row = 0; row < 3; ++row) EXPECT_NEAR(m[c][row], expected(row, c), 1e-7) << trial;
  }
  // Degenerate: one point moves by its translation; collinear points turn the shortest way.
  const Vec3 single(1.0, 2.0, 3.0), moved(2.0, 2.0, 2.0);
  EXPECT_LT(glm::length(procrustes_rigid_motion(&single, &moved, 1) * Vec4(single, 1.0) - moved), 1e-15);
  const Vec3 line_rest[3] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  const Vec3 line_posed[3] = {{0, 0, 1}, {0, 1, 1}, {0, 2, 1}};
  const Affine3 line = procrustes_rigid_motion(line_rest, line_posed, 3);
  for (int k = 0; k < 3; ++k) EXPECT_LT(glm::length(line * Vec4(line_rest[k], 1.0) - line_posed[k]), 1e-12);
  EXPECT_LT(glm::length(line * Vec4(0.0, 0.0, 1.0, 1.0) - Vec3(0.0, 0.0, 2.0)), 1e-12);  // z kept
}

TEST(Skinning, RigidMotionOfTheProxyMovesPointsRigidly) {
  const test::TriangleMesh mesh = cylinder(0.5, 4.0, 24, 30);
  const SkinningProxy proxy(mesh.vertices, mesh.triangles);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<Vec3f> points = points_around_cylinder(rng, 3000, 0.5);
  for (int k = 0; k < 200; ++k) points.emplace_back(u(rng), u(rng), u(rng));  // far away too
  const SkinBinding binding = proxy.bind(points);
  for (int trial = 0; trial < 5; ++trial) {
    const glm::dmat3 rotation = random_rotation(rng);
    const Vec3 translation(u(rng), u(rng), u(rng));
    std::vector<Vec3> posed_vertices, expected;
    for (const Vec3& v : mesh.vertices) posed_vertices.push_back(rotation * v + translation);
    for (const Vec3f& p : points) expected.push_back(rotation * Vec3(p) + translation);
    const std::vector<Affine3> transforms = proxy.vertex_transforms(posed_vertices);
    EXPECT_LT(max_distance(skin_points(binding, transforms, points), expected), 1e-5);
  }
}

TEST(Skinning, BendDeformsSmoothlyAndKeepsRigidPartsRigid) {
  const test::TriangleMesh mesh = cylinder(0.5, 4.0, 24, 41);  // rings every 0.1
  const SkinningProxy proxy(mesh.vertices, mesh.triangles);
  const double hinge = 2.0, angle = 0.8;
  const std::vector<Affine3> transforms = proxy.vertex_transforms(bent(mesh.vertices, hinge, angle));
  // Lines of points along the cylinder, on the surface and outside it, crossing triangle
  // borders and the hinge. Continuity: with points 1e-5 apart, a jump of even 1e-3 would stretch
  // one step 100 times; the stretch stays bounded (the blend of corner motions is Lipschitz).
  // Away from the hinge the parts move rigidly. (Inside a convex proxy the closest triangle
  // jumps across the medial axis, so points there can jump by a fraction of the local
  // deformation; see skinning.h.)
  for (double offset : {0.0, 0.1, 0.3}) {
    for (double around : {0.0, 0.3, 1.7, 4.0}) {
      for (const auto& [start, end, spacing] : {std::tuple{1.7, 2.3, 1e-5}, std::tuple{0.2, 3.8, 1e-3}}) {
        std::vector<Vec3f> line;
        for (double z = start; z <= end; z += spacing)
          line.emplace_back((0.5 + offset) * std::cos(around + z), (0.5 + offset) * std::sin(around + z), z);
        const SkinBinding binding = proxy.bind(line);
        const std::vector<Vec3f> posed = skin_points(binding, transforms, line);
        for (size_t k = 0; k < line.size(); ++k) {
          if (k > 0) {
            ASSERT_LT(glm::length(posed[k] - posed[k - 1]), 8.0 * glm::length(line[k] - line[k - 1])) << k;
          }
          const double z = line[k].z;
          if (z < hinge - 0.25 || z > hinge + 0.25) {
            ASSERT_LT(glm::length(Vec3(posed[k]) - bend_at(Vec3(line[k]), hinge, angle)), 1e-5) << z;
          }
        }
      }
    }
  }
}

TEST(Skinning, PoseToRestToPoseRoundTrip) {
  const test::TriangleMesh mesh = cylinder(0.5, 4.0, 24, 41);
  const SkinningProxy proxy(mesh.vertices, mesh.triangles);
  const std::vector<Vec3> posed_vertices = bent(mesh.vertices, 2.0, 0.8);
  const std::vector<Affine3> transforms = proxy.vertex_transforms(posed_vertices);
  std::mt19937 rng(4);
  std::vector<Vec3f> painted;
  for (const Vec3f& p : points_around_cylinder(rng, 4000, 0.3)) painted.push_back(Vec3f(bend_at(Vec3(p), 2.0, 0.8)));
  // Painted in the pose: bound there, brought to rest, skinned back.
  const SkinBinding binding = proxy.bind_posed(posed_vertices, painted);
  const std::vector<Vec3f> rest = unskin_points(binding, transforms, painted);
  const std::vector<Vec3f> again = skin_points(binding, transforms, rest);
  std::vector<Vec3> expected(painted.begin(), painted.end());
  EXPECT_LT(max_distance(again, expected), 1e-6);
}

TEST(Skinning, DegenerateOneRingsAndUnusedVertices) {
  test::TriangleMesh mesh = cylinder(0.5, 1.0, 8, 3);
  mesh.vertices.emplace_back(5.0, 5.0, 5.0);  // in no triangle
  const SkinningProxy proxy(mesh.vertices, mesh.triangles);
  EXPECT_TRUE(proxy.one_ring(int(mesh.vertices.size()) - 1).empty());
  std::vector<Vec3> posed = mesh.vertices;
  posed.back() = Vec3(6.0, 5.0, 5.0);
  const std::vector<Affine3> transforms = proxy.vertex_transforms(posed);
  EXPECT_LT(glm::length(transforms.back() * Vec4(5.0, 5.0, 5.0, 1.0) - Vec3(6.0, 5.0, 5.0)), 1e-12);
  for (const Affine3& m : transforms)
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 3; ++r) EXPECT_TRUE(std::isfinite(m[c][r]));
}

TEST(Skinning, BadInputIsRejected) {
  const test::TriangleMesh mesh = cylinder(0.5, 1.0, 8, 3);
  const SkinningProxy proxy(mesh.vertices, mesh.triangles);
  const std::vector<Vec3f> points{{0.5f, 0.0f, 0.5f}};
  const SkinBinding binding = proxy.bind(points);
  std::vector<Vec3> fewer(mesh.vertices.begin(), mesh.vertices.end() - 1);
  EXPECT_THROW(proxy.vertex_transforms(fewer), std::invalid_argument);
  EXPECT_THROW(proxy.bind_posed(fewer, points), std::invalid_argument);
  const std::vector<Affine3> transforms = proxy.vertex_transforms(mesh.vertices);
  EXPECT_THROW(skin_points(binding, std::vector<Affine3>(transforms.begin(), transforms.end() - 1), points),
               std::invalid_argument);
  EXPECT_THROW(skin_points(binding, transforms, std::vector<Vec3f>(2, Vec3f(0.0f))), std::invalid_argument);
  SkinBinding broken = binding;
  broken.vertex[0][1] = 1000;
  EXPECT_THROW(skin_points(broken, transforms, points), std::invalid_argument);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(proxy.bind({Vec3f(nan, 0.0f, 0.0f)}), std::invalid_argument);
  std::vector<Vec3> nan_pose = mesh.vertices;
  nan_pose[3].x = double(nan);
  EXPECT_THROW(proxy.vertex_transforms(nan_pose), std::invalid_argument);
  EXPECT_THROW(SkinningProxy(mesh.vertices, {{0, 1, 99}}), std::invalid_argument);
  EXPECT_THROW(SkinningProxy(mesh.vertices, {}), std::invalid_argument);
  // All three corners turned by half a turn the other way cannot be undone: a blend of
  // rotations by +90° and -90° about one axis is singular.
  std::vector<Affine3> opposite(transforms.size(), Affine3(1.0));
  const glm::dmat3 plus(glm::rotate(glm::dmat4(1.0), 1.5707963267948966, Vec3(0, 0, 1)));
  for (size_t v = 0; v < opposite.size(); ++v) {
    const glm::dmat3 r = v % 2 ? plus : glm::transpose(plus);
    for (int c = 0; c < 3; ++c) opposite[v][c] = r[c];
  }
  SkinBinding half = binding;
  half.vertex[0] = {0, 1, 1};
  half.weight[0] = Vec3f(0.5f, 0.25f, 0.25f);
  EXPECT_THROW(unskin_points(half, opposite, points), std::invalid_argument);
}

}  // namespace
}  // namespace impasto
