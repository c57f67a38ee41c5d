#pragma once
// Meshes and motions shared by the motion tests and the motion benchmark.
#include "base/vec.h"
#include "motion/adaptive_sampling.h"
#include "motion/time_aggregate_object.h"

#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

namespace impasto::test {

struct MeshData {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
  std::vector<Vec2> uvs;
};

// A closed UV sphere of `rings` latitude bands and `segments` longitudes:
// 2 * segments * (rings - 1) triangles.
inline MeshData uv_sphere(int rings, int segments, double radius) {
  MeshData m;
  const double pi = 3.14159265358979323846;
  m.vertices.push_back({0, 0, radius});
  m.uvs.push_back({0.5, 1.0});
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double theta = pi * r / rings, phi = 2 * pi * s / segments;
      m.vertices.push_back(radius * Vec3(std::sin(theta) * std::cos(phi),
                                         std::sin(theta) * std::sin(phi), std::cos(theta)));
      m.uvs.push_back({double(s) / segments, 1.0 - double(r) / rings});
    }
  m.vertices.push_back({0, 0, -radius});
  m.uvs.push_back({0.5, 0.0});
  const int south = int(m.vertices.size()) - 1;
  const auto ring = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) m.triangles.push_back({0, ring(1, s), ring(1, s + 1)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      m.triangles.push_back({ring(r, s), ring(r + 1, s), ring(r + 1, s + 1)});
      m.triangles.push_back({ring(r, s), ring(r + 1, s + 1), ring(r, s + 1)});
    }
  for (int s = 0; s < segments; ++s) m.triangles.push_back({south, ring(rings - 1, s + 1), ring(rings - 1, s)});
  return m;
}

// An axis-aligned box [lo, hi] cut into nx * ny * nz cells per face direction (a closed mesh).
inline MeshData box(const Vec3& lo, const Vec3& hi, int n) {
  MeshData m;
  // Six faces, each an (n+1)^2 grid of its own vertices (seams are duplicated vertices, so the
  // mesh is closed in space but not connected; enough for rendering).
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int base = int(m.vertices.size());
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          Vec3 p;
          p[axis] = side ? hi[axis] : lo[axis];
          p[u] = lo[u] + (hi[u] - lo[u]) * i / n;
          p[v] = lo[v] + (hi[v] - lo[v]) * j / n;
          m.vertices.push_back(p);
          m.uvs.push_back({double(i) / n, double(j) / n});
        }
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const int a = base + j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
          if (side) {
            m.triangles.push_back({a, b, d});
            m.triangles.push_back({a, d, c});
          } else {
            m.triangles.push_back({a, d, b});
            m.triangles.push_back({a, c, d});
          }
        }
    }
  return m;
}

// A closed cylinder along z from 0 to `length`, normals outwards: 2 * segments * (stacks + 1)
// triangles.
inline MeshData cylinder(int segments, int stacks, double radius, double length) {
  MeshData m;
  for (int k = 0; k <= stacks; ++k)
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * 3.14159265358979323846 * s / segments;
      m.vertices.push_back({radius * std::cos(a), radius * std::sin(a), length * k / stacks});
      m.uvs.push_back({double(s) / segments, double(k) / stacks});
    }
  const int bottom = int(m.vertices.size()), top = bottom + 1;
  m.vertices.push_back({0, 0, 0});
  m.vertices.push_back({0, 0, length});
  m.uvs.push_back({0.5, 0.0});
  m.uvs.push_back({0.5, 1.0});
  const auto at = [&](int k, int s) { return k * segments + (s % segments); };
  for (int k = 0; k < stacks; ++k)
    for (int s = 0; s < segments; ++s) {
      m.triangles.push_back({at(k, s), at(k, s + 1), at(k + 1, s + 1)});
      m.triangles.push_back({at(k, s), at(k + 1, s + 1), at(k + 1, s)});
    }
  for (int s = 0; s < segments; ++s) {
    m.triangles.push_back({bottom, at(0, s + 1), at(0, s)});
    m.triangles.push_back({top, at(stacks, s), at(stacks, s + 1)});
  }
  return m;
}

// Rotation about the z axis by `angle` (radians) followed by a translation.
inline Vec3 rotate_z(const Vec3& p, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * p.x - s * p.y, s * p.x + c * p.y, p.z};
}
inline Vec3 rotate_y(const Vec3& p, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * p.x + s * p.z, p.y, -s * p.x + c * p.z};
}

// Samples `motion(rest vertex, time)` of every vertex at `times` into a TAO.
inline std::shared_ptr<TimeAggregateObject> sample_motion(
    const MeshData& mesh, const std::vector<double>& times,
    const std::function<Vec3(const Vec3&, double)>& motion) {
  std::vector<std::vector<Vec3>> samples;
  for (double t : times) {
    std::vector<Vec3> s;
    s.reserve(mesh.vertices.size());
    for (const Vec3& v : mesh.vertices) s.push_back(motion(v, t));
    samples.push_back(std::move(s));
  }
  return std::make_shared<TimeAggregateObject>(times, samples, mesh.triangles, mesh.uvs,
                                               mesh.vertices);
}

// The spinning rod of scripts/bench motion: a capped cylinder of 80 triangles lying along x,
// its lower end near the origin, turning about z by 2.5 pi t^2, 100 samples over [0, 1].
// `inside_out` mirrors it in z (as the bench does), which turns the mesh inside out.
inline std::shared_ptr<TimeAggregateObject> spinning_rod(bool inside_out) {
  return sample_motion(cylinder(8, 4, 0.15, 3.0), uniform_sample_times(0.0, 1.0, 100),
                       [inside_out](const Vec3& p, double t) {
                         const Vec3 along_x(p.z - 0.3, p.y, inside_out ? p.x : -p.x);
                         return rotate_z(along_x, 2.5 * 3.14159265358979323846 * t * t);
                       });
}

}  // namespace impasto::test
