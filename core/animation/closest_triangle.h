#pragma once
// Closest point on a triangle mesh, for binding stroke points to the proxy (thesis §4.3).
// A small bounding-volume hierarchy over the triangles (median splits, boxes in double),
// searched nearest box first. Embree is kept to canvas/ and motion/ (shared/DESIGN.md); the
// binding runs once per layer at rest, so this simple tree is fast enough.
#include "base/vec.h"

#include <array>
#include <cstdint>
#include <vector>

namespace impasto {

// The closest point of a triangle: its index and the barycentric coordinates of the point
// (weights of the triangle's three corners, ≥ 0, summing to 1).
struct ClosestTriangle {
  int triangle = -1;
  Vec3 barycentric{0.0};
  double distance = 0.0;  // scene units
};

// Closest point of triangle (a, b, c) to p as barycentric coordinates (Ericson, Real-Time
// Collision Detection §5.1.5); points on edges and corners get the clamped coordinates.
// A degenerate triangle (collinear corners) gives the closest point of its edges.
Vec3 closest_barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

class TriangleTree {
 public:
  // vertices: V positions; triangles: F index triples into vertices. Throws
  // std::invalid_argument on no triangles, an index outside [0, V) or a non-finite vertex.
  TriangleTree(const std::vector<Vec3>& vertices, const std::vector<std::array<int32_t, 3>>& triangles);

  // The triangle closest to p and the barycentric coordinates of its closest point. Thread-safe.
  ClosestTriangle closest(const Vec3& p) const;

 private:
  struct Node {
    Vec3 lower, upper;
    int first = 0, count = 0;  // leaf: order_[first .. first + count); inner: count = 0
    int left = -1, right = -1;
  };
  int build(int first, int count, std::vector<Vec3>& centroid);

  std::vector<Vec3> vertices_;
  std::vector<std::array<int32_t, 3>> triangles_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace impasto
