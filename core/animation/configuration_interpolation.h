#pragma once
// Configuration-space keyframe interpolation of thesis §4.4.3 (Eqs. 4.3-4.7).
//
// Keys sit at points x_i of a D-dimensional configuration space (bone angles, shape-key
// values, light position, ...). The interpolant is linear in the key values y_i, so for one
// query point x̂ it reduces to one weight per key, ŷ = Σ_k w_k(x̂) y_k, and a layer's opacity
// and all its stroke positions reuse the same weights.
//
//   S_γ(t)         quadratic-linear-quadratic step                          (Eq. 4.3)
//   φ'_i(x̂)       = Π_{j≠i} S_γ((x̂ − x_j)·(x_i − x_j) / ‖x_i − x_j‖²)     (Eq. 4.4)
//   φ_i            = φ'_i / Σ_j φ'_j
//   ŷ             = Σ_i φ_i(x̂) (y_i + g_i·(x̂ − x_i))                      (Eq. 4.5)
//   g_i            = argmin Σ_{j≠i} a_j²/‖x_j − x_i‖² (g·(x_j − x_i) − b_j (y_j − y_i))²
//                           + ε‖g‖²                                          (Eq. 4.6)
//   a_j            = φ_i(α x_i + (1 − α) x_j)
//   b_j            = S_γ(−β min_{k≠i} cos∠(x_k − x_i, x_j − x_i))            (Eq. 4.7)
//
// g_i is linear in the values: g_i = G_i y with a D×n matrix G_i that depends on the key
// positions alone. The constructor computes every G_i once (O(n⁴ + n²·D) with the bumps
// evaluated through the keys' Gram matrix, plus n SVDs of (n−1)×D matrices); weights() then
// costs O(n² + n²·D).
//
// Reading of the text, where it is ambiguous:
// - Eq. 4.3 as printed has the denominator 2γ − γ² in the quadratic pieces; with it the step is
//   neither continuous nor C¹ at t = γ (γ²/(2γ − γ²) = 0.111 vs 0.5 + (γ − 0.5)/(1 − γ) = 0.125
//   for γ = 0.2). The linear middle piece 0.5 + (t − 0.5)/(1 − γ) fixes the slope 1/(1 − γ); the
//   quadratic pieces that meet it with equal value and slope are t²/(2γ(1 − γ)), i.e. the
//   denominator 2γ − 2γ². That is what smooth_step implements; its largest slope is
//   1/(1 − γ) = 1.25, below the Hermite step's 1.5, which is the property the text cites.
// - The text fixes no per-dimension scale: the bumps use the Euclidean metric of the
//   configuration space, so mixing units (radians, metres) changes the result. The optional
//   dimension_scale multiplies each coordinate before anything else (1 by default = the
//   thesis). α, β, γ, ε are dimensionless: scaling all coordinates by one factor leaves the
//   weights unchanged (the data term and ε‖g‖² of Eq. 4.6 both scale by 1/s²).
// - "Minimize E using SVD": E is the Tikhonov-regularised least squares ‖A g − c‖² + ε‖g‖²
//   with rows A_j = a_j (x_j − x_i)ᵀ/‖x_j − x_i‖, c_j = a_j b_j (y_j − y_i)/‖x_j − x_i‖;
//   with A = U Σ Vᵀ, g = V diag(σ/(σ² + ε)) Uᵀ c. The minimiser lies in the span of the
//   x_j − x_i, so g has no component orthogonal to the keys (requirement 3).
#include <Eigen/Core>

#include <vector>

namespace impasto {

// The constants of §4.4.3; the thesis uses these values for all of its results.
struct InterpolationParameters {
  double alpha = 0.5;    // where a_j samples the bump: α x_i + (1 − α) x_j
  double beta = 5.0;     // sharpness of the extreme-key test b_j (Eq. 4.7)
  double gamma = 0.2;    // width of the quadratic ends of S_γ (Eq. 4.3)
  double epsilon = 0.2;  // Tikhonov weight ε of Eq. 4.6
};

// S_γ(t) of Eq. 4.3 (with the C¹ denominator 2γ(1 − γ), see above): 0 for t ≤ 0, 1 for t ≥ 1,
// quadratic on (0, γ] and (1 − γ, 1), linear with slope 1/(1 − γ) between. γ in (0, 0.5].
double smooth_step(double t, double gamma);

class ConfigurationInterpolator {
 public:
  // keys: n×D, one key position x_i per row (n ≥ 1, D ≥ 1). dimension_scale: empty or D
  // positive factors applied to every coordinate of keys and queries. Throws
  // std::invalid_argument on no keys, a non-finite coordinate, two keys at the same position
  // (after scaling), a dimension_scale of the wrong size or with a non-positive entry, or
  // parameters outside their ranges (γ in (0, 0.5], α in [0, 1), β ≥ 0, ε > 0).
  explicit ConfigurationInterpolator(const Eigen::MatrixXd& keys,
                                     const Eigen::VectorXd& dimension_scale = Eigen::VectorXd(),
                                     const InterpolationParameters& parameters = {});

  int key_count() const { return int(keys_.rows()); }
  int dimension() const { return int(keys_.cols()); }

  // The normalised bumps φ_i(x̂) of Eq. 4.4 at the configuration point x (D values, unscaled):
  // n values in [0, 1] summing to 1, φ_i(x_j) = δ_ij. Throws std::invalid_argument when x has
  // the wrong size or a non-finite entry.
  Eigen::VectorXd bumps(const Eigen::VectorXd& x) const;

  // The weights w_k(x̂) such that Σ_k w_k y_k is Eq. 4.5's ŷ for any key values y (scalars,
  // positions, ...): n values summing to 1, w(x_j) = e_j. Same errors as bumps().
  Eigen::VectorXd weights(const Eigen::VectorXd& x) const;

  // G_i, the D×n matrix with g_i = G_i y (Eq. 4.6's minimiser for the values y), in scaled
  // coordinates. For tests and inspection.
  const Eigen::MatrixXd& gradient_operator(int key) const { return gradient_operator_[key]; }

 private:
  void check_query(const Eigen::VectorXd& x) const;
  // φ from d_k = x̂·x_k (scaled coordinates), written to `phi` (n values).
  void bumps_from_dots(const Eigen::VectorXd& dots, Eigen::VectorXd& phi) const;

  InterpolationParameters parameters_;
  Eigen::VectorXd dimension_scale_;      // D
  Eigen::MatrixXd keys_;                 // n×D, scaled
  Eigen::MatrixXd gram_;                 // n×n, x_i·x_j
  Eigen::MatrixXd inverse_distance2_;    // n×n, 1/‖x_i − x_j‖² (0 on the diagonal)
  Eigen::MatrixXd projection_offset_;    // n×n, (‖x_j‖² − x_i·x_j)/‖x_i − x_j‖²
  std::vector<Eigen::MatrixXd> gradient_operator_;  // n of D×n
  Eigen::MatrixXd gradient_at_key_;      // n×n, row i = (G_iᵀ x_i)ᵀ
};

}  // namespace impasto
