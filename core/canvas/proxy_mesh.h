#pragma once
// The proxy object of thesis §3.2.1: a triangle mesh M whose signed distance defines the
// implicit canvas. The thesis requires M to be a closed, consistently oriented 2-manifold
// with outward normals; real proxies (Blender's Suzanne, meshes with holes) often are not, so
// the mesh is validated for what would break the maths (non-finite vertices, bad indices, no
// faces) and analysed for what only changes how the sign is computed (boundary and
// non-manifold edges, inconsistent orientation), reported once in ProxyTopology.
#include "base/vec.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace impasto {

using ProxyTriangle = std::array<int32_t, 3>;  // vertex indices, counter-clockwise seen from outside

// What the topology analysis found. Edges are undirected vertex pairs used by at least one
// triangle (degenerate triangles included).
struct ProxyTopology {
  int vertex_count = 0;
  int triangle_count = 0;
  int edge_count = 0;
  int degenerate_triangles = 0;           // zero area (collinear or repeated vertices)
  int boundary_edges = 0;                 // used by one triangle: the mesh has holes
  int non_manifold_edges = 0;             // used by three or more triangles
  int inconsistently_oriented_edges = 0;  // used twice in the same direction
  int non_manifold_vertices = 0;          // a vertex whose triangles form several fans
  // Volume enclosed, by the divergence theorem (scene units³): > 0 when a closed mesh's normals
  // point outward. Meaningless for open meshes.
  double signed_volume = 0.0;

  // True for a closed, consistently oriented 2-manifold: the angle-weighted pseudonormal then
  // gives the sign of the distance (Bærentzen & Aanæs 2005).
  bool closed_manifold() const {
    return boundary_edges == 0 && non_manifold_edges == 0 && inconsistently_oriented_edges == 0 &&
           non_manifold_vertices == 0;
  }
  // One line for the user, e.g. "closed 2-manifold, 960 triangles" or
  // "open mesh: 12 boundary edges, 4 non-manifold edges (sign from the winding number)".
  std::string describe() const;
};

class ProxyMesh {
 public:
  // vertices: #V positions, scene units, finite. triangles: #F vertex-index triples in
  // [0, #V), #F >= 1. Throws std::invalid_argument naming the first offending vertex or
  // triangle. Zero-area triangles are accepted (and counted in the topology).
  ProxyMesh(std::vector<Vec3> vertices, std::vector<ProxyTriangle> triangles);

  const std::vector<Vec3>& vertices() const { return vertices_; }
  const std::vector<ProxyTriangle>& triangles() const { return triangles_; }
  const ProxyTopology& topology() const { return topology_; }

  // Undirected edge of each triangle side: triangle_edges()[3 t + k] is the edge joining
  // corners k and (k + 1) % 3 of triangle t, an index in [0, topology().edge_count).
  const std::vector<int32_t>& triangle_edges() const { return triangle_edges_; }

  // Whether triangle t has (numerically) zero area: |ab × ac| <= 1e-12 · max edge length².
  bool degenerate(int triangle) const { return degenerate_[size_t(triangle)] != 0; }

 private:
  std::vector<Vec3> vertices_;
  std::vector<ProxyTriangle> triangles_;
  std::vector<int32_t> triangle_edges_;
  std::vector<uint8_t> degenerate_;
  ProxyTopology topology_;
};

}  // namespace impasto
