#include "canvas/canvas_field.h"

#include <cmath>

namespace impasto {

double CanvasField::level_set_clearance(const Vec3&, double value, double level) const {
  return std::abs(value - level) / lipschitz_bound();
}

namespace {

// How far the Newton root may lie, in units of |f - level|, for march_to_level to try it.
constexpr double kNewtonReach = 100.0;

// One evaluation along the ray: g = f - level and its derivative along the ray.
struct RayPoint {
  double t = 0.0;
  double g = 0.0;      // f(x(t)) - level
  double slope = 0.0;  // ∇f · direction
};

}  // namespace

LevelSetMarch march_to_level(const CanvasField& field, const Vec3& origin, const Vec3& direction,
                             double level, double t_min, double t_max, double tolerance,
                             int max_steps) {
  LevelSetMarch march;
  march.closest_t = t_min;
  march.closest_distance = INFINITY;
  // Evaluates at t; false when the value is not finite.
  const auto evaluate = [&](double t, RayPoint& p) {
    const FieldSample s = field.sample(origin + t * direction);
    ++march.queries;
    p.t = t;
    p.g = s.value - level;
    p.slope = glm::dot(s.gradient, direction);
    if (!std::isfinite(p.g)) return false;
    if (std::abs(p.g) < march.closest_distance) march.closest_distance = std::abs(p.g), march.closest_t = t;
    return true;
  };
  const auto found = [&](double t) {
    march.hit = true;
    march.t = t;
    return march;
  };
  const auto opposite = [](double a, double b) { return (a < 0.0) != (b < 0.0); };

  // After a Newton try that neither crossed nor could move on, the next waits until |g| has
  // halved (the ray is passing outside the silhouette, or the tangent misleads).
  double newton_below = INFINITY;
  bool probed = false;
  RayPoint at;
  if (t_min > t_max || !evaluate(t_min, at)) return march.t = march.closest_t, march;
  while (march.queries < max_steps) {
    if (std::abs(at.g) <= tolerance) return found(at.t);
    const double clearance = field.level_set_clearance(origin + at.t * direction, at.g + level, level);
    double next_t = at.t + clearance;  // the sphere-tracing step
    // The Newton root of the tangent, when the ray approaches the level set and it is near.
    const double newton_t = at.slope != 0.0 ? at.t - at.g / at.slope : -INFINITY;
    if (opposite(at.g, at.slope) && std::abs(at.g) < newton_below && newton_t > next_t && newton_t - at.t <= kNewtonReach * std::abs(at.g) &&
        newton_t <= t_max) {
      RayPoint far;
      if (!evaluate(newton_t, far)) break;
      if (std::abs(far.g) <= tolerance) return found(far.t);
      if (opposite(at.g, far.g)) {
        // A crossing in [at.t + clearance, newton_t]: Newton from the near end, bisection
        // where Newton leaves the bracket, until |g| <= tolerance or the bracket is as short
        // as the field can vary by the tolerance in.
        RayPoint near = at;
        const double lipschitz = field.lipschitz_bound();
        while (march.queries < max_steps) {
          if (lipschitz * (far.t - near.t) <= tolerance) return found(far.t);
          double t = near.slope != 0.0 ? near.t - near.g / near.slope : -INFINITY;
          if (!(t > near.t && t < far.t)) t = 0.5 * (near.t + far.t);
          RayPoint mid;
          if (!evaluate(t, mid)) return march.t = march.closest_t, march;
          if (std::abs(mid.g) <= tolerance) return found(mid.t);
          (opposite(at.g, mid.g) ? far : near) = mid;
        }
        break;
      }
      // No crossing at the root: the ray moves there while it still approaches the level set
      // (not past its closest approach, which the hair tool's end points need, §3.3.5) and
      // either the two clearance balls overlap (no level set between) or |g| decreased (a
      // faceted proxy seen at a grazing angle: the root of one facet's plane falls short of the
      // next facet; what lies between is within kNewtonReach |g| of the level set).
      if (!opposite(at.slope, far.slope)) {
        const double far_clearance =
            field.level_set_clearance(origin + far.t * direction, far.g + level, level);
        if (std::abs(far.g) < std::abs(at.g) || at.t + clearance >= far.t - far_clearance) {
          at = far;
          continue;
        }
      }
      newton_below = 0.5 * std::abs(at.g);
    }
    if (next_t > t_max) break;
    const RayPoint previous = at;
    if (!evaluate(next_t, at)) break;
    // Passing the closest approach (the ray turned from approaching to receding within a ball
    // the level set does not enter): one probe where the slope's secant vanishes, so that a
    // miss reports its closest approach more precisely than the steps sample it.
    if (!probed && opposite(previous.g, previous.slope) && !opposite(at.g, at.slope) && at.slope != 0.0 &&
        march.queries < max_steps) {
      probed = true;
      const double t = previous.t + (at.t - previous.t) * previous.slope / (previous.slope - at.slope);
      RayPoint probe;
      if (t > previous.t && t < at.t && !evaluate(t, probe)) break;
    }
  }
  march.t = march.closest_t;
  return march;
}

std::optional<double> sphere_trace(const CanvasField& field, const Vec3& origin,
                                   const Vec3& direction, double level, double t_min,
                                   double t_max, double tolerance, int max_steps) {
  const LevelSetMarch march = march_to_level(field, origin, direction, level, t_min, t_max, tolerance, max_steps);
  if (!march.hit) return std::nullopt;
  return march.t;
}

}  // namespace impasto
