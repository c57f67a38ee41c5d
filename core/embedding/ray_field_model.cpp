#include "embedding/ray_field_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace impasto {

void RayFieldModel::add(size_t ray, const RaySample& sample) {
  if (!std::isfinite(sample.t) || !std::isfinite(sample.value) || !std::isfinite(sample.slope)) return;
  std::vector<RaySample>& s = samples_[ray];
  const auto at = std::lower_bound(s.begin(), s.end(), sample.t,
                                   [](const RaySample& a, double t) { return a.t < t; });
  if (at != s.end() && at->t == sample.t) *at = sample;
  else s.insert(at, sample);
}

double RayFieldModel::sample(const CanvasField& field, size_t index, const ViewRay& ray, double t) {
  const FieldSample s = field.sample(ray.at(t));
  add(index, {t, s.value, glm::dot(s.gradient, ray.direction)});
  return s.value;
}

namespace {

// Index of the sample nearest to t in the sorted samples s (not empty).
size_t nearest_sample(const std::vector<RaySample>& s, double t) {
  const size_t above = size_t(std::lower_bound(s.begin(), s.end(), t,
                                               [](const RaySample& a, double x) { return a.t < x; }) -
                              s.begin());
  if (above == 0) return 0;
  if (above == s.size()) return s.size() - 1;
  return t - s[above - 1].t <= s[above].t - t ? above - 1 : above;
}

}  // namespace

double RayFieldModel::distance_to_sample(size_t ray, double t) const {
  const std::vector<RaySample>& s = samples_[ray];
  if (s.empty()) return INFINITY;
  return std::abs(t - s[nearest_sample(s, t)].t);
}

double RayFieldModel::curvature(size_t ray, size_t k) const {
  const std::vector<RaySample>& s = samples_[ray];
  if (s.size() < 2) return -1.0;
  // The next nearest sample to s[k]: its left or right neighbour.
  size_t j;
  if (k == 0) j = 1;
  else if (k + 1 == s.size()) j = k - 1;
  else j = s[k].t - s[k - 1].t <= s[k + 1].t - s[k].t ? k - 1 : k + 1;
  const double dt = s[j].t - s[k].t;
  return std::max((s[j].slope - s[k].slope) / dt, 0.0);
}

void RayFieldModel::evaluate(size_t ray, double t, double* value, double* slope) const {
  const std::vector<RaySample>& s = samples_[ray];
  if (s.empty()) throw std::logic_error("RayFieldModel: ray without samples");
  const size_t above = size_t(std::lower_bound(s.begin(), s.end(), t,
                                               [](const RaySample& a, double x) { return a.t < x; }) -
                              s.begin());
  if (above > 0 && above < s.size()) {
    // Between two samples (a.t < t <= b.t): the cubic Hermite interpolant of their values and
    // slopes, in u = (t - a.t) / h.
    const RaySample& a = s[above - 1];
    const RaySample& b = s[above];
    const double h = b.t - a.t, u = (t - a.t) / h, u2 = u * u, u3 = u2 * u;
    *value = (2 * u3 - 3 * u2 + 1) * a.value + (u3 - 2 * u2 + u) * h * a.slope +
             (3 * u2 - 2 * u3) * b.value + (u3 - u2) * h * b.slope;
    *slope = 6 * (u2 - u) * (a.value - b.value) / h + (3 * u2 - 4 * u + 1) * a.slope +
             (3 * u2 - 2 * u) * b.slope;
    return;
  }
  const size_t k = nearest_sample(s, t);
  double c = curvature(ray, k);
  // One sample: the curvature of the nearest ray with two, at its sample nearest to this
  // ray's (not to t: the curvature is then one number along the ray, and the model smooth).
  for (size_t d = 1; c < 0.0 && d <= 8; ++d) {
    for (const size_t r : {ray - d, ray + d}) {  // ray - d wraps past 0 to a huge index
      if (r >= samples_.size() || samples_[r].size() < 2) continue;
      c = curvature(r, nearest_sample(samples_[r], s[k].t));
      break;
    }
  }
  c = std::max(c, 0.0);
  const double dt = t - s[k].t;
  *value = s[k].value + dt * (s[k].slope + 0.5 * c * dt);
  *slope = s[k].slope + c * dt;
}

}  // namespace impasto
