#include "motion/bilinear_patch.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace impasto {

namespace {
double cross2(const Vec2& a, const Vec2& b) { return a.x * b.y - a.y * b.x; }
}  // namespace

PatchRay::PatchRay(const Vec3& o, const Vec3& d)
    : origin(o), direction(d), length2(glm::dot(d, d)), u1(0.0), u2(0.0) {
  if (!(length2 > 0.0)) return;
  const Vec3 w = d / std::sqrt(length2);
  const Vec3 helper = std::abs(w.x) < 0.6 ? Vec3(1, 0, 0)
                      : std::abs(w.y) < 0.6 ? Vec3(0, 1, 0)
                                            : Vec3(0, 0, 1);
  u1 = glm::normalize(glm::cross(w, helper));
  u2 = glm::cross(w, u1);
}

int intersect_bilinear_patch(const BilinearPatch& patch, const Vec3& origin,
                             const Vec3& direction, double t_min, double t_max,
                             PatchHit hits[2]) {
  return intersect_bilinear_patch(patch, PatchRay(origin, direction), t_min, t_max, hits);
}

int intersect_bilinear_patch(const BilinearPatch& patch, const PatchRay& ray, double t_min,
                             double t_max, PatchHit hits[2]) {
  // Project onto the plane orthogonal to the ray through its origin: the ray becomes the
  // point 0, and the patch a 2-D bilinear map q(r, s) = A + r B + s C + r s D that must vanish.
  if (!(ray.length2 > 0.0)) return 0;
  const Vec3& origin = ray.origin;
  const Vec3& direction = ray.direction;
  const double length2 = ray.length2;
  const auto project = [&](const Vec3& p) {
    const Vec3 d = p - origin;
    return Vec2(glm::dot(d, ray.u1), glm::dot(d, ray.u2));
  };
  const Vec2 q00 = project(patch.p00), q01 = project(patch.p01), q10 = project(patch.p10),
             q11 = project(patch.p11);
  // The patch lies in the convex hull of its corners: no hit if 0 is outside their box, or
  // outside their box in the frame turned by 45 degrees (x + y, x - y), which is tighter for
  // the thin diagonal patches of edges moving across their own direction.
  const auto all_on_one_side = [](double a, double b, double c, double d) {
    return (a > 0 && b > 0 && c > 0 && d > 0) || (a < 0 && b < 0 && c < 0 && d < 0);
  };
  if (all_on_one_side(q00.x, q01.x, q10.x, q11.x) || all_on_one_side(q00.y, q01.y, q10.y, q11.y) ||
      all_on_one_side(q00.x + q00.y, q01.x + q01.y, q10.x + q10.y, q11.x + q11.y) ||
      all_on_one_side(q00.x - q00.y, q01.x - q01.y, q10.x - q10.y, q11.x - q11.y))
    return 0;
  const Vec2 A = q00, B = q10 - q00, C = q01 - q00, D = q11 - q10 - q01 + q00;
  // For fixed s the map is affine in r: (A + s C) + r (B + s D) = 0 has a solution iff the two
  // vectors are parallel: (A + s C) x (B + s D) = 0, a quadratic a s^2 + b s + c = 0.
  const double a = cross2(C, D), b = cross2(A, D) + cross2(C, B), c = cross2(A, B);
  // 1e-15 times the squared size of the projected patch (no square roots needed).
  const double tiny =
      1e-15 * std::max({glm::dot(A, A), glm::dot(B, B), glm::dot(C, C), glm::dot(D, D)});
  double roots[2];
  int root_count = 0;
  if (std::abs(a) <= tiny) {
    if (std::abs(b) <= tiny) return 0;  // degenerate (no area seen from the ray)
    roots[root_count++] = -c / b;
  } else {
    const double discriminant = b * b - 4 * a * c;
    if (discriminant < 0) return 0;
    // The numerically stable pair of roots.
    const double q = -0.5 * (b + std::copysign(std::sqrt(discriminant), b));
    roots[root_count++] = q / a;
    if (q != 0.0) roots[root_count++] = c / q;
  }
  int count = 0;
  for (int k = 0; k < root_count; ++k) {
    const double s = roots[k];
    const double eps = 1e-12;
    if (!(s >= -eps && s <= 1 + eps)) continue;
    const Vec2 base = A + s * C, slope = B + s * D;
    // r from the better-conditioned component of base + r slope = 0.
    double r;
    if (std::abs(slope.x) >= std::abs(slope.y)) {
      if (slope.x == 0.0) continue;
      r = -base.x / slope.x;
    } else {
      r = -base.y / slope.y;
    }
    if (!(r >= -eps && r <= 1 + eps)) continue;
    const double rc = std::clamp(r, 0.0, 1.0), sc = std::clamp(s, 0.0, 1.0);
    const double distance = glm::dot(patch.at(rc, sc) - origin, direction) / length2;
    if (!(distance > t_min && distance < t_max)) continue;
    hits[count++] = {distance, rc, sc};
  }
  if (count == 2 && hits[1].distance < hits[0].distance) std::swap(hits[0], hits[1]);
  return count;
}

}  // namespace impasto
