#pragma once
// Proxy meshes and poses for the animation tests and benchmark.
#include "base/vec.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace impasto::test {

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int32_t, 3>> triangles;
};

// A closed cylinder of `radius` along z from 0 to `length`: `around` vertices per ring,
// `rings` rings, and one centre vertex per cap. Outward-facing triangles.
inline TriangleMesh cylinder(double radius, double length, int around, int rings) {
  TriangleMesh mesh;
  const double pi = std::acos(-1.0);
  for (int r = 0; r < rings; ++r)
    for (int a = 0; a < around; ++a) {
      const double angle = 2.0 * pi * a / around;
      mesh.vertices.emplace_back(radius * std::cos(angle), radius * std::sin(angle),
                                 length * r / (rings - 1));
    }
  auto at = [&](int r, int a) { return int32_t(r * around + (a % around)); };
  for (int r = 0; r + 1 < rings; ++r)
    for (int a = 0; a < around; ++a) {
      mesh.triangles.push_back({at(r, a), at(r, a + 1), at(r + 1, a + 1)});
      mesh.triangles.push_back({at(r, a), at(r + 1, a + 1), at(r + 1, a)});
    }
  const int32_t bottom = int32_t(mesh.vertices.size());
  mesh.vertices.emplace_back(0.0, 0.0, 0.0);
  const int32_t top = int32_t(mesh.vertices.size());
  mesh.vertices.emplace_back(0.0, 0.0, length);
  for (int a = 0; a < around; ++a) {
    mesh.triangles.push_back({bottom, at(0, a + 1), at(0, a)});
    mesh.triangles.push_back({top, at(rings - 1, a), at(rings - 1, a + 1)});
  }
  return mesh;
}

// The cylinder bent at z = hinge: everything above turns by `angle` about the x axis through
// (0, 0, hinge), everything below stays.
inline Vec3 bend_at(const Vec3& p, double hinge, double angle) {
  if (p.z <= hinge) return p;
  const double c = std::cos(angle), s = std::sin(angle);
  const double y = p.y, z = p.z - hinge;
  return {p.x, c * y - s * z, hinge + s * y + c * z};
}

inline std::vector<Vec3> bent(const std::vector<Vec3>& vertices, double hinge, double angle) {
  std::vector<Vec3> out;
  for (const Vec3& v : vertices) out.push_back(bend_at(v, hinge, angle));
  return out;
}

}  // namespace impasto::test
