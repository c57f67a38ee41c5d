#include "animation/skinning.h"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace impasto {

namespace {

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const Vec3f& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

Affine3 rotation_about(const glm::dmat3& rotation, const Vec3& rest_centre, const Vec3& posed_centre) {
  // p ↦ R (p − c_rest) + c_posed
  Affine3 m;
  for (int c = 0; c < 3; ++c) m[c] = rotation[c];
  m[3] = posed_centre - rotation * rest_centre;
  return m;
}

// The smallest rotation taking unit vector a to unit vector b.
glm::dmat3 rotation_between(const Vec3& a, const Vec3& b) {
  const double c = glm::dot(a, b);
  if (c < -1.0 + 1e-12) {
    // Half turn about any axis perpendicular to a.
    Vec3 axis = glm::cross(a, std::abs(a.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0));
    axis = glm::normalize(axis);
    return 2.0 * glm::outerProduct(axis, axis) - glm::dmat3(1.0);
  }
  const Vec3 v = glm::cross(a, b);
  // Rodrigues: R = I + [v]x + [v]x² / (1 + c); GLM matrices are column-major.
  const glm::dmat3 k(0.0, v.z, -v.y, -v.z, 0.0, v.x, v.y, -v.x, 0.0);
  return glm::dmat3(1.0) + k + (k * k) / (1.0 + c);
}

SkinBinding bind_to(const TriangleTree& tree, const std::vector<std::array<int32_t, 3>>& triangles,
                    int vertex_count, const std::vector<Vec3f>& points) {
  for (size_t k = 0; k < points.size(); ++k)
    if (!finite(points[k]))
      throw std::invalid_argument("skinning: point " + std::to_string(k) + " is not finite");
  SkinBinding binding;
  binding.vertex_count = vertex_count;
  binding.vertex.resize(points.size());
  binding.weight.resize(points.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k != r.end(); ++k) {
      const ClosestTriangle hit = tree.closest(Vec3(points[k]));
      binding.vertex[k] = triangles[size_t(hit.triangle)];
      binding.weight[k] = Vec3f(hit.barycentric);
    }
  });
  return binding;
}

}  // namespace

void validate_binding(const SkinBinding& binding) {
  if (binding.weight.size() != binding.vertex.size())
    throw std::invalid_argument("skinning: binding has " + std::to_string(binding.vertex.size()) +
                                " vertex triples and " + std::to_string(binding.weight.size()) + " weights");
  for (size_t k = 0; k < binding.vertex.size(); ++k) {
    for (int32_t v : binding.vertex[k])
      if (v < 0 || v >= binding.vertex_count)
        throw std::invalid_argument("skinning: point " + std::to_string(k) + " is bound to vertex " +
                                    std::to_string(v) + " of " + std::to_string(binding.vertex_count));
    if (!finite(binding.weight[k]))
      throw std::invalid_argument("skinning: point " + std::to_string(k) + " has non-finite weights");
  }
}

void check_skinning_inputs(const SkinBinding& binding, const std::vector<Affine3>& transforms, size_t n) {
  validate_binding(binding);
  if (int(transforms.size()) != binding.vertex_count)
    throw std::invalid_argument("skinning: the pose has " + std::to_string(transforms.size()) +
                                " vertex transforms, the binding was made for " +
                                std::to_string(binding.vertex_count) + " vertices");
  if (n != binding.point_count())
    throw std::invalid_argument("skinning: " + std::to_string(n) + " points for a binding of " +
                                std::to_string(binding.point_count()));
}

