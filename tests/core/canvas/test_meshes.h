#pragma once
// Proxy meshes for the canvas tests and the embedding bench: a cube, a geodesic sphere (with
// optional smooth radial noise), a concave L-shaped prism, and stroke-like runs of points
// near a surface.
#include "canvas/proxy_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

namespace impasto::test {

struct MeshArrays {
  std::vector<Vec3> vertices;
  std::vector<ProxyTriangle> triangles;
  ProxyMesh mesh() const { return ProxyMesh(vertices, triangles); }
};

// Axis-aligned box [lo, hi], 12 triangles, outward.
inline MeshArrays box_mesh(const Vec3& lo, const Vec3& hi) {
  MeshArrays m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(Vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z));
  // Quads (counter-clockwise seen from outside) split into two triangles each.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

inline MeshArrays cube_mesh() { return box_mesh(Vec3(-1.0), Vec3(1.0)); }

// Smooth radial displacement used by noisy_sphere_radius (a few low-frequency waves).
inline double sphere_noise(const Vec3& d, double amplitude) {
  return amplitude * (std::sin(3.1 * d.x + 1.3) * std::sin(2.7 * d.y + 0.4) * std::sin(3.3 * d.z + 2.1) +
                      0.5 * std::sin(7.3 * d.x - 5.1 * d.y + 4.7 * d.z));
}

// Geodesic sphere: each icosahedron face split into frequency² triangles, vertices projected
// to radius * (1 + sphere_noise(direction, noise)). 20 * frequency² triangles, closed.
inline MeshArrays geodesic_sphere(int frequency, double radius = 1.0, double noise = 0.0) {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  const std::vector<Vec3> ico = {{-1, g, 0}, {1, g, 0},  {-1, -g, 0}, {1, -g, 0},
                                 {0, -1, g}, {0, 1, g},  {0, -1, -g}, {0, 1, -g},
                                 {g, 0, -1}, {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                            {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                            {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                            {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  MeshArrays m;
  // Shared vertices keyed by their exact (integer) barycentric position on an edge or face.
  std::map<std::array<int, 6>, int32_t> index;
  auto vertex = [&](int f, int i, int j) -> int32_t {
    // Point (i, j) of face f: a + i/n (b - a) + j/n (c - a), keyed by the weights of the three
    // corner vertices so that edges shared between faces give the same vertex.
    const int n = frequency;
    int corner[3] = {faces[f][0], faces[f][1], faces[f][2]};
    int weight[3] = {n - i - j, i, j};
    // Canonical key: (vertex, weight) pairs sorted by vertex, zero weights dropped.
    std::vector<std::pair<int, int>> parts;
    for (int k = 0; k < 3; ++k)
      if (weight[k] > 0) parts.push_back({corner[k], weight[k]});
    std::sort(parts.begin(), parts.end());
    while (parts.size() < 3) parts.push_back({-1, 0});
    const std::array<int, 6> key = {parts[0].first, parts[0].second, parts[1].first,
                                    parts[1].second, parts[2].first, parts[2].second};
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    Vec3 p(0.0);
    for (int k = 0; k < 3; ++k) p += double(weight[k]) * ico[size_t(corner[k])];
    const Vec3 d = glm::normalize(p);
    m.vertices.push_back(radius * (1.0 + sphere_noise(d, noise)) * d);
    return index[key] = int32_t(m.vertices.size() - 1);
  };
  for (int f = 0; f < 20; ++f)
    for (int i = 0; i < frequency; ++i)
      for (int j = 0; i + j < frequency; ++j) {
        m.triangles.push_back({vertex(f, i, j), vertex(f, i + 1, j), vertex(f, i, j + 1)});
        if (i + j + 1 < frequency)
          m.triangles.push_back({vertex(f, i + 1, j), vertex(f, i + 1, j + 1), vertex(f, i, j + 1)});
      }
  return m;
}

// A concave L-shaped prism: the L = [0,2]x[0,1] ∪ [0,1]x[0,2] in xy, extruded over z in
// [0, 1]; closed, outward, with one reflex edge along x = y = 1.
inline MeshArrays l_shape_mesh() {
  const Vec2 outline[6] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};  // counter-clockwise
  MeshArrays m;
  for (int z = 0; z < 2; ++z)
    for (const Vec2& p : outline) m.vertices.push_back(Vec3(p, double(z)));
  // Bottom (z = 0, seen from below: clockwise in xy) and top caps as fans of two convex parts.
  const int caps[4][3] = {{0, 3, 1}, {1, 3, 2}, {0, 5, 3}, {3, 5, 4}};
  for (const auto& c : caps) {
    m.triangles.push_back({c[0], c[1], c[2]});
    m.triangles.push_back({6 + c[0], 6 + c[2], 6 + c[1]});
  }
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    m.triangles.push_back({i, j, 6 + j});
    m.triangles.push_back({i, 6 + j, 6 + i});
  }
  return m;
}

// Stroke-like runs: `runs` polylines of `points_per_run` points, each starting at a random
// point of the sphere-like surface radius_at(direction) * direction, walking along it in small
// steps, at a level (offset along the radial direction) drawn per run from [-level, level].
template <typename RadiusAt>
std::vector<Vec3> stroke_runs_near_sphere(std::mt19937& rng, int runs, int points_per_run,
                                          double step, double level, RadiusAt radius_at) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<Vec3> points;
  for (int k = 0; k < runs; ++k) {
    Vec3 d = glm::normalize(Vec3(normal(rng), normal(rng), normal(rng)));
    Vec3 heading = glm::normalize(glm::cross(d, Vec3(normal(rng), normal(rng), normal(rng))));
    const double offset = level * uniform(rng);
    for (int i = 0; i < points_per_run; ++i) {
      points.push_back((radius_at(d) + offset) * d);
      // Walk along the sphere, turning slowly.
      heading = glm::normalize(heading + 0.2 * Vec3(normal(rng), normal(rng), normal(rng)));
      d = glm::normalize(d + step * heading);
      heading = glm::normalize(heading - glm::dot(heading, d) * d);
    }
  }
  return points;
}

}  // namespace impasto::test
