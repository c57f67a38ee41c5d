#pragma once
// Brute-force references for the canvas tests, written independently of the code under test:
// the closest point over all triangles (plane projection, else the nearest side), and the
// exact generalized winding number (Σ of every triangle's solid angle, Van Oosterom &
// Strackee) as the inside test.
#include "canvas/proxy_mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace impasto::test {

inline Vec3 closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double dd = glm::dot(d, d);
  const double t = dd > 0.0 ? std::clamp(glm::dot(p - a, d) / dd, 0.0, 1.0) : 0.0;
  return a + t * d;
}

inline Vec3 closest_on_triangle_reference(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = glm::cross(b - a, c - a);
  const double nn = glm::dot(n, n);
  if (nn > 0.0) {
    const Vec3 q = p - glm::dot(p - a, n) / nn * n;
    // Inside when q is on the inner side of all three edges.
    const bool inside = glm::dot(glm::cross(b - a, q - a), n) >= 0.0 &&
                        glm::dot(glm::cross(c - b, q - b), n) >= 0.0 &&
                        glm::dot(glm::cross(a - c, q - c), n) >= 0.0;
    if (inside) return q;
  }
  Vec3 best = closest_on_segment(p, a, b);
  for (const Vec3& q : {closest_on_segment(p, b, c), closest_on_segment(p, c, a)})
    if (glm::length(q - p) < glm::length(best - p)) best = q;
  return best;
}

inline double brute_force_distance(const ProxyMesh& mesh, const Vec3& p, Vec3* closest = nullptr) {
  double best = std::numeric_limits<double>::infinity();
  for (const ProxyTriangle& t : mesh.triangles()) {
    const Vec3 q = closest_on_triangle_reference(p, mesh.vertices()[size_t(t[0])],
                                                 mesh.vertices()[size_t(t[1])],
                                                 mesh.vertices()[size_t(t[2])]);
    const double d = glm::length(q - p);
    if (d < best) {
      best = d;
      if (closest) *closest = q;
    }
  }
  return best;
}

inline double brute_force_winding_number(const ProxyMesh& mesh, const Vec3& p) {
  double omega = 0.0;
  for (const ProxyTriangle& t : mesh.triangles()) {
    const Vec3 a = mesh.vertices()[size_t(t[0])] - p, b = mesh.vertices()[size_t(t[1])] - p,
               c = mesh.vertices()[size_t(t[2])] - p;
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    omega += 2.0 * std::atan2(glm::dot(a, glm::cross(b, c)),
                              la * lb * lc + glm::dot(a, b) * lc + glm::dot(b, c) * la + glm::dot(c, a) * lb);
  }
  return omega / (4.0 * 3.14159265358979323846);
}

}  // namespace impasto::test