Affine3 procrustes_rigid_motion(const Vec3* rest, const Vec3* posed, int count) {
  Vec3 rest_centre(0.0), posed_centre(0.0);
  for (int k = 0; k < count; ++k) rest_centre += rest[k], posed_centre += posed[k];
  rest_centre /= double(count);
  posed_centre /= double(count);
  // H = Σ (r − c_r)(p − c_p)ᵀ; with H = U Σ Vᵀ the rotation is V diag(1, 1, det(V Uᵀ)) Uᵀ.
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  double spread = 0.0;
  for (int k = 0; k < count; ++k) {
    const Vec3 r = rest[k] - rest_centre, p = posed[k] - posed_centre;
    const Eigen::Vector3d er(r.x, r.y, r.z), ep(p.x, p.y, p.z);
    h.noalias() += er * ep.transpose();
    spread += glm::dot(r, r) + glm::dot(p, p);
  }
  if (!(spread > 0.0)) return rotation_about(glm::dmat3(1.0), rest_centre, posed_centre);
  // H = U S Vᵀ, U in rest space and V in posed space. The right singular vectors come from the
  // closed-form eigen decomposition of HᵀH (much cheaper than an iterative SVD), the left ones as
  // u_i = H v_i / σ_i; completing both bases by cross products makes U and V proper rotations,
  // and then V Uᵀ is the best proper rotation (the Kabsch determinant correction is built in:
  // det H < 0 only flips the sign of the smallest σ, which tr(Q S) over SO(3) ignores at Q = I).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
  eigen.computeDirect(h.transpose() * h);
  const Eigen::Vector3d lambda = eigen.eigenvalues();  // ascending
  const double sigma1 = std::sqrt(std::max(lambda(2), 0.0)), sigma2 = std::sqrt(std::max(lambda(1), 0.0));
  if (!(sigma1 > 1e-14 * spread))  // all points at their centroid in one of the poses
    return rotation_about(glm::dmat3(1.0), rest_centre, posed_centre);
  const Eigen::Vector3d v1 = eigen.eigenvectors().col(2).normalized();
  const Eigen::Vector3d u1 = (h * v1).normalized();
  if (!(sigma2 > 1e-6 * sigma1)) {
    // Collinear: only the line's direction is known; turn it the shortest way.
    return rotation_about(rotation_between(Vec3(u1.x(), u1.y(), u1.z()), Vec3(v1.x(), v1.y(), v1.z())),
                          rest_centre, posed_centre);
  }
  const Eigen::Vector3d v2 = (eigen.eigenvectors().col(1) - eigen.eigenvectors().col(1).dot(v1) * v1).normalized();
  const Eigen::Vector3d hv2 = h * v2;
  const Eigen::Vector3d u2 = (hv2 - hv2.dot(u1) * u1).normalized();
  Eigen::Matrix3d u, v;
  u << u1, u2, u1.cross(u2);
  v << v1, v2, v1.cross(v2);
  Eigen::Matrix3d r = v * u.transpose();
  if (!((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9) || !r.allFinite()) {
    // Not expected; the iterative SVD as a safety net, with the determinant correction.
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
    d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
    r = svd.matrixV() * d * svd.matrixU().transpose();
  }
  glm::dmat3 rotation;
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row) rotation[c][row] = r(row, c);
  return rotation_about(rotation, rest_centre, posed_centre);
}

SkinningProxy::SkinningProxy(std::vector<Vec3> rest_vertices,
                             std::vector<std::array<int32_t, 3>> triangles)
    : rest_vertices_(std::move(rest_vertices)),
      triangles_(std::move(triangles)),
      rest_tree_(rest_vertices_, triangles_) {
  // One-rings: every vertex that shares a triangle with v (the tree has checked the indices).
  const size_t n = rest_vertices_.size();
  std::vector<std::vector<int32_t>> rings(n);
  for (const auto& t : triangles_)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (a != b) rings[size_t(t[size_t(a)])].push_back(t[size_t(b)]);
  ring_start_.assign(n + 1, 0);
  for (size_t v = 0; v < n; ++v) {
    std::sort(rings[v].begin(), rings[v].end());
    rings[v].erase(std::unique(rings[v].begin(), rings[v].end()), rings[v].end());
    ring_start_[v + 1] = ring_start_[v] + int32_t(rings[v].size());
  }
  ring_.reserve(size_t(ring_start_[n]));
  for (const auto& ring : rings) ring_.insert(ring_.end(), ring.begin(), ring.end());
}

