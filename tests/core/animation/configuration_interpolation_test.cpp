#include "animation/configuration_interpolation.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace impasto {
namespace {

Eigen::MatrixXd random_keys(int n, int dims, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd keys(n, dims);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < dims; ++d) keys(i, d) = u(rng);
  return keys;
}

Eigen::VectorXd random_point(int dims, std::mt19937& rng, double extent = 1.3) {
  std::uniform_real_distribution<double> u(-extent, extent);
  Eigen::VectorXd x(dims);
  for (int d = 0; d < dims; ++d) x(d) = u(rng);
  return x;
}

Eigen::VectorXd at(double x) { return Eigen::VectorXd::Constant(1, x); }

Eigen::MatrixXd keys_1d(const std::vector<double>& x) {
  Eigen::MatrixXd keys(Eigen::Index(x.size()), 1);
  for (size_t i = 0; i < x.size(); ++i) keys(Eigen::Index(i), 0) = x[i];
  return keys;
}

TEST(SmoothStep, IsC1AndSymmetricWithSlopeAtMostOneOverOneMinusGamma) {
  const double gamma = 0.2, h = 1e-7;
  EXPECT_EQ(smooth_step(0.0, gamma), 0.0);
  EXPECT_EQ(smooth_step(1.0, gamma), 1.0);
  EXPECT_NEAR(smooth_step(0.5, gamma), 0.5, 1e-15);
  double max_slope = 0.0;
  for (double t = -0.1; t <= 1.1; t += 1e-3) {
    EXPECT_NEAR(smooth_step(t, gamma) + smooth_step(1.0 - t, gamma), 1.0, 1e-12) << t;
    max_slope = std::max(max_slope, (smooth_step(t + h, gamma) - smooth_step(t - h, gamma)) / (2 * h));
  }
  EXPECT_NEAR(max_slope, 1.0 / (1.0 - gamma), 1e-6);
  // Value and slope continuous where the pieces meet.
  for (double joint : {0.0, gamma, 1.0 - gamma, 1.0}) {
    EXPECT_NEAR(smooth_step(joint - h, gamma), smooth_step(joint + h, gamma), 1e-6) << joint;
    const double left = (smooth_step(joint, gamma) - smooth_step(joint - 1e-6, gamma)) / 1e-6;
    const double right = (smooth_step(joint + 1e-6, gamma) - smooth_step(joint, gamma)) / 1e-6;
    EXPECT_NEAR(left, right, 1e-4) << joint;
  }
}

TEST(ConfigurationInterpolation, ExactAtKeysAndWeightsSumToOne) {
  std::mt19937 rng(3);
  for (int dims : {1, 2, 5, 30}) {
    const Eigen::MatrixXd keys = random_keys(12, dims, rng);
    const ConfigurationInterpolator interpolator(keys);
    for (int j = 0; j < keys.rows(); ++j) {
      const Eigen::VectorXd w = interpolator.weights(keys.row(j).transpose());
      for (int k = 0; k < keys.rows(); ++k) EXPECT_NEAR(w(k), k == j ? 1.0 : 0.0, 1e-12) << dims;
    }
    for (int s = 0; s < 50; ++s)
      EXPECT_NEAR(interpolator.weights(random_point(dims, rng)).sum(), 1.0, 1e-12);
  }
}

TEST(ConfigurationInterpolation, ContinuousInTheQueryPoint) {
  std::mt19937 rng(5);
  for (int dims : {1, 2, 4}) {
    const Eigen::MatrixXd keys = random_keys(9, dims, rng);
    const ConfigurationInterpolator interpolator(keys);
    // Walk along random lines in tiny steps: a jump of the interpolant would show as a large
    // change over one step.
    for (int line = 0; line < 10; ++line) {
      const Eigen::VectorXd start = random_point(dims, rng), end = random_point(dims, rng);
      Eigen::VectorXd previous = interpolator.weights(start);
      const int steps = 20000;  // steps of about 1e-4
      for (int s = 1; s <= steps; ++s) {
        const Eigen::VectorXd w = interpolator.weights(start + (end - start) * (double(s) / steps));
        ASSERT_LT((w - previous).cwiseAbs().maxCoeff(), 0.02)
            << "dims " << dims << " step " << s;
        previous = w;
      }
    }
  }
}

