#pragma once
// The implicit canvas of thesis §3.2.1 as the embedding tools see it: a scalar field
// f : R^3 -> R with its gradient, positive outside the proxy, negative inside (Eq. 3.1).
// The proxy's signed distance and the sculpted canvas (§3.4) both implement it; the embedding
// (core/embedding/) depends on this interface only.
#include "base/vec.h"

#include <optional>

namespace impasto {

// f(x) and ∇f(x) at one point.
struct FieldSample {
  double value = 0.0;  // f(x), scene units (a signed distance before sculpting)
  Vec3 gradient{0.0};  // ∇f(x) by the rule of §3.3.4; unit length for a signed distance
};

class CanvasField {
 public:
  virtual ~CanvasField() = default;

  // f and ∇f at the world-space point x (scene units). Thread-safe.
  virtual FieldSample sample(const Vec3& x) const = 0;

  // A Lipschitz bound L: |f(a) - f(b)| <= L * |a - b| for all a, b. 1 for a signed distance;
  // 1 + sum_j |K_j| * 3 / (2 R_j) for a sculpted canvas (§3.4). Sphere tracing steps by
  // |f - l| / L, which therefore never crosses the level set.
  virtual double lipschitz_bound() const = 0;

  double value(const Vec3& x) const { return sample(x).value; }

  // A radius around x that the level set f = level cannot enter, given value = f(x): by
  // default |value - level| / lipschitz_bound(). Fields that know more about where they are
  // steep (the sculpted canvas, §3.4.1) return a larger radius where they can. Thread-safe.
  virtual double level_set_clearance(const Vec3& x, double value, double level) const;
};

// Where a march along a ray met a level set, or how close it came.
struct LevelSetMarch {
  bool hit = false;               // |f - level| <= tolerance at t, within [t_min, t_max]
  double t = 0.0;                 // the first t found on the level set (hit), else closest_t
  double closest_t = 0.0;         // t of the smallest |f - level| seen
  double closest_distance = 0.0;  // that |f - level|, field units
  int queries = 0;                // field evaluations made
};

// The first t in [t_min, t_max] where f reaches `level` along origin + t * direction
// (`direction` of unit length): sphere tracing (Hart 1996), each step the radius
// field.level_set_clearance around the point (|f - level| / L at least), which never crosses
// the level set, until |f - level| <= tolerance (field units).
// Sphere tracing alone converges geometrically, by a factor 1 - cos(θ)/L per step for a ray
// meeting the level set at angle θ from its normal: at grazing angles, or in sculpted regions
// (L > 1), it needs hundreds of steps to reach 1e-6. So, where the ray approaches the level
// set (f - level and ∇f · direction of opposite signs) and the Newton root of the field's
// tangent along the ray lies within 100 |f - level| of t (a cosine of 0.01), that root is
// tried. If f has crossed the level there, the root is refined in the bracket (Newton steps
// from its near end, bisection where they leave it). If not, and the ray still approaches
// there, it moves there when the two clearance balls overlap (no level set between) or when
// |f - level| decreased (a faceted proxy at a grazing angle: one facet's root falls short of
// the next facet). So a level-set feature thinner than 100 |f - level| along the ray can be
// passed over near where the ray meets the level set, where plain sphere tracing would have
// crawled to it. max_steps bounds the field evaluations.
LevelSetMarch march_to_level(const CanvasField& field, const Vec3& origin, const Vec3& direction,
                             double level, double t_min, double t_max, double tolerance,
                             int max_steps);

// march_to_level's t when it hits; nothing when the ray leaves [t_min, t_max] or max_steps
// run out without reaching the level set (the point is then off the level set's silhouette).
std::optional<double> sphere_trace(const CanvasField& field, const Vec3& origin,
                                   const Vec3& direction, double level, double t_min,
                                   double t_max, double tolerance, int max_steps = 256);

}  // namespace impasto