std::vector<int> SkinningProxy::one_ring(int vertex) const {
  return std::vector<int>(ring_.begin() + ring_start_[size_t(vertex)],
                          ring_.begin() + ring_start_[size_t(vertex) + 1]);
}

std::vector<Affine3> SkinningProxy::vertex_transforms(const std::vector<Vec3>& posed_vertices) const {
  if (posed_vertices.size() != rest_vertices_.size())
    throw std::invalid_argument("skinning: the pose has " + std::to_string(posed_vertices.size()) +
                                " vertices, the rest mesh " + std::to_string(rest_vertices_.size()));
  for (size_t v = 0; v < posed_vertices.size(); ++v)
    if (!finite(posed_vertices[v]))
      throw std::invalid_argument("skinning: posed vertex " + std::to_string(v) + " is not finite");
  std::vector<Affine3> transforms(rest_vertices_.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rest_vertices_.size(), 512), [&](const tbb::blocked_range<size_t>& r) {
    std::vector<Vec3> rest, posed;
    for (size_t v = r.begin(); v != r.end(); ++v) {
      rest.assign(1, rest_vertices_[v]);
      posed.assign(1, posed_vertices[v]);
      for (int32_t k = ring_start_[v]; k < ring_start_[v + 1]; ++k) {
        rest.push_back(rest_vertices_[size_t(ring_[size_t(k)])]);
        posed.push_back(posed_vertices[size_t(ring_[size_t(k)])]);
      }
      transforms[v] = procrustes_rigid_motion(rest.data(), posed.data(), int(rest.size()));
    }
  });
  return transforms;
}

SkinBinding SkinningProxy::bind(const std::vector<Vec3f>& rest_points) const {
  return bind_to(rest_tree_, triangles_, vertex_count(), rest_points);
}

SkinBinding SkinningProxy::bind_posed(const std::vector<Vec3>& posed_vertices,
                                      const std::vector<Vec3f>& posed_points) const {
  if (posed_vertices.size() != rest_vertices_.size())
    throw std::invalid_argument("skinning: the pose has " + std::to_string(posed_vertices.size()) +
                                " vertices, the rest mesh " + std::to_string(rest_vertices_.size()));
  const TriangleTree posed_tree(posed_vertices, triangles_);
  return bind_to(posed_tree, triangles_, vertex_count(), posed_points);
}

void skin_points(const SkinBinding& binding, const std::vector<Affine3>& transforms,
                 const Vec3f* rest, Vec3f* posed, size_t n) {
  check_skinning_inputs(binding, transforms, n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 2048), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k != r.end(); ++k)
      posed[k] = Vec3f(blended_motion(binding, transforms, k) * Vec4(Vec3(rest[k]), 1.0));
  });
}

std::vector<Vec3f> skin_points(const SkinBinding& binding, const std::vector<Affine3>& transforms,
                               const std::vector<Vec3f>& rest) {
  std::vector<Vec3f> posed(rest.size());
  skin_points(binding, transforms, rest.data(), posed.data(), rest.size());
  return posed;
}

std::vector<Vec3f> unskin_points(const SkinBinding& binding, const std::vector<Affine3>& transforms,
                                 const std::vector<Vec3f>& posed) {
  check_skinning_inputs(binding, transforms, posed.size());
  std::vector<Vec3f> rest(posed.size());
  std::vector<char> singular(posed.size(), 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, posed.size(), 2048), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k != r.end(); ++k) {
      const Affine3 m = blended_motion(binding, transforms, k);
      const glm::dmat3 a(m[0], m[1], m[2]);
      const double det = glm::determinant(a);
      if (!(std::abs(det) >= 1e-9)) {
        singular[k] = 1;
        continue;
      }
      rest[k] = Vec3f(glm::inverse(a) * (Vec3(posed[k]) - m[3]));
    }
  });
  for (size_t k = 0; k < singular.size(); ++k)
    if (singular[k])
      throw std::invalid_argument("skinning: the blended motion of point " + std::to_string(k) +
                                  " is singular and cannot be inverted");
  return rest;
}

}  // namespace impasto
