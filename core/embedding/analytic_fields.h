#pragma once
// Canvas fields with closed-form signed distances, for tests, benchmarks and the Python tests:
// they stand in for the proxy's signed distance (core/canvas/) where an exact answer is needed.
// All are signed distances (1-Lipschitz), positive outside (Eq. 3.1).
#include "canvas/canvas_field.h"

#include <vector>

namespace impasto {

// f(x) = |x - center| - radius. Throws std::invalid_argument unless radius > 0 and all
// values are finite.
class SphereField final : public CanvasField {
 public:
  SphereField(const Vec3& center, double radius);
  FieldSample sample(const Vec3& x) const override;
  double lipschitz_bound() const override { return 1.0; }
  const Vec3& center() const { return center_; }
  double radius() const { return radius_; }

 private:
  Vec3 center_;
  double radius_;
};

// A torus around the axis through `center` along +z: f(x) = |(rho - major, z)| - minor with
// rho the distance from the axis. Requires major > minor > 0.
class TorusField final : public CanvasField {
 public:
  TorusField(const Vec3& center, double major_radius, double minor_radius);
  FieldSample sample(const Vec3& x) const override;
  double lipschitz_bound() const override { return 1.0; }

 private:
  Vec3 center_;
  double major_, minor_;
};

// The union of spheres: f = min_k (|x - c_k| - R_k), the gradient of the nearest sphere (a
// signed distance outside; inside it is a lower bound, as the field of a union of proxies).
class SphereUnionField final : public CanvasField {
 public:
  explicit SphereUnionField(std::vector<SphereField> spheres);
  FieldSample sample(const Vec3& x) const override;
  double lipschitz_bound() const override { return 1.0; }

 private:
  std::vector<SphereField> spheres_;
};

}  // namespace impasto
