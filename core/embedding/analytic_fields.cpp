#include "embedding/analytic_fields.h"

#include <cmath>
#include <stdexcept>

namespace impasto {

namespace {
bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The unit vector along v, or +z where v vanishes (the centre of a sphere has no direction).
Vec3 unit_or_z(const Vec3& v, double length) { return length > 0.0 ? v / length : Vec3(0, 0, 1); }
}  // namespace

SphereField::SphereField(const Vec3& center, double radius) : center_(center), radius_(radius) {
  if (!finite(center) || !(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("SphereField needs a finite centre and a positive radius");
}

FieldSample SphereField::sample(const Vec3& x) const {
  const Vec3 v = x - center_;
  const double length = std::sqrt(glm::dot(v, v));
  return {length - radius_, unit_or_z(v, length)};
}

TorusField::TorusField(const Vec3& center, double major_radius, double minor_radius)
    : center_(center), major_(major_radius), minor_(minor_radius) {
  if (!finite(center) || !(minor_radius > 0.0) || !(major_radius > minor_radius) ||
      !std::isfinite(major_radius))
    throw std::invalid_argument("TorusField needs a finite centre and major > minor > 0");
}

FieldSample TorusField::sample(const Vec3& x) const {
  const Vec3 v = x - center_;
  const double rho = std::sqrt(v.x * v.x + v.y * v.y);
  // The nearest point of the core circle, and x relative to it.
  const Vec3 core = rho > 0.0 ? Vec3(v.x / rho * major_, v.y / rho * major_, 0.0)
                              : Vec3(major_, 0.0, 0.0);
  const Vec3 w = v - core;
  const double length = std::sqrt(glm::dot(w, w));
  return {length - minor_, unit_or_z(w, length)};
}

SphereUnionField::SphereUnionField(std::vector<SphereField> spheres) : spheres_(std::move(spheres)) {
  if (spheres_.empty()) throw std::invalid_argument("SphereUnionField needs at least one sphere");
}

FieldSample SphereUnionField::sample(const Vec3& x) const {
  FieldSample best = spheres_[0].sample(x);
  for (size_t k = 1; k < spheres_.size(); ++k) {
    const FieldSample s = spheres_[k].sample(x);
    if (s.value < best.value) best = s;
  }
  return best;
}

}  // namespace impasto
