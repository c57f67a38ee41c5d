#include "canvas/proxy_mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace impasto {

namespace {

// Union-find over triangle corners, for the fans around each vertex.
struct DisjointSets {
  std::vector<int32_t> parent;
  explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int32_t find(int32_t i) {
    while (parent[size_t(i)] != i) i = parent[size_t(i)] = parent[size_t(parent[size_t(i)])];
    return i;
  }
  void join(int32_t a, int32_t b) { parent[size_t(find(a))] = find(b); }
};

std::string vec_text(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return s.str();
}

}  // namespace

std::string ProxyTopology::describe() const {
  std::ostringstream s;
  if (closed_manifold()) {
    s << "closed 2-manifold, " << triangle_count << " triangles";
    if (signed_volume < 0.0) s << " (normals point inward: the sign is flipped)";
  } else {
    s << (boundary_edges > 0 ? "open" : "closed") << " mesh, " << triangle_count
      << " triangles:";
    const char* separator = " ";
    auto item = [&](int count, const char* what) {
      if (count == 0) return;
      s << separator << count << " " << what;
      separator = ", ";
    };
    item(boundary_edges, "boundary edges");
    item(non_manifold_edges, "non-manifold edges");
    item(inconsistently_oriented_edges, "inconsistently oriented edges");
    item(non_manifold_vertices, "non-manifold vertices");
    s << " (sign from the winding number)";
  }
  if (degenerate_triangles > 0) s << "; " << degenerate_triangles << " zero-area triangles";
  return s.str();
}

ProxyMesh::ProxyMesh(std::vector<Vec3> vertices, std::vector<ProxyTriangle> triangles)
    : vertices_(std::move(vertices)), triangles_(std::move(triangles)) {
  if (triangles_.empty()) throw std::invalid_argument("proxy mesh has no triangles");
  for (size_t i = 0; i < vertices_.size(); ++i) {
    const Vec3& v = vertices_[i];
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      throw std::invalid_argument("proxy mesh vertex " + std::to_string(i) +
                                  " is not finite: " + vec_text(v));
  }
  const int64_t vertex_count = int64_t(vertices_.size());
  for (size_t t = 0; t < triangles_.size(); ++t) {
    for (int32_t v : triangles_[t])
      if (v < 0 || v >= vertex_count)
        throw std::invalid_argument("proxy mesh triangle " + std::to_string(t) +
                                    " uses vertex index " + std::to_string(v) + ", outside [0, " +
                                    std::to_string(vertex_count) + ")");
  }

  ProxyTopology& topo = topology_;
  topo.vertex_count = int(vertices_.size());
  topo.triangle_count = int(triangles_.size());

  // Degenerate triangles and the enclosed volume: the sum of the signed volumes of the
  // tetrahedra from a centre to each triangle. The centre of the bounding box, not the origin:
  // for a small mesh far from the origin those tetrahedra are huge and their sum would lose
  // the mesh's volume to rounding (and could give it the wrong sign).
  Vec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const Vec3& v : vertices_) lo = glm::min(lo, v), hi = glm::max(hi, v);
  const Vec3 centre = vertices_.empty() ? Vec3(0.0) : 0.5 * (lo + hi);
  degenerate_.assign(triangles_.size(), 0);
  for (size_t t = 0; t < triangles_.size(); ++t) {
    const Vec3& a = vertices_[size_t(triangles_[t][0])];
    const Vec3& b = vertices_[size_t(triangles_[t][1])];
    const Vec3& c = vertices_[size_t(triangles_[t][2])];
    const Vec3 ab = b - a, ac = c - a, bc = c - b;
    const double longest2 = std::max({glm::dot(ab, ab), glm::dot(ac, ac), glm::dot(bc, bc)});
    const double twice_area = glm::length(glm::cross(ab, ac));
    if (!(twice_area > 1e-12 * longest2)) {
      degenerate_[t] = 1;
      ++topo.degenerate_triangles;
    }
    topo.signed_volume += glm::dot(a - centre, glm::cross(b - centre, c - centre)) / 6.0;
  }

  // Undirected edges: sort the 3F half-edges by their vertex pair.
  struct HalfEdge {
    int32_t low, high;  // vertex indices, low <= high
    int32_t side;       // 3 t + k
    bool forward;       // low -> high in the triangle's winding
  };
  std::vector<HalfEdge> half_edges(3 * triangles_.size());
  for (size_t t = 0; t < triangles_.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int32_t u = triangles_[t][size_t(k)], v = triangles_[t][size_t((k + 1) % 3)];
      half_edges[3 * t + size_t(k)] = {std::min(u, v), std::max(u, v), int32_t(3 * t + size_t(k)),
                                       u < v};
    }
  std::sort(half_edges.begin(), half_edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.low != y.low ? x.low < y.low : x.high < y.high;
  });
  triangle_edges_.assign(3 * triangles_.size(), -1);
  DisjointSets corners(3 * triangles_.size());
  for (size_t begin = 0; begin < half_edges.size();) {
    size_t end = begin + 1;
    while (end < half_edges.size() && half_edges[end].low == half_edges[begin].low &&
           half_edges[end].high == half_edges[begin].high)
      ++end;
    const int32_t edge = topo.edge_count++;
    for (size_t i = begin; i < end; ++i) triangle_edges_[size_t(half_edges[i].side)] = edge;
    const size_t uses = end - begin;
    if (uses == 1) {
      ++topo.boundary_edges;
    } else if (uses > 2) {
      ++topo.non_manifold_edges;
    } else {
      const HalfEdge& e0 = half_edges[begin];
      const HalfEdge& e1 = half_edges[begin + 1];
      if (e0.forward == e1.forward) ++topo.inconsistently_oriented_edges;
      // The two triangles meet at both end vertices: their corners there belong to one fan.
      // Corner of side 3t+k at its start vertex is 3t+k, at its end vertex 3t+(k+1)%3.
      auto corner_at = [&](const HalfEdge& e, int32_t vertex) {
        const int32_t t = e.side / 3, k = e.side % 3;
        return triangles_[size_t(t)][size_t(k)] == vertex ? e.side : 3 * t + (k + 1) % 3;
      };
      for (int32_t vertex : {e0.low, e0.high}) corners.join(corner_at(e0, vertex), corner_at(e1, vertex));
    }
    begin = end;
  }

  // A vertex is manifold when all its corners lie in one fan.
  std::vector<int32_t> fan_of_vertex(vertices_.size(), -1);
  std::vector<uint8_t> counted(vertices_.size(), 0);
  for (size_t corner = 0; corner < 3 * triangles_.size(); ++corner) {
    const size_t vertex = size_t(triangles_[corner / 3][corner % 3]);
    const int32_t fan = corners.find(int32_t(corner));
    if (fan_of_vertex[vertex] < 0) {
      fan_of_vertex[vertex] = fan;
    } else if (fan_of_vertex[vertex] != fan && !counted[vertex]) {
      counted[vertex] = 1;
      ++topo.non_manifold_vertices;
    }
  }
}

}  // namespace impasto
