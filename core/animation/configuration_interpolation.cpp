#include "animation/configuration_interpolation.h"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace impasto {

double smooth_step(double t, double gamma) {
  if (t <= 0.0) return 0.0;
  if (t >= 1.0) return 1.0;
  // Eq. 4.3 with the quadratic pieces' denominator 2γ(1 − γ), so that value and slope meet the
  // linear piece at t = γ and t = 1 − γ (see the header).
  const double quadratic = 2.0 * gamma * (1.0 - gamma);
  if (t <= gamma) return t * t / quadratic;
  if (t > 1.0 - gamma) return 1.0 - (1.0 - t) * (1.0 - t) / quadratic;
  return 0.5 + (t - 0.5) / (1.0 - gamma);
}

namespace {

void check_parameters(const InterpolationParameters& p) {
  if (!(p.gamma > 0.0 && p.gamma <= 0.5))
    throw std::invalid_argument("interpolation: gamma must lie in (0, 0.5]");
  if (!(p.alpha >= 0.0 && p.alpha < 1.0))
    throw std::invalid_argument("interpolation: alpha must lie in [0, 1)");
  if (!(p.beta >= 0.0) || !std::isfinite(p.beta))
    throw std::invalid_argument("interpolation: beta must be finite and >= 0");
  if (!(p.epsilon > 0.0) || !std::isfinite(p.epsilon))
    throw std::invalid_argument("interpolation: epsilon must be finite and > 0");
}

}  // namespace

ConfigurationInterpolator::ConfigurationInterpolator(const Eigen::MatrixXd& keys,
                                                     const Eigen::VectorXd& dimension_scale,
                                                     const InterpolationParameters& parameters)
    : parameters_(parameters) {
  check_parameters(parameters);
  const Eigen::Index n = keys.rows(), dims = keys.cols();
  if (n < 1) throw std::invalid_argument("interpolation: no keys");
  if (dims < 1) throw std::invalid_argument("interpolation: keys have no dimensions");
  if (!keys.allFinite()) throw std::invalid_argument("interpolation: a key position is not finite");
  if (dimension_scale.size() == 0) {
    dimension_scale_ = Eigen::VectorXd::Ones(dims);
  } else {
    if (dimension_scale.size() != dims)
      throw std::invalid_argument("interpolation: dimension_scale has " +
                                  std::to_string(dimension_scale.size()) + " entries for " +
                                  std::to_string(dims) + " dimensions");
    if (!dimension_scale.allFinite() || !(dimension_scale.array() > 0.0).all())
      throw std::invalid_argument("interpolation: dimension_scale entries must be finite and > 0");
    dimension_scale_ = dimension_scale;
  }
  keys_ = keys * dimension_scale_.asDiagonal();
  gram_ = keys_ * keys_.transpose();

  inverse_distance2_.setZero(n, n);
  projection_offset_.setZero(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      if (i == j) continue;
      const double distance2 = (keys_.row(i) - keys_.row(j)).squaredNorm();
      // Relative to the keys' size, so that coordinates of any magnitude are judged alike.
      const double size2 = std::max({gram_(i, i), gram_(j, j), 1e-300});
      if (!(distance2 > 1e-24 * size2))
        throw std::invalid_argument("interpolation: keys " + std::to_string(i) + " and " +
                                    std::to_string(j) + " are at the same position");
      inverse_distance2_(i, j) = 1.0 / distance2;
      projection_offset_(i, j) = (gram_(j, j) - gram_(i, j)) / distance2;
    }

  // Gradient operators G_i (Eq. 4.6), one per key.
  const double alpha = parameters_.alpha;
  gradient_operator_.assign(size_t(n), Eigen::MatrixXd::Zero(dims, n));
  gradient_at_key_.setZero(n, n);
  if (n == 1) return;
  Eigen::VectorXd dots(n), phi(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::MatrixXd rows(n - 1, dims);   // (x_j − x_i)ᵀ a_j / ‖x_j − x_i‖
    Eigen::VectorXd value_weight(n - 1); // c_j = value_weight_j (y_j − y_i)
    Eigen::Index r = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (j == i) continue;
      // a_j = φ_i(α x_i + (1 − α) x_j): the bump of key i halfway to key j, evaluated through
      // the Gram matrix (m·x_k = α x_i·x_k + (1 − α) x_j·x_k).
      dots = alpha * gram_.col(i) + (1.0 - alpha) * gram_.col(j);
      bumps_from_dots(dots, phi);
      const double a = phi(i);
      // Eq. 4.7: b_j = S(−β min_k cos∠(x_k − x_i, x_j − x_i)); 1 when some key lies on the far
      // side of x_i from x_j, 0 when all keys lie on x_j's side (x_i is extreme that way).
      const double length_j = std::sqrt(1.0 / inverse_distance2_(i, j));
      double min_cosine = 1.0;
      for (Eigen::Index k = 0; k < n; ++k) {
        if (k == i) continue;
        const double length_k = std::sqrt(1.0 / inverse_distance2_(i, k));
        // (x_k − x_i)·(x_j − x_i) from the Gram matrix.
        const double dot = gram_(k, j) - gram_(k, i) - gram_(i, j) + gram_(i, i);
        min_cosine = std::min(min_cosine, dot / (length_k * length_j));
      }
      const double b = smooth_step(-parameters_.beta * min_cosine, parameters_.gamma);
      rows.row(r) = (keys_.row(j) - keys_.row(i)) * (a / length_j);
      value_weight(r) = a * b / length_j;
      ++r;
    }
    // g = V diag(σ/(σ² + ε)) Uᵀ c  (Tikhonov-regularised least squares by SVD).
    Eigen::BDCSVD<Eigen::MatrixXd> svd(rows, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd& sigma = svd.singularValues();
    const Eigen::VectorXd shrink =
        (sigma.array() / (sigma.array().square() + parameters_.epsilon)).matrix();
    const Eigen::MatrixXd solve =
        svd.matrixV() * shrink.asDiagonal() * svd.matrixU().transpose();  // D×(n−1)
    // c = diag(value_weight) (y_J − y_i): column j of G_i gets solve·e_r·w_r, column i minus the
    // sum of them.
    Eigen::MatrixXd& G = gradient_operator_[size_t(i)];
    r = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (j == i) continue;
      G.col(j) = solve.col(r) * value_weight(r);
      G.col(i) -= G.col(j);
      ++r;
    }
    gradient_at_key_.row(i) = keys_.row(i) * G;  // (G_iᵀ x_i)ᵀ
  }
}