TEST(ConfigurationInterpolation, ContinuousInTheKeyPositions) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int dims : {1, 3}) {
    const Eigen::MatrixXd keys = random_keys(8, dims, rng);
    Eigen::VectorXd values(8);
    for (int i = 0; i < 8; ++i) values(i) = normal(rng);
    const ConfigurationInterpolator base(keys);
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::MatrixXd moved = keys;
      const int key = trial % 8;
      for (int d = 0; d < dims; ++d) moved(key, d) += 1e-7 * normal(rng);
      const ConfigurationInterpolator perturbed(moved);
      for (int s = 0; s < 20; ++s) {
        // Queries anywhere, and right at the moved key.
        const Eigen::VectorXd x = s == 0 ? Eigen::VectorXd(keys.row(key).transpose()) : random_point(dims, rng);
        EXPECT_NEAR(base.weights(x).dot(values), perturbed.weights(x).dot(values), 1e-4);
      }
    }
  }
}

TEST(ConfigurationInterpolation, IndependentOfDimensionsOrthogonalToTheKeys) {
  std::mt19937 rng(11);
  const Eigen::MatrixXd keys2 = random_keys(7, 2, rng);
  // The same keys with a third coordinate that all keys share.
  Eigen::MatrixXd keys3(7, 3);
  keys3 << keys2, Eigen::VectorXd::Constant(7, 0.4);
  const ConfigurationInterpolator flat(keys2), lifted(keys3);
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd x = random_point(2, rng);
    const Eigen::VectorXd w = flat.weights(x);
    for (double z : {-3.0, 0.4, 0.9, 25.0}) {
      Eigen::VectorXd x3(3);
      x3 << x, z;
      EXPECT_LT((lifted.weights(x3) - w).cwiseAbs().maxCoeff(), 1e-10) << z;
    }
  }
  // Keys on a tilted plane of R^3: moving the query along the plane's normal changes nothing.
  // (An orthonormal frame: the bumps use Euclidean projections, so the weights are invariant
  // under rigid motions and uniform scaling of the space, not under general affine maps.)
  const Eigen::Vector3d u = Eigen::Vector3d(1.0, 2.0, -0.5).normalized();
  const Eigen::Vector3d v = (Eigen::Vector3d(0.3, -1.0, 1.0) - u.dot(Eigen::Vector3d(0.3, -1.0, 1.0)) * u).normalized();
  const Eigen::Vector3d origin(0.2, 0.1, -0.3);
  const Eigen::Vector3d normal = u.cross(v).normalized();
  Eigen::MatrixXd tilted(7, 3);
  for (int i = 0; i < 7; ++i) tilted.row(i) = (origin + keys2(i, 0) * u + keys2(i, 1) * v).transpose();
  const ConfigurationInterpolator on_plane(tilted);
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd p = random_point(2, rng);
    const Eigen::Vector3d x = origin + p(0) * u + p(1) * v;
    const Eigen::VectorXd w = on_plane.weights(x);
    EXPECT_LT((on_plane.weights(x + 2.5 * normal) - w).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((w - flat.weights(p)).cwiseAbs().maxCoeff(), 1e-9);  // and invariant under rigid motions
  }
}

TEST(ConfigurationInterpolation, LevelsOffOutsideTheKeys) {
  const std::vector<double> x{0.0, 1.0, 3.0, 4.0, 7.0};
  const Eigen::VectorXd y = (Eigen::VectorXd(5) << 0.3, -1.0, 2.0, 0.5, 1.5).finished();
  const ConfigurationInterpolator interpolator(keys_1d(x));
  for (double q : {7.0, 7.5, 10.0, 1e3})
    EXPECT_NEAR(interpolator.weights(at(q)).dot(y), 1.5, 1e-12) << q;
  for (double q : {0.0, -0.5, -10.0, -1e3})
    EXPECT_NEAR(interpolator.weights(at(q)).dot(y), 0.3, 1e-12) << q;
  // Zero slope at the extreme keys, hence no overshoot just inside them either.
  const double h = 1e-5;
  EXPECT_NEAR((interpolator.weights(at(7.0)).dot(y) - interpolator.weights(at(7.0 - h)).dot(y)) / h, 0.0, 1e-3);
  EXPECT_NEAR((interpolator.weights(at(h)).dot(y) - interpolator.weights(at(0.0)).dot(y)) / h, 0.0, 1e-3);
}

