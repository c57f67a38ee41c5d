#include "embedding/embedding_objective.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace impasto {

EmbeddingObjective::EmbeddingObjective(const CanvasField& field, std::vector<ViewRay> rays,
                                       ObjectiveTerms terms)
    : field_(field), rays_(std::move(rays)), terms_(std::move(terms)) {
  const size_t n = rays_.size();
  if (terms_.level_weight.size() != n || terms_.level.size() != n)
    throw std::invalid_argument("objective: " + std::to_string(n) + " rays but " +
                                std::to_string(terms_.level_weight.size()) + " level weights and " +
                                std::to_string(terms_.level.size()) + " levels");
  for (size_t i = 0; i < n; ++i)
    if (!(terms_.level_weight[i] >= 0.0) || !std::isfinite(terms_.level_weight[i]) ||
        !std::isfinite(terms_.level[i]))
      throw std::invalid_argument("objective: level weight or level of point " +
                                  std::to_string(i) + " is negative or not finite");
  if (!(terms_.angle_weight >= 0.0) || !(terms_.length_weight >= 0.0) ||
      !std::isfinite(terms_.angle_weight) || !std::isfinite(terms_.length_weight))
    throw std::invalid_argument("objective: angle and length weights must be finite and >= 0");
  points_.resize(n + 1);
  point_gradient_.resize(n + 1);
  segments_.resize(n + 1);
  segment_lengths_.resize(n + 1);
  segment_inverse_lengths_.resize(n + 1);
}

double EmbeddingObjective::level_term(const Eigen::VectorXd& t, Eigen::VectorXd* gradient) const {
  const int n = point_count();
  if (gradient) gradient->setZero(n);
  double energy = 0.0;
  for (int i = 0; i < n; ++i) {
    const double w = terms_.level_weight[i];
    if (w == 0.0) continue;  // inner hair points: no field query at all
    double value, slope;  // f(p_i) and grad f . d_i (Eq. 3.5)
    if (model_) {
      model_->evaluate(size_t(i), t[i], &value, &slope);
    } else {
      const FieldSample s = field_.sample(rays_[i].at(t[i]));
      ++field_queries_;
      value = s.value, slope = glm::dot(s.gradient, rays_[i].direction);
    }
    const double residual = value - terms_.level[i];
    energy += w * residual * residual;
    // Eq. 3.5 and the chain rule: dE_level/dt_i = 2 w_i (f(p_i) - l_i) (grad f . d_i).
    if (gradient) (*gradient)[i] = 2.0 * w * residual * slope;
  }
  return energy;
}

double EmbeddingObjective::angle_term(const Eigen::VectorXd& t, Eigen::VectorXd* gradient) const {
  const int n = point_count();
  if (gradient) gradient->setZero(n);
  // The sequence the angles run over: p_0 (fixed, if any), then p_1..p_n.
  const int first = terms_.fixed_first ? 1 : 0;
  const int m = n + first;
  if (first) points_[0] = *terms_.fixed_first;
  for (int i = 0; i < n; ++i) points_[first + i] = rays_[i].at(t[i]);
  for (int j = 0; j < m; ++j) point_gradient_[j] = Vec3(0.0);
  const auto scale = [&](int j) { return j < first ? 0.0 : std::abs(t[j - first]); };

  // Each segment's length and direction once (segment k is p_{k+1} - p_k, in the angles k-1
  // and k): with u = a / |a|, D = u_a . u_b and its derivatives need no further division.
  for (int k = 0; k + 1 < m; ++k) {
    const Vec3 segment = points_[k + 1] - points_[k];
    const double length = std::sqrt(glm::dot(segment, segment));
    segment_lengths_[k] = length;
    segment_inverse_lengths_[k] = length > 0.0 ? 1.0 / length : 0.0;  // (0: skipped below)
    segments_[k] = segment * segment_inverse_lengths_[k];
  }
  double energy = 0.0;
  for (int k = 0; k + 2 < m; ++k) {
    const double la = segment_lengths_[k], lb = segment_lengths_[k + 1];
    const double tiny = 1e-12 * (1.0 + scale(k) + scale(k + 1) + scale(k + 2));
    if (!(la > tiny) || !(lb > tiny)) continue;
    const Vec3& ua = segments_[k];
    const Vec3& ub = segments_[k + 1];
    const double D = glm::dot(ua, ub);
    energy += (1.0 - D) * (1.0 - D);
    if (!gradient) continue;
    // dD/da = (u_b - D u_a) / |a|, dD/db = (u_a - D u_b) / |b| (the product rule of lines
    // 757-780, in vector form); d(1 - D)^2 = -2 (1 - D) dD (Eq. 3.7).
    const Vec3 dD_da = (ub - D * ua) * segment_inverse_lengths_[k];
    const Vec3 dD_db = (ua - D * ub) * segment_inverse_lengths_[k + 1];
    const double factor = -2.0 * (1.0 - D);
    point_gradient_[k] -= factor * dD_da;
    point_gradient_[k + 1] += factor * (dD_da - dD_db);
    point_gradient_[k + 2] += factor * dD_db;
  }
  if (gradient)
    for (int i = 0; i < n; ++i) (*gradient)[i] = glm::dot(point_gradient_[first + i], rays_[i].direction);
  return energy;
}

double EmbeddingObjective::length_term(const Eigen::VectorXd& t, Eigen::VectorXd* gradient) const {
  const int n = point_count();
  if (gradient) gradient->setZero(n);
  double energy = 0.0;
  Vec3 previous = n > 0 ? rays_[0].at(t[0]) : Vec3(0.0);
  for (int i = 0; i + 1 < n; ++i) {
    const Vec3 next = rays_[i + 1].at(t[i + 1]);
    const Vec3 segment = next - previous;
    energy += glm::dot(segment, segment);
    // d|p_{i+1} - p_i|^2 = 2 (p_{i+1} - p_i) . (d_{i+1} dt_{i+1} - d_i dt_i).
    if (gradient) {
      (*gradient)[i] -= 2.0 * glm::dot(segment, rays_[i].direction);
      (*gradient)[i + 1] += 2.0 * glm::dot(segment, rays_[i + 1].direction);
    }
    previous = next;
  }
  return energy;
}

double EmbeddingObjective::operator()(const Eigen::VectorXd& t, Eigen::VectorXd& gradient) const {
  gradient.setZero(point_count());
  Eigen::VectorXd& term_gradient = term_gradient_;
  double energy = level_term(t, &term_gradient);
  gradient += term_gradient;
  if (terms_.angle_weight > 0.0) {
    energy += terms_.angle_weight * angle_term(t, &term_gradient);
    gradient += terms_.angle_weight * term_gradient;
  }
  if (terms_.length_weight > 0.0) {
    energy += terms_.length_weight * length_term(t, &term_gradient);
    gradient += terms_.length_weight * term_gradient;
  }
  return energy;
}

}  // namespace impasto
