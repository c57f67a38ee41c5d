#include "animation/closest_triangle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace impasto {

namespace {

// Closest point of segment a-b to p as the parameter along it (0 for a zero-length segment).
double segment_parameter(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double length2 = glm::dot(d, d);
  return length2 > 0.0 ? std::clamp(glm::dot(p - a, d) / length2, 0.0, 1.0) : 0.0;
}

Vec3 closest_on_edges(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const double s_ab = segment_parameter(p, a, b), s_bc = segment_parameter(p, b, c),
               s_ca = segment_parameter(p, c, a);
  const Vec3 candidates[3] = {{1.0 - s_ab, s_ab, 0.0}, {0.0, 1.0 - s_bc, s_bc}, {s_ca, 0.0, 1.0 - s_ca}};
  Vec3 best = candidates[0];
  double best_distance = std::numeric_limits<double>::infinity();
  for (const Vec3& w : candidates) {
    const double d = glm::length(w.x * a + w.y * b + w.z * c - p);
    if (d < best_distance) best_distance = d, best = w;
  }
  return best;
}

double box_distance2(const Vec3& p, const Vec3& lower, const Vec3& upper) {
  const Vec3 d = glm::max(glm::max(lower - p, p - upper), Vec3(0.0));
  return glm::dot(d, d);
}

}  // namespace

Vec3 closest_barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a;
  const double area2 = glm::dot(glm::cross(ab, ac), glm::cross(ab, ac));
  const double scale2 = std::max(glm::dot(ab, ab), glm::dot(ac, ac));
  if (!(area2 > 1e-24 * scale2 * scale2)) return closest_on_edges(p, a, b, c);
  // Ericson's Voronoi-region walk.
  const Vec3 ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {1.0, 0.0, 0.0};
  const Vec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return {0.0, 1.0, 0.0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return {1.0 - v, v, 0.0};
  }
  const Vec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return {0.0, 0.0, 1.0};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return {1.0 - w, 0.0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0.0, 1.0 - w, w};
  }
  const double inverse = 1.0 / (va + vb + vc);
  const double v = vb * inverse, w = vc * inverse;
  return {1.0 - v - w, v, w};
}

TriangleTree::TriangleTree(const std::vector<Vec3>& vertices,
                           const std::vector<std::array<int32_t, 3>>& triangles)
    : vertices_(vertices), triangles_(triangles) {
  if (triangles_.empty()) throw std::invalid_argument("closest triangle: the mesh has no triangles");
  for (size_t v = 0; v < vertices_.size(); ++v)
    if (!std::isfinite(vertices_[v].x) || !std::isfinite(vertices_[v].y) || !std::isfinite(vertices_[v].z))
      throw std::invalid_argument("closest triangle: vertex " + std::to_string(v) + " is not finite");
  std::vector<Vec3> centroid(triangles_.size());
  for (size_t t = 0; t < triangles_.size(); ++t) {
    for (int32_t index : triangles_[t])
      if (index < 0 || size_t(index) >= vertices_.size())
        throw std::invalid_argument("closest triangle: triangle " + std::to_string(t) +
                                    " names vertex " + std::to_string(index) + " of " +
                                    std::to_string(vertices_.size()));
    centroid[t] = (vertices_[size_t(triangles_[t][0])] + vertices_[size_t(triangles_[t][1])] +
                   vertices_[size_t(triangles_[t][2])]) / 3.0;
  }
  order_.resize(triangles_.size());
  for (size_t t = 0; t < order_.size(); ++t) order_[t] = int(t);
  nodes_.reserve(2 * triangles_.size());
  build(0, int(triangles_.size()), centroid);
}

int TriangleTree::build(int first, int count, std::vector<Vec3>& centroid) {
  const int index = int(nodes_.size());
  nodes_.emplace_back();
  Vec3 lower(std::numeric_limits<double>::infinity()), upper(-std::numeric_limits<double>::infinity());
  Vec3 centre_lower = lower, centre_upper = upper;
  for (int k = first; k < first + count; ++k) {
    const int t = order_[size_t(k)];
    for (int32_t v : triangles_[size_t(t)]) {
      lower = glm::min(lower, vertices_[size_t(v)]);
      upper = glm::max(upper, vertices_[size_t(v)]);
    }
    centre_lower = glm::min(centre_lower, centroid[size_t(t)]);
    centre_upper = glm::max(centre_upper, centroid[size_t(t)]);
  }
  nodes_[size_t(index)].lower = lower;
  nodes_[size_t(index)].upper = upper;
  constexpr int leaf_size = 4;
  if (count <= leaf_size) {
    nodes_[size_t(index)].first = first;
    nodes_[size_t(index)].count = count;
    return index;
  }
  // Median split along the widest extent of the centroids.
  const Vec3 extent = centre_upper - centre_lower;
  const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
  const int middle = first + count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + middle, order_.begin() + first + count,
                   [&](int a, int b) { return centroid[size_t(a)][axis] < centroid[size_t(b)][axis]; });
  const int left = build(first, middle - first, centroid);
  const int right = build(middle, first + count - middle, centroid);
  nodes_[size_t(index)].left = left;
  nodes_[size_t(index)].right = right;
  return index;
}

ClosestTriangle TriangleTree::closest(const Vec3& p) const {
  ClosestTriangle best;
  double best_distance2 = std::numeric_limits<double>::infinity();
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[size_t(stack[--top])];
    if (box_distance2(p, node.lower, node.upper) >= best_distance2) continue;
    if (node.count > 0) {
      for (int k = node.first; k < node.first + node.count; ++k) {
        const int t = order_[size_t(k)];
        const Vec3& a = vertices_[size_t(triangles_[size_t(t)][0])];
        const Vec3& b = vertices_[size_t(triangles_[size_t(t)][1])];
        const Vec3& c = vertices_[size_t(triangles_[size_t(t)][2])];
        const Vec3 w = closest_barycentric(p, a, b, c);
        const Vec3 q = w.x * a + w.y * b + w.z * c;
        const double d2 = glm::dot(q - p, q - p);
        if (d2 < best_distance2) best_distance2 = d2, best.triangle = t, best.barycentric = w;
      }
      continue;
    }
    // Nearer child last on the stack, so it is searched first.
    const Node& l = nodes_[size_t(node.left)];
    const Node& r = nodes_[size_t(node.right)];
    const double dl = box_distance2(p, l.lower, l.upper), dr = box_distance2(p, r.lower, r.upper);
    if (dl < dr) {
      stack[top++] = node.right;
      stack[top++] = node.left;
    } else {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  best.distance = std::sqrt(best_distance2);
  return best;
}

}  // namespace impasto
