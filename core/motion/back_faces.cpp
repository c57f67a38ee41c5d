#include "motion/back_faces.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace impasto {

namespace {
int find_shell(std::vector<int>& parent, int i) {
  while (parent[size_t(i)] != i) i = parent[size_t(i)] = parent[size_t(parent[size_t(i)])];
  return i;
}

// Whether triangle t runs along edge (a, b) from a to b.
bool runs_from(const std::array<int, 3>& t, int a, int b) {
  for (int c = 0; c < 3; ++c)
    if (t[size_t(c)] == a && t[size_t(c + 1) % 3] == b) return true;
  return false;
}
}  // namespace

int solid_orientation(const TimeAggregateObject& tao) {
  const auto& triangles = tao.triangles();
  const auto& edges = tao.edges();
  const auto& start = tao.edge_triangle_start();
  const auto& edge_triangles = tao.edge_triangles();
  if (triangles.empty()) return 0;
  std::vector<int> parent(triangles.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t e = 0; e < edges.size(); ++e) {
    if (start[e + 1] - start[e] != 2) return 0;  // open or non-manifold
    const int f = edge_triangles[size_t(start[e])], g = edge_triangles[size_t(start[e]) + 1];
    if (runs_from(triangles[size_t(f)], edges[e][0], edges[e][1]) ==
        runs_from(triangles[size_t(g)], edges[e][0], edges[e][1]))
      return 0;  // the two triangles disagree on the side they face
    const int a = find_shell(parent, f), b = find_shell(parent, g);
    parent[size_t(std::max(a, b))] = std::min(a, b);
  }
  std::vector<int> shell(triangles.size());
  for (size_t f = 0; f < triangles.size(); ++f) shell[f] = find_shell(parent, int(f));
  // Signed volume of each shell: the sum over its triangles of (p0 - o) . ((p1 - o) x (p2 - o))
  // / 6 (the factor left out), o a vertex of the shell, near it, for precision.
  std::vector<double> volume(triangles.size());
  int orientation = 0;
  for (int i = 0; i < tao.sample_count(); ++i) {
    std::fill(volume.begin(), volume.end(), 0.0);
    for (size_t f = 0; f < triangles.size(); ++f) {
      const auto& t = triangles[f];
      const Vec3& o = tao.position(i, triangles[size_t(shell[f])][0]);
      const Vec3 p0 = tao.position(i, t[0]) - o, p1 = tao.position(i, t[1]) - o,
                 p2 = tao.position(i, t[2]) - o;
      volume[size_t(shell[f])] += glm::dot(p0, glm::cross(p1, p2));
    }
    for (size_t f = 0; f < triangles.size(); ++f) {
      if (shell[f] != int(f)) continue;
      const int sign = volume[f] > 0.0 ? 1 : volume[f] < 0.0 ? -1 : 0;
      if (sign == 0 || (orientation != 0 && sign != orientation)) return 0;
      orientation = sign;
    }
  }
  return orientation;
}

namespace {
double l1_norm(const Vec3& v) { return std::abs(v.x) + std::abs(v.y) + std::abs(v.z); }
}  // namespace

bool back_facing_throughout(const TimeAggregateObject& tao, int triangle, int interval,
                            const Vec3& direction) {
  const auto& t = tao.triangles()[size_t(triangle)];
  // The edges move linearly, e_k(s) = e_k + s (f_k - e_k), so that
  // n(s) = (1 - s) N0 + s N1 - s (1 - s) C, with N0 and N1 the normals at the samples and
  // C = (f1 - e1) x (f2 - e2); along the ray n(s) . d = a + s (b - a - c) + s^2 c. A face
  // turned towards the ray at either sample (most of those tested) is known after N0 or N1.
  const Vec3& p0 = tao.position(interval, t[0]);
  const Vec3 e1 = tao.position(interval, t[1]) - p0, e2 = tao.position(interval, t[2]) - p0;
  const Vec3 n0 = glm::cross(e1, e2);
  const double a = glm::dot(n0, direction);
  if (!(a > 0.0)) return false;
  const Vec3& q0 = tao.position(interval + 1, t[0]);
  const Vec3 f1 = tao.position(interval + 1, t[1]) - q0, f2 = tao.position(interval + 1, t[2]) - q0;
  const Vec3 n1 = glm::cross(f1, f2);
  const double b = glm::dot(n1, direction);
  if (!(b > 0.0)) return false;
  const Vec3 curve = glm::cross(f1 - e1, f2 - e2);
  const double c = glm::dot(curve, direction);
  // |x . d| <= |x|_1 |d|_1 bounds every product here; the margin is far above their rounding.
  const double margin = 1e-9 * (l1_norm(n0) + l1_norm(n1) + l1_norm(curve)) * l1_norm(direction);
  if (!(a > margin && b > margin)) return false;
  if (!(c > 0.0)) return true;  // concave in s (or linear): smallest at an end
  const double vertex = (a + c - b) / (2.0 * c);
  if (!(vertex > 0.0 && vertex < 1.0)) return true;
  const double slope = b - a - c;
  return a - slope * slope / (4.0 * c) > margin;
}

}  // namespace impasto