TEST(ConfigurationInterpolation, NoSteppingOnFiveRegularKeys) {
  // Figure 4.5: five regularly spaced keys on a line. The bumps alone step (zero slope at
  // every key); with the estimated gradients the slope stays near the ramp's between the
  // outer keys.
  const ConfigurationInterpolator interpolator(keys_1d({0.0, 1.0, 2.0, 3.0, 4.0}));
  const Eigen::VectorXd y = (Eigen::VectorXd(5) << 0.0, 1.0, 2.0, 3.0, 4.0).finished();
  const double h = 1e-5;
  double min_slope = 1e9, min_bump_slope = 1e9, previous = -1.0;
  for (double x = 1.0; x <= 3.0; x += 0.01) {
    const double value = interpolator.weights(at(x)).dot(y);
    EXPECT_GT(value, previous);  // monotone
    previous = value;
    min_slope = std::min(min_slope, (interpolator.weights(at(x + h)).dot(y) - interpolator.weights(at(x - h)).dot(y)) / (2 * h));
    min_bump_slope = std::min(min_bump_slope, (interpolator.bumps(at(x + h)).dot(y) - interpolator.bumps(at(x - h)).dot(y)) / (2 * h));
  }
  EXPECT_GT(min_slope, 0.5);
  EXPECT_LT(min_bump_slope, 0.01);  // what Eq. 4.5's gradients remove
}

TEST(ConfigurationInterpolation, UniformScaleOfTheSpaceChangesNothing) {
  std::mt19937 rng(13);
  const Eigen::MatrixXd keys = random_keys(10, 3, rng);
  const ConfigurationInterpolator unit(keys), scaled(keys * 250.0);
  const Eigen::VectorXd per_dimension = (Eigen::VectorXd(3) << 2.0, 0.5, 3.0).finished();
  const ConfigurationInterpolator rescaled(keys, per_dimension);
  const ConfigurationInterpolator prescaled(keys * per_dimension.asDiagonal());
  for (int s = 0; s < 30; ++s) {
    const Eigen::VectorXd x = random_point(3, rng);
    EXPECT_LT((unit.weights(x) - scaled.weights(250.0 * x)).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((rescaled.weights(x) - prescaled.weights(x.cwiseProduct(per_dimension))).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(ConfigurationInterpolation, OneAndTwoKeys) {
  const ConfigurationInterpolator one(keys_1d({2.0}));
  EXPECT_EQ(one.weights(at(-5.0))(0), 1.0);
  const ConfigurationInterpolator two(keys_1d({0.0, 1.0}));
  EXPECT_NEAR(two.weights(at(0.5))(0), 0.5, 1e-12);
  EXPECT_NEAR(two.weights(at(0.25)).sum(), 1.0, 1e-12);
}

TEST(ConfigurationInterpolation, BadInputIsRejected) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ConfigurationInterpolator(Eigen::MatrixXd(0, 2)), std::invalid_argument);
  EXPECT_THROW(ConfigurationInterpolator(Eigen::MatrixXd(3, 0)), std::invalid_argument);
  EXPECT_THROW(ConfigurationInterpolator(keys_1d({0.0, nan})), std::invalid_argument);
  EXPECT_THROW(ConfigurationInterpolator(keys_1d({0.0, 1.0, 0.0})), std::invalid_argument);
  const ConfigurationInterpolator ok(keys_1d({0.0, 1.0}));
  EXPECT_THROW(ok.weights(Eigen::VectorXd::Zero(2)), std::invalid_argument);
  EXPECT_THROW(ok.weights(at(nan)), std::invalid_argument);
  EXPECT_THROW(ok.bumps(at(std::numeric_limits<double>::infinity())), std::invalid_argument);
  EXPECT_THROW(ConfigurationInterpolator(keys_1d({0.0, 1.0}), Eigen::VectorXd::Ones(2)), std::invalid_argument);
  EXPECT_THROW(ConfigurationInterpolator(keys_1d({0.0, 1.0}), Eigen::VectorXd::Zero(1)), std::invalid_argument);
  InterpolationParameters bad;
  bad.gamma = 0.7;
  EXPECT_THROW(ConfigurationInterpolator(keys_1d({0.0, 1.0}), Eigen::VectorXd(), bad), std::invalid_argument);
}

}  // namespace
}  // namespace impasto
