#include "animation/keyed_points.h"

#include "animation/configuration_interpolation.h"
#include "proxy_meshes.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <stdexcept>

namespace impasto {
namespace {

TEST(KeyedPoints, FusedPoseEqualsBlendThenSkin) {
  const test::TriangleMesh mesh = test::cylinder(0.5, 4.0, 16, 21);
  const SkinningProxy proxy(mesh.vertices, mesh.triangles);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-0.6f, 0.6f);
  const size_t n = 1000;
  std::vector<std::vector<Vec3f>> slots(3, std::vector<Vec3f>(n));
  for (size_t p = 0; p < n; ++p) {
    slots[0][p] = Vec3f(u(rng), u(rng), 2.0f + 3.0f * u(rng));
    slots[1][p] = slots[0][p] + Vec3f(0.1f, 0.0f, 0.0f);
    slots[2][p] = slots[0][p] + Vec3f(u(rng), u(rng), u(rng)) * 0.1f;
  }
  const SkinBinding binding = proxy.bind(slots[0]);
  const std::vector<Affine3> transforms = proxy.vertex_transforms(test::bent(mesh.vertices, 2.0, 0.5));
  const std::vector<const Vec3f*> pointers{slots[0].data(), slots[1].data(), slots[2].data()};
  // The weights of a configuration-space interpolation between three keys.
  const ConfigurationInterpolator interpolator((Eigen::MatrixXd(3, 1) << 0.0, 1.0, 2.0).finished());
  for (double x : {0.0, 0.4, 1.0, 1.7}) {
    const Eigen::VectorXd w = interpolator.weights(Eigen::VectorXd::Constant(1, x));
    std::vector<Vec3f> rest(n), fused(n);
    blend_keyed_points(w, pointers, n, rest.data());
    pose_keyed_points(w, pointers, binding, transforms, fused.data());
    const std::vector<Vec3f> posed = skin_points(binding, transforms, rest);
    for (size_t p = 0; p < n; ++p) EXPECT_LT(glm::length(posed[p] - fused[p]), 1e-5f);
    if (x == 1.0) {
      for (size_t p = 0; p < n; ++p) EXPECT_EQ(rest[p], slots[1][p]);  // exact at the key
    }
  }
}

TEST(KeyedPoints, OpacityAndBadInput) {
  EXPECT_DOUBLE_EQ(keyed_opacity((Eigen::VectorXd(2) << 0.25, 0.75).finished(), {0.0, 1.0}), 0.75);
  EXPECT_EQ(keyed_opacity((Eigen::VectorXd(2) << -0.1, 1.1).finished(), {0.0, 1.0}), 1.0);
  EXPECT_THROW(keyed_opacity(Eigen::VectorXd::Ones(3), {0.0, 1.0}), std::invalid_argument);
  std::vector<Vec3f> a(4, Vec3f(1.0f)), out(4);
  EXPECT_THROW(blend_keyed_points(Eigen::VectorXd::Ones(2), {a.data()}, 4, out.data()), std::invalid_argument);
  EXPECT_THROW(blend_keyed_points(Eigen::VectorXd::Constant(1, std::numeric_limits<double>::quiet_NaN()),
                                  {a.data()}, 4, out.data()),
               std::invalid_argument);
  EXPECT_THROW(blend_keyed_points(Eigen::VectorXd::Ones(1), {nullptr}, 4, out.data()), std::invalid_argument);
}

}  // namespace
}  // namespace impasto
