#pragma once
// The embedding objective of thesis §3.3.1-3.3.2 over the ray parameters t_i of a stroke's
// points p_i = o_i + t_i d_i:
//
//   E = sum_i w_i (f(p_i) - l_i)^2                       level distance, Eq. 3.2
//     + w_angle  sum_k (1 - D_k)^2                       angle, Eqs. 3.3 / 3.6
//     + w_length sum_i |p_{i+1} - p_i|^2                 arc length, Eq. 3.4
//
// with D_k = (a_k . b_k) / (|a_k| |b_k|), a_k = p_{k+1} - p_k, b_k = p_{k+2} - p_{k+1}.
// w_i is the per-point level weight (w_level of the tool, 0 for the inner points of hair and
// feather strokes). An optional fixed point p_0 (the hair and feather tools' temporary
// prepended point, §3.3.3) joins the angle term only: it is not a variable, and the length of
// its segment is not penalised.
//
// Gradients are analytic (lines 733-783): dE/dt_i = (dE/dp_i) . d_i, with dE_level/dt_i =
// 2 w_i (f(p_i) - l_i) (grad f(p_i) . d_i) (Eq. 3.5). An angle D_k with a segment shorter
// than 1e-12 (1 + |t|) scene units has no direction and is left out of E, so E and ∇E stay
// finite for coincident points.
#include "canvas/canvas_field.h"
#include "embedding/ray_field_model.h"
#include "embedding/view_ray.h"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace impasto {

struct ObjectiveTerms {
  std::vector<double> level_weight;  // w_i, one per point (>= 0)
  std::vector<double> level;         // l_i, one per point, field units
  double angle_weight = 0.0;         // w_angle
  double length_weight = 0.0;        // w_length, per squared scene unit
  std::optional<Vec3> fixed_first;   // p_0, world space, or none
};

class EmbeddingObjective {
 public:
  // `rays` has one ray per point; terms.level_weight and terms.level have as many entries.
  // Throws std::invalid_argument on mismatched sizes or negative / non-finite weights.
  EmbeddingObjective(const CanvasField& field, std::vector<ViewRay> rays, ObjectiveTerms terms);

  // The individual terms (unweighted, except the level term's per-point w_i) and, when
  // `gradient` is given, their gradients with respect to t (resized to t.size()).
  double level_term(const Eigen::VectorXd& t, Eigen::VectorXd* gradient) const;
  double angle_term(const Eigen::VectorXd& t, Eigen::VectorXd* gradient) const;
  double length_term(const Eigen::VectorXd& t, Eigen::VectorXd* gradient) const;

  // E(t) and ∇E(t), the function object LBFGSpp minimises.
  double operator()(const Eigen::VectorXd& t, Eigen::VectorXd& gradient) const;

  int point_count() const { return int(rays_.size()); }
  const std::vector<ViewRay>& rays() const { return rays_; }
  const ObjectiveTerms& terms() const { return terms_; }
  // Field queries made so far (one per point with w_i > 0 per level-term evaluation).
  long field_queries() const { return field_queries_; }

  // With a model (one ray per point, the rays of this objective), the level term takes f and
  // ∇f · d_i from model->evaluate instead of querying the field; nullptr: the field again.
  // Every point with w_i > 0 needs a sample in the model. The model must outlive its use.
  void set_field_model(const RayFieldModel* model) { model_ = model; }

 private:
  const CanvasField& field_;
  std::vector<ViewRay> rays_;
  ObjectiveTerms terms_;
  mutable long field_queries_ = 0;
  const RayFieldModel* model_ = nullptr;
  mutable std::vector<Vec3> points_;  // scratch: p_0 (if any), p_1..p_n
  mutable std::vector<Vec3> point_gradient_;
  mutable std::vector<Vec3> segments_;          // scratch: (p_{k+1} - p_k) / |p_{k+1} - p_k|
  mutable std::vector<double> segment_lengths_, segment_inverse_lengths_;
  mutable Eigen::VectorXd term_gradient_;  // scratch of operator()
};

}  // namespace impasto
