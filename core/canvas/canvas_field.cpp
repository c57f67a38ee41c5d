#include "canvas/canvas_field.h"

#include <cmath>

namespace impasto {

std::optional<double> sphere_trace(const CanvasField& field, const Vec3& origin,
                                   const Vec3& direction, double level, double t_min,
                                   double t_max, double tolerance, int max_steps) {
  const double lipschitz = field.lipschitz_bound();
  double t = t_min;
  for (int step = 0; step < max_steps && t <= t_max; ++step) {
    // |f(x) - level| / L is the radius of a ball around x that the level set cannot enter.
    const double distance_to_level = std::abs(field.value(origin + t * direction) - level);
    if (!std::isfinite(distance_to_level)) return std::nullopt;
    if (distance_to_level <= tolerance) return t;
    t += distance_to_level / lipschitz;
  }
  return std::nullopt;
}

}  // namespace impasto
