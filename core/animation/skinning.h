#pragma once
// Stroke skinning (thesis §4.3): strokes follow the proxy mesh's deformation.
//
// Per proxy vertex v_i, M_i is the least-squares rigid motion (orthogonal Procrustes / Kabsch,
// reflection-safe) that carries v_i and its one-ring V_i^1 from the rest pose to the pose: a
// rotation about the rest centroid of those vertices followed by the move of the centroid, so
// it extends to the space around the mesh. A stroke point binds, once, to its closest triangle
// with the barycentric coordinates w of its closest point, and then moves by the blend of the
// three corners' motions (Eq. 4.1):
//   M = Σ w_i M_i  (a blend of 3×4 affine matrices),   p_pose = M p_rest.
// Strokes are stored in the rest pose: a point painted in a pose is bound on the posed mesh and
// brought to rest by p_rest = M⁻¹ p_posed.
//
// The closest-triangle binding is continuous for points on and outside the surface, but a
// point on the medial axis of the proxy (inside a convex part, e.g. on the spokes of a faceted
// cylinder) has two closest triangles, and points on either side of it take different weights.
// Where the corners' motions differ (near a joint) such points jump by a small fraction of the
// deformation; where the proxy moves rigidly nothing shows. That is the thesis's method.
#include "animation/closest_triangle.h"
#include "base/vec.h"

#include <array>
#include <cstdint>
#include <vector>

namespace impasto {

// An affine map of R³, p ↦ A p + t, as GLM's 4-column, 3-row matrix: apply as M * Vec4(p, 1).
using Affine3 = glm::dmat4x3;

// Each stroke point's binding: the proxy vertices of its closest triangle and their weights.
struct SkinBinding {
  int vertex_count = 0;                        // vertices of the proxy the binding refers to
  std::vector<std::array<int32_t, 3>> vertex;  // per point: the triangle's corners
  std::vector<Vec3f> weight;                   // per point: barycentric weights, sum 1
  size_t point_count() const { return vertex.size(); }
};

// Checks sizes, indices in [0, vertex_count) and finite weights; throws std::invalid_argument
// naming the first bad point.
void validate_binding(const SkinBinding& binding);

// Checks a binding against a pose before skinning n points: validate_binding, then one
// transform per bound vertex and n = binding.point_count(); std::invalid_argument otherwise.
void check_skinning_inputs(const SkinBinding& binding, const std::vector<Affine3>& transforms, size_t n);

// M = Σ_i w_i M_i (Eq. 4.1) of bound point k, without checks.
inline Affine3 blended_motion(const SkinBinding& binding, const std::vector<Affine3>& transforms,
                              size_t k) {
  const std::array<int32_t, 3>& v = binding.vertex[k];
  const Vec3f& w = binding.weight[k];
  return double(w.x) * transforms[size_t(v[0])] + double(w.y) * transforms[size_t(v[1])] +
         double(w.z) * transforms[size_t(v[2])];
}

class SkinningProxy {
 public:
  // rest_vertices: V positions of the proxy in its rest pose (scene units); triangles: F index
  // triples. Builds the one-rings and a closest-triangle tree of the rest mesh. Throws
  // std::invalid_argument on no triangles, bad indices or non-finite vertices.
  SkinningProxy(std::vector<Vec3> rest_vertices, std::vector<std::array<int32_t, 3>> triangles);

  int vertex_count() const { return int(rest_vertices_.size()); }
  const std::vector<Vec3>& rest_vertices() const { return rest_vertices_; }
  const std::vector<std::array<int32_t, 3>>& triangles() const { return triangles_; }
  // The vertices of v's one-ring (sharing a triangle with v), without v itself.
  std::vector<int> one_ring(int vertex) const;

  // M_i for every vertex: the rigid motion of the vertex and its one-ring from rest to
  // posed_vertices (V positions, the same topology). Degenerate one-rings: a vertex without
  // neighbours (or all of them at one point) gets the translation of its centroid; a collinear
  // one-ring the smallest rotation taking the rest line to the posed line (the rotation about
  // the line is undetermined). Multithreaded. Throws std::invalid_argument when the vertex count
  // differs from the rest mesh's or a vertex is not finite.
  std::vector<Affine3> vertex_transforms(const std::vector<Vec3>& posed_vertices) const;

  // Binds rest-pose stroke points (N positions) to their closest rest triangles.
  // Multithreaded. Throws std::invalid_argument on a non-finite point.
  SkinBinding bind(const std::vector<Vec3f>& rest_points) const;

  // Binds points painted in a pose to their closest triangles of the posed mesh (a tree of the
  // posed mesh is built for the call). Use with unskin_points to bring them to rest; keep the
  // binding for them so that skinning them back reproduces the painted positions exactly.
  SkinBinding bind_posed(const std::vector<Vec3>& posed_vertices,
                         const std::vector<Vec3f>& posed_points) const;

 private:
  std::vector<Vec3> rest_vertices_;
  std::vector<std::array<int32_t, 3>> triangles_;
  std::vector<int32_t> ring_start_;  // CSR: vertex v's ring is ring_[ring_start_[v] .. [v+1])
  std::vector<int32_t> ring_;
  TriangleTree rest_tree_;
};

// The rigid motion (rotation about the rest centroid, then translation) that best carries the
// `count` rest points onto the posed points in the least-squares sense (Kabsch with the
// determinant correction, so never a reflection). Degenerate inputs as in vertex_transforms.
Affine3 procrustes_rigid_motion(const Vec3* rest, const Vec3* posed, int count);

// Eq. 4.1: p_pose = (Σ_i w_i M_i) p_rest for n points (rest → posed, may not alias).
// transforms: one per proxy vertex (vertex_transforms). Multithreaded. Throws
// std::invalid_argument when transforms.size() differs from binding.vertex_count or the point
// count from the binding's.
void skin_points(const SkinBinding& binding, const std::vector<Affine3>& transforms,
                 const Vec3f* rest, Vec3f* posed, size_t n);
std::vector<Vec3f> skin_points(const SkinBinding& binding, const std::vector<Affine3>& transforms,
                               const std::vector<Vec3f>& rest);

// The inverse path: p_rest = (Σ_i w_i M_i)⁻¹ p_posed. Same errors as skin_points, and
// std::invalid_argument when a blended matrix is singular (|det| < 1e-9: corner rotations
// that nearly cancel).
std::vector<Vec3f> unskin_points(const SkinBinding& binding, const std::vector<Affine3>& transforms,
                                 const std::vector<Vec3f>& posed);

}  // namespace impasto
