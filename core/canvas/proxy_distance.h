#pragma once
// f_proxy of thesis §3.2.1 and §3.3.4: the signed Euclidean distance to a proxy mesh M,
//   |f_proxy(x)| = min_{c in M} |x - c|,        f_proxy > 0 outside, < 0 inside (Eq. 3.1),
// with the sign sign((x - c) · n) from the angle-weighted pseudonormal n of the face, edge or
// vertex on which the closest point c lies (Bærentzen & Aanæs 2005; the thesis prints
// sign((c - x) · n), which with outward normals gives the opposite of Eq. 3.1), and the
// gradient of §3.3.4:
//   ∇f_proxy(x) = n                                  if |x - c| < δ,
//               = sign · (x - c) / |x - c|           otherwise.
// For a proxy that is not a closed, consistently oriented 2-manifold (holes, non-manifold
// edges or vertices, see ProxyTopology) the pseudonormal sign is undefined; the sign then comes
// from the generalized winding number w(x) = Σ_T Ω_T(x) / 4π (Jacobson et al. 2013): inside
// when w >= 1/2. A closed manifold whose normals all point inward (negative volume) is turned
// around, so Eq. 3.1 holds either way.
//
// Closest points come from a 4-wide bounding volume hierarchy built by Embree's BVH builder
// (rtcBuildBVH, SAH, leaves of 4 triangles) and traversed here, nearest child first, with
// per-triangle data precomputed for Ericson's closest-point-on-triangle test, which runs only
// on triangles whose single-precision lower bound (plane and enclosing disk, 4 at a time) can
// beat the best distance so far, lowest bound first; each thread remembers the
// triangle of its previous query, whose distance bounds the next one (strokes query runs of
// nearby points), and the set of leaves within a radius of a point a few steps ahead of its
// previous queries: a query whose bound ball lies inside that radius scans the set instead of
// traversing the tree (the answer is the same exact closest point). Embree's own rtcPointQuery
// is kept as a reference method.
#include "canvas/canvas_field.h"
#include "canvas/proxy_mesh.h"

#include <cstddef>
#include <memory>

namespace impasto {

enum class ClosestPointMethod {
  Bvh,                // the hierarchy above (default)
  EmbreePointQuery,   // rtcPointQuery with a closest-point-on-triangle callback
};

// Where the closest point lies on its triangle.
enum class TriangleFeature { Face, Edge, Vertex };

struct ClosestPoint {
  Vec3 point{0.0};       // c, on M
  double distance = 0.0; // |x - c|, scene units
  int triangle = -1;     // index into ProxyMesh::triangles() of a triangle holding c
  TriangleFeature feature = TriangleFeature::Face;
  Vec3 pseudonormal{0.0};  // unit angle-weighted pseudonormal of the feature (outward)
};

class ProxySignedDistance final : public CanvasField {
 public:
  // Builds the hierarchy (and, for EmbreePointQuery, an Embree scene) for `mesh`, which is
  // copied. One Embree device per proxy.
  explicit ProxySignedDistance(const ProxyMesh& mesh,
                               ClosestPointMethod method = ClosestPointMethod::Bvh);
  ~ProxySignedDistance() override;
  ProxySignedDistance(const ProxySignedDistance&) = delete;
  ProxySignedDistance& operator=(const ProxySignedDistance&) = delete;

  // f_proxy(x) and ∇f_proxy(x) (unit length) at the point x, scene units. Thread-safe.
  FieldSample sample(const Vec3& x) const override;
  // 1: a signed distance is 1-Lipschitz.
  double lipschitz_bound() const override { return 1.0; }

  // f and ∇f at count points (points[i] -> out[i]), in parallel over contiguous chunks so that
  // consecutive points keep their coherence.
  void sample_many(const Vec3* points, size_t count, FieldSample* out) const;

  // The closest point on M to x, with its feature and pseudonormal. Thread-safe.
  ClosestPoint closest_point(const Vec3& x) const;

  // Generalized winding number w(x) = Σ_T Ω_T(x) / 4π: 1 inside a closed outward mesh, 0
  // outside, between for open meshes. Far clusters of triangles are approximated by their
  // dipole term (Barill et al. 2018) when farther than 3 cluster radii, so the result is
  // within about 0.02 of the exact sum (which it is where M is near x).
  double winding_number(const Vec3& x) const;

  // Whether the sign comes from the winding number (M is not a closed oriented manifold).
  bool sign_from_winding_number() const;
  // δ of §3.3.4: closer to M than this, the gradient is the pseudonormal (scene units,
  // 1e-8 of the bounding box diagonal).
  double gradient_switch_distance() const;

  const ProxyMesh& mesh() const;
  const ProxyTopology& topology() const { return mesh().topology(); }
  // Unit angle-weighted pseudonormal of each vertex, outward (zero for unused vertices).
  const std::vector<Vec3>& vertex_normals() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace impasto
