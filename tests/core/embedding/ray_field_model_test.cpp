#include "embedding/ray_field_model.h"

#include "embedding/analytic_fields.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace impasto
