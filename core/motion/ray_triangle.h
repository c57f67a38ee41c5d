#pragma once
// Ray / triangle intersection in double precision (Möller–Trumbore), for the tests that must
// agree with each other to the last bit: the triangle hits of a TAO and the trace's checks of
// where a ray meets a moving triangle.
#include "base/vec.h"

namespace impasto {

// The ray origin + distance * direction meets the plane of triangle (p0, p1, p2) at the point
// of weights (1 - u - v, u, v) on the corners (outside the triangle when one is negative).
// False, leaving u, v and distance, when the ray is parallel to the plane.
inline bool ray_triangle_hit(const Vec3& origin, const Vec3& direction, const Vec3& p0,
                             const Vec3& p1, const Vec3& p2, double& u, double& v,
                             double& distance) {
  const Vec3 e1 = p1 - p0, e2 = p2 - p0;
  const Vec3 pv = glm::cross(direction, e2);
  const double det = glm::dot(e1, pv);
  if (det == 0.0) return false;
  const Vec3 tv = origin - p0;
  const Vec3 qv = glm::cross(tv, e1);
  u = glm::dot(tv, pv) / det;
  v = glm::dot(direction, qv) / det;
  distance = glm::dot(e2, qv) / det;
  return true;
}

}  // namespace impasto
