#include "motion/back_faces.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include <tbb/parallel_for.h>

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

bool faces_away_throughout(const TimeAggregateObject& tao, int triangle, int interval,
                           const Vec4& eye, int orientation) {
  const auto& t = tao.triangles()[size_t(triangle)];
  // The edges move linearly, e_k(s) = e_k + s (f_k - e_k), so that
  // n(s) = (1 - s) N0 + s N1 - s (1 - s) C = n0 + s n1 + s^2 n2, with N0 and N1 the normals at
  // the samples and C = (f1 - e1) x (f2 - e2); and w p0(s) - e = v0 + s v1.
  const Vec3& p0 = tao.position(interval, t[0]);
  const Vec3 e1 = tao.position(interval, t[1]) - p0, e2 = tao.position(interval, t[2]) - p0;
  const Vec3& q0 = tao.position(interval + 1, t[0]);
  const Vec3 f1 = tao.position(interval + 1, t[1]) - q0, f2 = tao.position(interval + 1, t[2]) - q0;
  const double side = double(orientation);
  const Vec3 n0 = side * glm::cross(e1, e2), n1_sample = side * glm::cross(f1, f2);
  const Vec3 n2 = side * glm::cross(f1 - e1, f2 - e2);
  const Vec3 n1 = n1_sample - n0 - n2;
  const Vec3 v0 = eye.w * p0 - Vec3(eye), v1 = eye.w * (q0 - p0);
  // g(s) = k0 + k1 s + k2 s^2 + k3 s^3.
  const double k0 = glm::dot(n0, v0), k1 = glm::dot(n0, v1) + glm::dot(n1, v0);
  const double k2 = glm::dot(n1, v1) + glm::dot(n2, v0), k3 = glm::dot(n2, v1);
  // |x . y| <= |x|_1 |y|_1 bounds every product here; the margin is far above their rounding.
  const double margin =
      1e-9 * (l1_norm(n0) + l1_norm(n1) + l1_norm(n2)) * (l1_norm(v0) + l1_norm(v1));
  const auto g = [&](double s) { return k0 + s * (k1 + s * (k2 + s * k3)); };
  if (!(k0 > margin && g(1.0) > margin)) return false;  // most TVEs tested end here
  // Stationary points inside the interval: roots of g'(s) = 3 k3 s^2 + 2 k2 s + k1.
  const auto above_at = [&](double s) { return !(s > 0.0 && s < 1.0) || g(s) > margin; };
  const double a = 3.0 * k3, b = 2.0 * k2, c = k1;
  if (a == 0.0) return b == 0.0 || above_at(-c / b);
  const double discriminant = b * b - 4.0 * a * c;
  if (discriminant < 0.0) return true;  // g is monotonic
  const double q = -0.5 * (b + std::copysign(std::sqrt(discriminant), b));
  if (q == 0.0) return true;  // b = c = 0: the only stationary point is s = 0
  return above_at(q / a) && above_at(c / q);
}

BackFacingTves::BackFacingTves(const TimeAggregateObject& tao, const Vec4& eye, int orientation,
                               int first_interval, int last_interval)
    : triangle_count_(tao.triangle_count()),
      first_interval_(std::max(first_interval, 0)),
      last_interval_(std::min(last_interval, tao.sample_count() - 2)) {
  if (last_interval_ < first_interval_) return;
  away_.resize(size_t(last_interval_ - first_interval_ + 1) * size_t(triangle_count_));
  tbb::parallel_for(first_interval_, last_interval_ + 1, [&](int interval) {
    uint8_t* row = &away_[size_t(interval - first_interval_) * size_t(triangle_count_)];
    for (int f = 0; f < triangle_count_; ++f)
      row[f] = faces_away_throughout(tao, f, interval, eye, orientation);
  });
}

}  // namespace impasto
