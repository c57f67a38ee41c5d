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

// Sphere tracing (Hart 1996) along the ray origin + t * direction for the first t in
// [t_min, t_max] where f reaches `level`: steps of field.level_set_clearance (by default
// |f - level| / L) from t_min until
// |f - level| <= tolerance (scene units). `direction` must have unit length. Returns nothing
// when the ray leaves [t_min, t_max] or max_steps run out without reaching the level set
// (the point is then off the level set's silhouette).
std::optional<double> sphere_trace(const CanvasField& field, const Vec3& origin,
                                   const Vec3& direction, double level, double t_min,
                                   double t_max, double tolerance, int max_steps = 256);

}  // namespace impasto
