#pragma once
// The field along the view rays of a stroke as a model built from samples, for the level set
// tool's solve (thesis §3.3.2). The level term of Eq. 3.2 is separable: its i-th summand
// depends on t_i alone, through the 1D function f_i(t) = f(o_i + t d_i), whose derivative is
// ∇f · d_i (Eq. 3.5). So E can be minimised over local models of the f_i, the field queried
// only where the minimiser moved the points to, and the models refitted there: at a point where
// every model was just sampled, model and field agree in value and slope, so a minimiser of the
// model objective that stays there is a stationary point of E itself.
#include "canvas/canvas_field.h"
#include "embedding/view_ray.h"

#include <vector>

namespace impasto {

// One evaluation of the field along a ray.
struct RaySample {
  double t = 0.0;      // ray parameter
  double value = 0.0;  // f(o + t d)
  double slope = 0.0;  // ∇f · d, the derivative of f along the ray (Eq. 3.5)
};

class RayFieldModel {
 public:
  explicit RayFieldModel(size_t ray_count) : samples_(ray_count) {}

  // Adds a sample of ray i (kept sorted by t; non-finite values are ignored).
  void add(size_t ray, const RaySample& sample);
  // Queries the field at o + t d of `ray`, adds the sample and returns its value f.
  double sample(const CanvasField& field, size_t index, const ViewRay& ray, double t);

  size_t sample_count(size_t ray) const { return samples_[ray].size(); }
  // |t - the nearest sample's t| on ray i (infinite without samples).
  double distance_to_sample(size_t ray, double t) const;

  // The model of f_i at t and its derivative. Between two samples: the cubic Hermite
  // interpolant of their values and slopes. Before the first or after the last: the quadratic
  // through that end sample with its value and slope, of curvature the slopes' secant between
  // it and its neighbour (clamped to >= 0: across the silhouette f_i is convex along the ray,
  // and a concave model would send a point off along its ray), or, when ray i has one sample,
  // the curvature of the nearest ray within 8 that has two, at its sample nearest to ray i's
  // (else 0). Exact (value and slope) at every sample,
  // and continuous in value and slope along t: the strong Wolfe line searches of the solve
  // need a continuous derivative (with the nearest sample's quadratic alone, whose slope jumps
  // halfway between samples, a third of the leaving strokes' line searches on a mesh proxy ran
  // out of their 40 evaluations there). Requires a sample.
  void evaluate(size_t ray, double t, double* value, double* slope) const;

 private:
  double curvature(size_t ray, size_t nearest) const;  // < 0: not known from this ray
  std::vector<std::vector<RaySample>> samples_;
};

}  // namespace impasto