void ConfigurationInterpolator::check_query(const Eigen::VectorXd& x) const {
  if (x.size() != keys_.cols())
    throw std::invalid_argument("interpolation: query has " + std::to_string(x.size()) +
                                " dimensions, the keys have " + std::to_string(keys_.cols()));
  if (!x.allFinite()) throw std::invalid_argument("interpolation: query is not finite");
}

void ConfigurationInterpolator::bumps_from_dots(const Eigen::VectorXd& dots,
                                                Eigen::VectorXd& phi) const {
  const Eigen::Index n = keys_.rows();
  const double gamma = parameters_.gamma;
  double total = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    // Eq. 4.4: t = (x̂ − x_j)·(x_i − x_j)/‖x_i − x_j‖², 1 at x_i and 0 at x_j.
    double product = 1.0;
    for (Eigen::Index j = 0; j < n && product > 0.0; ++j) {
      if (j == i) continue;
      const double t = (dots(i) - dots(j)) * inverse_distance2_(i, j) + projection_offset_(i, j);
      product *= smooth_step(t, gamma);
    }
    phi(i) = product;
    total += product;
  }
  // The nearest key has every t ≥ 1/2, hence φ' ≥ 2^{1−n} > 0: total never vanishes.
  phi /= total;
}

Eigen::VectorXd ConfigurationInterpolator::bumps(const Eigen::VectorXd& x) const {
  check_query(x);
  const Eigen::VectorXd dots = keys_ * x.cwiseProduct(dimension_scale_);
  Eigen::VectorXd phi(keys_.rows());
  bumps_from_dots(dots, phi);
  return phi;
}

Eigen::VectorXd ConfigurationInterpolator::weights(const Eigen::VectorXd& x) const {
  check_query(x);
  const Eigen::VectorXd scaled = x.cwiseProduct(dimension_scale_);
  const Eigen::VectorXd dots = keys_ * scaled;
  Eigen::VectorXd phi(keys_.rows());
  bumps_from_dots(dots, phi);
  // Eq. 4.5: ŷ = Σ_i φ_i (y_i + (G_i y)·(x̂ − x_i)), so w = φ + Σ_i φ_i (G_iᵀ x̂ − G_iᵀ x_i).
  Eigen::VectorXd w = phi;
  for (Eigen::Index i = 0; i < keys_.rows(); ++i) {
    if (phi(i) == 0.0) continue;
    w.noalias() += phi(i) * (gradient_operator_[size_t(i)].transpose() * scaled -
                             gradient_at_key_.row(i).transpose());
  }
  return w;
}

}  // namespace impasto
