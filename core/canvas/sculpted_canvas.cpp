#include "canvas/sculpted_canvas.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace impasto {

double wyvill_contribution(double r, double radius) {
  if (r >= radius) return 0.0;
  const double q = r / radius;
  return (2.0 * q - 3.0) * q * q + 1.0;
}

double wyvill_contribution_derivative(double r, double radius) {
  if (r >= radius) return 0.0;
  return 6.0 * r * (r - radius) / (radius * radius * radius);
}

SculptedCanvas::SculptedCanvas(std::shared_ptr<const ProxySignedDistance> proxy)
    : proxy_(std::move(proxy)) {
  if (!proxy_) throw std::invalid_argument("sculpted canvas needs a proxy");
}

void SculptedCanvas::add_sculpt_stroke(const SculptStroke& input) {
  if (input.points.empty()) throw std::invalid_argument("sculpt stroke has no points");
  for (size_t i = 0; i < input.points.size(); ++i) {
    const Vec3& p = input.points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw std::invalid_argument("sculpt stroke point " + std::to_string(i) + " is not finite");
  }
  if (!(input.radius > 0.0) || !std::isfinite(input.radius))
    throw std::invalid_argument("sculpt stroke radius must be positive and finite, got " +
                                std::to_string(input.radius));
  if (!(input.strength >= 0.0 && input.strength < 1.0))
    throw std::invalid_argument("sculpt stroke strength d must lie in [0, 1), got " +
                                std::to_string(input.strength));

  Stroke stroke;
  stroke.points = input.points;
  stroke.radius = input.radius;
  const double s = input.outward ? 1.0 : -1.0;
  const double reach = input.strength * input.radius;
  const double c_reach = wyvill_contribution(reach, input.radius);  // > 0 for d < 1
  for (const Vec3& p : stroke.points) {
    // K_{j,i} = s |f(p_i + s d R n_i)| / C(d R, R), from the field before this stroke.
    const FieldSample at_point = sample(p);
    const double g = glm::length(at_point.gradient);
    const Vec3 n = g > 0.0 ? at_point.gradient / g : proxy_->closest_point(p).pseudonormal;
    stroke.magnitude.push_back(s * std::abs(value(p + s * reach * n)) / c_reach);
  }

  stroke.lower = stroke.upper = stroke.points[0];
  double max_magnitude = 0.0, max_slope = 0.0;
  for (size_t i = 0; i < stroke.points.size(); ++i) {
    stroke.lower = glm::min(stroke.lower, stroke.points[i]);
    stroke.upper = glm::max(stroke.upper, stroke.points[i]);
    max_magnitude = std::max(max_magnitude, std::abs(stroke.magnitude[i]));
    if (i + 1 < stroke.points.size()) {
      const double length = glm::length(stroke.points[i + 1] - stroke.points[i]);
      if (length > 0.0)
        max_slope = std::max(max_slope, std::abs(stroke.magnitude[i + 1] - stroke.magnitude[i]) / length);
    }
  }
  stroke.lower -= Vec3(stroke.radius);
  stroke.upper += Vec3(stroke.radius);
  stroke.lipschitz = max_magnitude * 3.0 / (2.0 * stroke.radius) + max_slope;
  strokes_.push_back(std::move(stroke));
}

bool SculptedCanvas::contribution(const Vec3& x, double& value, Vec3& gradient) const {
  value = 0.0;
  gradient = Vec3(0.0);
  bool reached = false;
  for (const Stroke& stroke : strokes_) {
    if (glm::any(glm::lessThan(x, stroke.lower)) || glm::any(glm::greaterThan(x, stroke.upper))) continue;
    // Closest point of the polyline: r_j, the interpolated K_j and its gradient.
    double best2 = glm::dot(x - stroke.points[0], x - stroke.points[0]);
    Vec3 closest = stroke.points[0];
    double magnitude = stroke.magnitude[0];
    Vec3 magnitude_gradient(0.0);
    for (size_t i = 0; i + 1 < stroke.points.size(); ++i) {
      const Vec3 a = stroke.points[i], ab = stroke.points[i + 1] - a;
      const double ab2 = glm::dot(ab, ab);
      if (ab2 == 0.0) continue;
      const double t_free = glm::dot(x - a, ab) / ab2;
      const double t = std::clamp(t_free, 0.0, 1.0);
      const Vec3 q = a + t * ab;
      const double d2 = glm::dot(x - q, x - q);
      if (d2 < best2) {
        best2 = d2;
        closest = q;
        const double dk = stroke.magnitude[i + 1] - stroke.magnitude[i];
        magnitude = stroke.magnitude[i] + t * dk;
        // ∇K = ΔK ∇t, ∇t = ab / |ab|² inside the segment, 0 at its clamped ends.
        magnitude_gradient = (t_free > 0.0 && t_free < 1.0) ? (dk / ab2) * ab : Vec3(0.0);
      }
    }
    const double r = std::sqrt(best2);
    if (r >= stroke.radius) continue;
    reached = true;
    const double c = wyvill_contribution(r, stroke.radius);
    const double dc = wyvill_contribution_derivative(r, stroke.radius);
    value += magnitude * c;
    gradient += c * magnitude_gradient;
    if (r > 0.0) gradient += (magnitude * dc / r) * (x - closest);  // K C'(r) ∇r
  }
  return reached;
}

