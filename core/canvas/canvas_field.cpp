#include "canvas/canvas_field.h"

#include <cmath>

namespace impasto {

double CanvasField::level_set_clearance(const Vec3&, double value, double level) const {
  return std::abs(value - level) / lipschitz_bound();
}

std::optional<double> sphere_trace(const CanvasField& field, const Vec3& origin,
                                   const Vec3& direction, double level, double t_min,
                                   double t_max, double tolerance, int max_steps) {
  double t = t_min;
  for (int step = 0; step < max_steps && t <= t_max; ++step) {
    const Vec3 x = origin + t * direction;
    const double value = field.value(x);
    const double distance_to_level = std::abs(value - level);
    if (!std::isfinite(distance_to_level)) return std::nullopt;
    if (distance_to_level <= tolerance) return t;
    // A ball around x that the level set cannot enter (|f(x) - level| / L at least).
    t += field.level_set_clearance(x, value, level);
  }
  return std::nullopt;
}

}  // namespace impasto
