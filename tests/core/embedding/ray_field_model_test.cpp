#include "embedding/ray_field_model.h"

#include "embedding/analytic_fields.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace impasto {
namespace {

// f along a ray as a quadratic with positive curvature: two samples give it exactly (value and
// slope at the nearest sample, the slopes' secant for the curvature), everywhere.
TEST(RayFieldModel, TwoSamplesReproduceAConvexQuadratic) {
  const auto f = [](double t) { return 0.3 - 0.8 * (t - 4.0) + 0.6 * (t - 4.0) * (t - 4.0); };
  const auto df = [](double t) { return -0.8 + 1.2 * (t - 4.0); };
  RayFieldModel model(1);
  model.add(0, {4.1, f(4.1), df(4.1)});
  model.add(0, {4.4, f(4.4), df(4.4)});
  for (double t = 3.0; t <= 6.0; t += 0.125) {
    double value, slope;
    model.evaluate(0, t, &value, &slope);
    EXPECT_NEAR(value, f(t), 1e-12) << t;
    EXPECT_NEAR(slope, df(t), 1e-12) << t;
  }
  EXPECT_NEAR(model.distance_to_sample(0, 4.0), 0.1, 1e-12);
  EXPECT_NEAR(model.distance_to_sample(0, 4.3), 0.1, 1e-12);
  EXPECT_EQ(RayFieldModel(1).distance_to_sample(0, 4.0), INFINITY);
}

// On a real field the model is exact at each sample, and close between samples; a ray with a
// single sample borrows its curvature from its neighbour.
TEST(RayFieldModel, ExactAtSamplesAndCloseBetween) {
  const SphereField sphere(Vec3(0.0), 1.0);
  // Two parallel rays passing the sphere at 1.1 and 1.102 from its centre (misses).
  const ViewRay a{Vec3(1.1, 0.0, 5.0), Vec3(0.0, 0.0, -1.0), 0.1, 100.0};
  const ViewRay b{Vec3(1.102, 0.0, 5.0), Vec3(0.0, 0.0, -1.0), 0.1, 100.0};
  RayFieldModel model(2);
  for (double t : {4.7, 4.9, 5.1, 5.3}) model.sample(sphere, 0, a, t);
  model.sample(sphere, 1, b, 5.02);
  for (double t : {4.7, 4.9, 5.1, 5.3}) {
    double value, slope;
    model.evaluate(0, t, &value, &slope);
    const FieldSample s = sphere.sample(a.at(t));
    EXPECT_DOUBLE_EQ(value, s.value);
    EXPECT_DOUBLE_EQ(slope, glm::dot(s.gradient, a.direction));
  }
  for (double t = 4.7; t <= 5.3; t += 0.01) {
    double value, slope;
    model.evaluate(0, t, &value, &slope);
    EXPECT_NEAR(value, sphere.value(a.at(t)), 1e-3) << t;
    model.evaluate(1, t, &value, &slope);
    EXPECT_NEAR(value, sphere.value(b.at(t)), 1e-2) << t;
    EXPECT_NEAR(slope, glm::dot(sphere.sample(b.at(t)).gradient, b.direction), 5e-2) << t;
  }
  // Non-finite samples are ignored.
  model.add(1, {5.2, NAN, 0.0});
  EXPECT_EQ(model.sample_count(1), 1u);
}


// Between two samples the model is the cubic Hermite interpolant: a cubic is reproduced
// exactly there, in value and slope.
TEST(RayFieldModel, ReproducesACubicBetweenSamples) {
  const auto f = [](double t) { return 0.2 + 0.5 * (t - 4.0) - 0.7 * std::pow(t - 4.0, 2) + 0.9 * std::pow(t - 4.0, 3); };
  const auto df = [](double t) { return 0.5 - 1.4 * (t - 4.0) + 2.7 * std::pow(t - 4.0, 2); };
  RayFieldModel model(1);
  for (double t : {3.8, 4.05, 4.5}) model.add(0, {t, f(t), df(t)});
  for (double t = 3.8; t <= 4.5; t += 0.01) {
    double value, slope;
    model.evaluate(0, t, &value, &slope);
    EXPECT_NEAR(value, f(t), 1e-12) << t;
    EXPECT_NEAR(slope, df(t), 1e-11) << t;
  }
}

// The solve's strong Wolfe line searches need E to be continuously differentiable: the model
// is continuous in value and slope along t, at its samples and between them, also for samples
// of a field with kinks (a mesh proxy's f along a ray) and for a ray with a single sample.
TEST(RayFieldModel, ContinuousInValueAndSlope) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RayFieldModel model(2);
  std::vector<double> ts;
  for (int k = 0; k < 12; ++k) {
    const double t = 5.0 + u(rng);
    ts.push_back(t);
    model.add(0, {t, 0.3 * u(rng), u(rng)});  // values and slopes of no smooth function
  }
  model.add(1, {5.0, 0.1, -0.3});
  std::sort(ts.begin(), ts.end());
  for (size_t k = 0; k + 1 < 12; ++k) ts.push_back(0.5 * (ts[k] + ts[k + 1]));  // halfway
  ts.push_back(3.5), ts.push_back(6.5);  // beyond the samples
  const double eps = 1e-9;
  for (size_t ray : {size_t(0), size_t(1)})
    for (double t : ts) {
      double v0, s0, v1, s1;
      model.evaluate(ray, t - eps, &v0, &s0);
      model.evaluate(ray, t + eps, &v1, &s1);
      // The slope of the model between close samples can be large, its second derivative too:
      // bounds that any jump (of the order of the data, 0.1-1) would break by far.
      EXPECT_LT(std::abs(v1 - v0), 1e-5) << "ray " << ray << " t " << t;
      EXPECT_LT(std::abs(s1 - s0), 1e-3) << "ray " << ray << " t " << t;
    }
}

}  // namespace
}  // namespace impasto
