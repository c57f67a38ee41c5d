#include "embedding/embedding_objective.h"

#include "../test_util.h"
#include "embedding/analytic_fields.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

namespace impasto {
namespace {

// A random camera (perspective or orthographic, random orientation) looking at a random stroke
// of n pixels near the frame centre, with random depths around the torus it looks at.
struct RandomProblem {
  Camera camera = test::camera_at(Vec3(0.0), 320, 240);
  std::vector<ViewRay> rays;
  Eigen::VectorXd t;
};

RandomProblem random_problem(std::mt19937& rng, int n, bool perspective) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  BlenderCameraParams params = test::camera_params_at(Vec3(0.0), 320, 240, perspective);
  Mat4 rotation = test::random_rotation(rng);
  rotation[3] = Vec4(-6.0 * Vec3(rotation[2]), 1.0);  // eye 6 units back along its +z axis
  params.world_from_camera = rotation;
  RandomProblem problem;
  problem.camera = Camera::from_blender(params);
  Vec2 pixel(160.0 + 40.0 * (u(rng) - 0.5), 120.0 + 40.0 * (u(rng) - 0.5));
  problem.t.resize(n);
  for (int i = 0; i < n; ++i) {
    problem.rays.push_back(view_ray(problem.camera, pixel));
    problem.t[i] = 6.0 + 1.5 * (u(rng) - 0.5);
    pixel += Vec2(4.0 + 8.0 * u(rng), 12.0 * (u(rng) - 0.5));
  }
  return problem;
}

using Term = std::function<double(const Eigen::VectorXd&, Eigen::VectorXd*)>;

// max_i |analytic dE/dt_i - central difference| relative to max(1, |gradient|).
double gradient_error(const Term& term, const Eigen::VectorXd& t) {
  Eigen::VectorXd analytic;
  term(t, &analytic);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    const double h = 1e-6;
    Eigen::VectorXd plus = t, minus = t;
    plus[i] += h, minus[i] -= h;
    const double numeric = (term(plus, nullptr) - term(minus, nullptr)) / (2.0 * h);
    worst = std::max(worst, std::abs(numeric - analytic[i]) / std::max(1.0, std::abs(analytic[i])));
  }
  return worst;
}

TEST(ObjectiveGradient, EachTermMatchesCentralDifferences) {
  std::mt19937 rng(7);
  const TorusField torus(Vec3(0.2, -0.1, 0.0), 1.5, 0.5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const bool perspective = trial % 2 == 0;
    const int n = 3 + trial % 9;
    RandomProblem problem = random_problem(rng, n, perspective);
    ObjectiveTerms terms;
    for (int i = 0; i < n; ++i) {
      terms.level_weight.push_back(u(rng) < 0.3 ? 0.0 : 0.5 + u(rng));
      terms.level.push_back(0.3 * (u(rng) - 0.5));
    }
    terms.angle_weight = 0.1 + u(rng);
    terms.length_weight = 0.05 + u(rng);
    if (trial % 3 == 0) terms.fixed_first = problem.rays[0].at(problem.t[0]) + Vec3(0.3, -0.2, 0.1);
    const EmbeddingObjective objective(torus, problem.rays, terms);
    SCOPED_TRACE("trial " + std::to_string(trial));
    EXPECT_LT(gradient_error([&](auto& t, auto* g) { return objective.level_term(t, g); }, problem.t), 1e-5);
    EXPECT_LT(gradient_error([&](auto& t, auto* g) { return objective.angle_term(t, g); }, problem.t), 1e-5);
    EXPECT_LT(gradient_error([&](auto& t, auto* g) { return objective.length_term(t, g); }, problem.t), 1e-5);
    Term total = [&](const Eigen::VectorXd& t, Eigen::VectorXd* g) {
      Eigen::VectorXd scratch;
      return objective(t, g ? *g : scratch);
    };
    EXPECT_LT(gradient_error(total, problem.t), 1e-5);
  }
}

TEST(ObjectiveGradient, TotalIsTheWeightedSumOfTheTerms) {
  std::mt19937 rng(3);
  const SphereField sphere(Vec3(0.0), 1.0);
  RandomProblem problem = random_problem(rng, 8, true);
  ObjectiveTerms terms;
  terms.level_weight.assign(8, 1.0);
  terms.level.assign(8, 0.1);
  terms.angle_weight = 0.1;
  terms.length_weight = 0.05;
  const EmbeddingObjective objective(sphere, problem.rays, terms);
  Eigen::VectorXd g;
  const double total = objective(problem.t, g);
  EXPECT_NEAR(total,
              objective.level_term(problem.t, nullptr) + 0.1 * objective.angle_term(problem.t, nullptr) +
                  0.05 * objective.length_term(problem.t, nullptr),
              1e-12 * std::max(1.0, total));
}

TEST(ObjectiveGradient, CoincidentPointsGiveFiniteValues) {
  // Two rays through the same pixel at the same depth: a zero-length segment.
  const Camera camera = test::camera_at(Vec3(0, 0, 5), 160, 120);
  const SphereField sphere(Vec3(0.0), 1.0);
  std::vector<ViewRay> rays{view_ray(camera, {70, 60}), view_ray(camera, {80, 60}),
                            view_ray(camera, {80, 60}), view_ray(camera, {90, 62})};
  ObjectiveTerms terms;
  terms.level_weight.assign(4, 1.0);
  terms.level.assign(4, 0.0);
  terms.angle_weight = 0.1;
  terms.length_weight = 0.05;
  const EmbeddingObjective objective(sphere, rays, terms);
  Eigen::VectorXd t(4), g;
  t << 4.0, 4.1, 4.1, 4.2;
  const double e = objective(t, g);
  EXPECT_TRUE(std::isfinite(e));
  EXPECT_TRUE(g.allFinite());
}

TEST(ObjectiveGradient, MismatchedSizesAreRejected) {
  const SphereField sphere(Vec3(0.0), 1.0);
  const Camera camera = test::camera_at(Vec3(0, 0, 5), 160, 120);
  ObjectiveTerms terms;
  terms.level_weight = {1.0};
  terms.level = {0.0, 0.0};
  EXPECT_THROW(EmbeddingObjective(sphere, {view_ray(camera, {1, 1})}, terms), std::invalid_argument);
  terms.level = {0.0};
  terms.angle_weight = -1.0;
  EXPECT_THROW(EmbeddingObjective(sphere, {view_ray(camera, {1, 1})}, terms), std::invalid_argument);
}

}  // namespace
}  // namespace impasto