FieldSample SculptedCanvas::sample(const Vec3& x) const {
  FieldSample out = proxy_->sample(x);
  double value = 0.0;
  Vec3 gradient;
  if (contribution(x, value, gradient)) {
    out.value -= value;  // Eq. 3.8
    out.gradient -= gradient;
  }
  return out;
}

double SculptedCanvas::lipschitz_bound() const {
  double bound = 1.0;
  for (const Stroke& stroke : strokes_) bound += stroke.lipschitz;
  return bound;
}

double SculptedCanvas::level_set_clearance(const Vec3& x, double value, double level) const {
  const double global = std::abs(value - level) / lipschitz_bound();
  // Distance to the nearest region of influence, from below: the distance to its stroke's
  // box (which holds the region), or the polyline distance minus R once inside the box.
  double gap = std::numeric_limits<double>::infinity();
  for (const Stroke& stroke : strokes_) {
    const Vec3 outside_box = glm::max(glm::max(stroke.lower - x, x - stroke.upper), Vec3(0.0));
    double to_region = glm::length(outside_box);
    if (to_region == 0.0) {
      double r2 = glm::dot(x - stroke.points[0], x - stroke.points[0]);
      for (size_t i = 0; i + 1 < stroke.points.size(); ++i) {
        const Vec3 a = stroke.points[i], ab = stroke.points[i + 1] - a;
        const double ab2 = glm::dot(ab, ab);
        const double t = ab2 > 0.0 ? std::clamp(glm::dot(x - a, ab) / ab2, 0.0, 1.0) : 0.0;
        r2 = std::min(r2, glm::dot(x - a - t * ab, x - a - t * ab));
      }
      to_region = std::max(std::sqrt(r2) - stroke.radius, 0.0);
    }
    gap = std::min(gap, to_region);
    if (gap == 0.0) return global;
  }
  return std::max(global, std::min(std::abs(value - level), gap));
}

std::vector<Vec3> SculptedCanvas::display_vertices(double tolerance) const {
  const std::vector<Vec3>& vertices = proxy_->mesh().vertices();
  const std::vector<Vec3>& normals = proxy_->vertex_normals();
  std::vector<Vec3> out(vertices);
  // How far along its normal a vertex may have to go: |f - f_proxy| <= Σ_j max |K_j|, and
  // some room for where ∇f_proxy · n falls below 1.
  double reach = 0.0, widest = 0.0;
  for (const Stroke& stroke : strokes_) {
    for (double m : stroke.magnitude) reach = std::max(reach, std::abs(m));
    widest = std::max(widest, stroke.radius);
  }
  reach = 2.0 * reach * double(strokes_.size()) + 2.0 * widest;
  tbb::parallel_for(size_t(0), vertices.size(), [&](size_t v) {
    double sculpt = 0.0;
    Vec3 unused;
    if (glm::dot(normals[v], normals[v]) == 0.0 || !contribution(vertices[v], sculpt, unused)) return;
    const FieldSample at_vertex = sample(vertices[v]);
    if (std::abs(at_vertex.value) <= tolerance) return;
    // Towards the zero level set: outward where f < 0 (an outward stroke), inward otherwise.
    const Vec3 direction = at_vertex.value < 0.0 ? normals[v] : -normals[v];
    const std::optional<double> hit =
        sphere_trace(*this, vertices[v], direction, 0.0, 0.0, reach, 10.0 * tolerance, 1000);
    if (!hit) return;
    double t = *hit;
    // Newton steps along the line, kept only while they bring f closer to 0.
    FieldSample at = sample(vertices[v] + t * direction);
    for (int step = 0; step < 8 && std::abs(at.value) > tolerance; ++step) {
      const double slope = glm::dot(at.gradient, direction);
      if (slope == 0.0) break;
      const double next_t = t - at.value / slope;
      const FieldSample next = sample(vertices[v] + next_t * direction);
      if (!(std::abs(next.value) < std::abs(at.value))) break;
      t = next_t, at = next;
    }
    out[v] = vertices[v] + t * direction;
  });
  return out;
}

}  // namespace impasto
