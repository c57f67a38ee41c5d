#pragma once
// The time aggregate object (TAO) of thesis §5.2.2 / §5.3.1: N_t samples of a triangle mesh
// with static topology, taken at increasing times t_0 < ... < t_{N_t-1}. Its primitives are the
// N_t * N_F sampled triangles and the (N_t - 1) * N_E bilinear patches that join each edge at
// sample i to itself at sample i + 1 (Eq. 5.2); the ray intersection lives in
// motion/tao_intersector.h. Between samples every vertex moves linearly; per-vertex motion
// vectors are central differences of the samples (motion_vector).
#include "base/vec.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace impasto {

class TimeAggregateObject {
 public:
  // samples[i][j]: position of vertex j at time times[i] (world units). times: strictly
  // increasing, at least 2 (so the time range is never empty). triangles: vertex indices of
  // each face, the same for every sample. uvs: one texture coordinate per vertex, or empty.
  // reference_positions: the mesh in a reference configuration (rest pose), used by effects
  // that compare surface locations over time (speed lines); empty = samples[0].
  // Throws std::invalid_argument naming the problem: fewer than 2 samples, times not finite or
  // not strictly increasing (a zero-length time range), a sample whose vertex count differs
  // from sample 0's (topology change), non-finite positions, triangle indices out of range or
  // repeated, uvs or reference positions of the wrong count.
  TimeAggregateObject(std::vector<double> times, const std::vector<std::vector<Vec3>>& samples,
                      std::vector<std::array<int, 3>> triangles, std::vector<Vec2> uvs = {},
                      std::vector<Vec3> reference_positions = {});

  int sample_count() const { return int(times_.size()); }
  int vertex_count() const { return vertex_count_; }
  int triangle_count() const { return int(triangles_.size()); }
  int edge_count() const { return int(edges_.size()); }
  const std::vector<double>& times() const { return times_; }
  double time_begin() const { return times_.front(); }
  double time_end() const { return times_.back(); }

  // Vertex j at sample i (world units), and its area-weighted unit normal in that sample.
  const Vec3& position(int sample, int vertex) const {
    return positions_[size_t(sample) * size_t(vertex_count_) + size_t(vertex)];
  }
  const Vec3f& normal(int sample, int vertex) const {
    return normals_[size_t(sample) * size_t(vertex_count_) + size_t(vertex)];
  }
  // Motion vector of vertex j at sample i (world units per time unit): the central difference
  // (v_j(t_{i+1}) - v_j(t_{i-1})) / (t_{i+1} - t_{i-1}), one-sided at the first and last sample;
  // exact for uniform motion and for motion quadratic in time on uniform samples. Interpolated
  // linearly between samples it is continuous in time, unlike the velocity of each interval,
  // which jumps at every sample of an accelerating mesh. Time shift (Algorithm 6) needs that continuity: a jump in
  // |motion| leaves a gap between the shifted times of neighbouring fragments.
  Vec3 motion_vector(int sample, int vertex) const {
    const int before = std::max(sample - 1, 0), after = std::min(sample + 1, sample_count() - 1);
    return (position(after, vertex) - position(before, vertex)) /
           (times_[size_t(after)] - times_[size_t(before)]);
  }
  const Vec3& reference_position(int vertex) const {
    return reference_positions_.empty() ? positions_[size_t(vertex)]
                                        : reference_positions_[size_t(vertex)];
  }
  bool has_uvs() const { return !uvs_.empty(); }
  Vec2 uv(int vertex) const { return uvs_.empty() ? Vec2(0.0) : uvs_[size_t(vertex)]; }

  const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }
  // Unique undirected edges (first vertex < second), and for triangle f the indices of its
  // edges (v0,v1), (v1,v2), (v2,v0).
  const std::vector<std::array<int, 2>>& edges() const { return edges_; }
  const std::array<int, 3>& triangle_edges(int triangle) const {
    return triangle_edges_[size_t(triangle)];
  }
  // The triangles sharing edge e: edge_triangles()[edge_triangle_start()[e] ...
  // edge_triangle_start()[e + 1]).
  const std::vector<int>& edge_triangle_start() const { return edge_triangle_start_; }
  const std::vector<int>& edge_triangles() const { return edge_triangles_; }

  // The sample interval i with t_i <= time < t_{i+1}, clamped to [0, N_t - 2].
  int interval_at(double time) const;

  // Bytes held by this object's arrays (not the Embree scene).
  size_t memory_bytes() const;

 private:
  std::vector<double> times_;
  int vertex_count_ = 0;
  std::vector<Vec3> positions_;  // sample-major, N_t * N_V
  std::vector<Vec3f> normals_;   // sample-major, N_t * N_V
  std::vector<std::array<int, 3>> triangles_;
  std::vector<Vec2> uvs_;
  std::vector<Vec3> reference_positions_;
  std::vector<std::array<int, 2>> edges_;
  std::vector<std::array<int, 3>> triangle_edges_;
  std::vector<int> edge_triangle_start_;
  std::vector<int> edge_triangles_;
};

}  // namespace impasto
