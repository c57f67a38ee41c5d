#include "motion/time_aggregate_object.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace impasto {

namespace {
bool finite(const Vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }
}  // namespace

TimeAggregateObject::TimeAggregateObject(std::vector<double> times,
                                         const std::vector<std::vector<Vec3>>& samples,
                                         std::vector<std::array<int, 3>> triangles,
                                         std::vector<Vec2> uvs,
                                         std::vector<Vec3> reference_positions)
    : times_(std::move(times)),
      triangles_(std::move(triangles)),
      uvs_(std::move(uvs)),
      reference_positions_(std::move(reference_positions)) {
  if (times_.size() < 2)
    throw std::invalid_argument("a time aggregate object needs at least 2 samples");
  if (samples.size() != times_.size())
    throw std::invalid_argument("TAO has " + std::to_string(times_.size()) + " times but " +
                                std::to_string(samples.size()) + " samples");
  for (size_t i = 0; i < times_.size(); ++i) {
    if (!std::isfinite(times_[i]))
      throw std::invalid_argument("TAO sample time " + std::to_string(i) + " is not finite");
    if (i > 0 && !(times_[i] > times_[i - 1]))
      throw std::invalid_argument(
          "TAO sample times must increase strictly (sample " + std::to_string(i) +
          " does not come after sample " + std::to_string(i - 1) +
          "; a zero-length time range has no motion)");
  }
  vertex_count_ = int(samples[0].size());
  if (vertex_count_ < 3) throw std::invalid_argument("TAO mesh needs at least 3 vertices");
  if (triangles_.empty()) throw std::invalid_argument("TAO mesh has no triangles");
  positions_.reserve(samples.size() * size_t(vertex_count_));
  for (size_t i = 0; i < samples.size(); ++i) {
    if (int(samples[i].size()) != vertex_count_)
      throw std::invalid_argument("TAO sample " + std::to_string(i) + " has " +
                                  std::to_string(samples[i].size()) + " vertices but sample 0 has " +
                                  std::to_string(vertex_count_) +
                                  " (the mesh topology must not change over time)");
    for (size_t j = 0; j < samples[i].size(); ++j)
      if (!finite(samples[i][j]))
        throw std::invalid_argument("TAO sample " + std::to_string(i) + ", vertex " +
                                    std::to_string(j) + " has a non-finite position");
    positions_.insert(positions_.end(), samples[i].begin(), samples[i].end());
  }
  for (size_t f = 0; f < triangles_.size(); ++f) {
    const auto& t = triangles_[f];
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= vertex_count_)
        throw std::invalid_argument("TAO triangle " + std::to_string(f) +
                                    " has a vertex index out of range");
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
      throw std::invalid_argument("TAO triangle " + std::to_string(f) + " repeats a vertex");
  }
  if (!uvs_.empty() && int(uvs_.size()) != vertex_count_)
    throw std::invalid_argument("TAO needs one uv per vertex (or none)");
  if (!reference_positions_.empty()) {
    if (int(reference_positions_.size()) != vertex_count_)
      throw std::invalid_argument("TAO needs one reference position per vertex (or none)");
    for (const Vec3& p : reference_positions_)
      if (!finite(p)) throw std::invalid_argument("TAO reference position is not finite");
  }

  // Unique edges: sort the 3 N_F directed half-edges by their undirected key.
  struct HalfEdge {
    uint64_t key;
    int triangle, corner;
  };
  std::vector<HalfEdge> half_edges;
  half_edges.reserve(triangles_.size() * 3);
  for (size_t f = 0; f < triangles_.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = triangles_[f][k], b = triangles_[f][(k + 1) % 3];
      half_edges.push_back({uint64_t(std::min(a, b)) << 32 | uint64_t(std::max(a, b)), int(f), k});
    }
  std::sort(half_edges.begin(), half_edges.end(),
            [](const HalfEdge& x, const HalfEdge& y) { return x.key < y.key; });
  triangle_edges_.assign(triangles_.size(), {0, 0, 0});
  edge_triangles_.reserve(half_edges.size());
  for (size_t h = 0; h < half_edges.size(); ++h) {
    if (h == 0 || half_edges[h].key != half_edges[h - 1].key) {
      edges_.push_back({int(half_edges[h].key >> 32), int(half_edges[h].key & 0xffffffffu)});
      edge_triangle_start_.push_back(int(edge_triangles_.size()));
    }
    triangle_edges_[size_t(half_edges[h].triangle)][size_t(half_edges[h].corner)] =
        int(edges_.size()) - 1;
    edge_triangles_.push_back(half_edges[h].triangle);
  }
  edge_triangle_start_.push_back(int(edge_triangles_.size()));

  // Per-sample vertex normals: sums of the (area-weighted) face normals.
  normals_.assign(positions_.size(), Vec3f(0.0f));
  std::vector<Vec3> sum(static_cast<size_t>(vertex_count_));
  for (int i = 0; i < sample_count(); ++i) {
    std::fill(sum.begin(), sum.end(), Vec3(0.0));
    for (const auto& t : triangles_) {
      const Vec3 n = glm::cross(position(i, t[1]) - position(i, t[0]),
                                position(i, t[2]) - position(i, t[0]));
      for (int k = 0; k < 3; ++k) sum[size_t(t[k])] += n;
    }
    for (int j = 0; j < vertex_count_; ++j) {
      const double length = glm::length(sum[size_t(j)]);
      normals_[size_t(i) * size_t(vertex_count_) + size_t(j)] =
          length > 0.0 ? Vec3f(sum[size_t(j)] / length) : Vec3f(0.0f, 0.0f, 1.0f);
    }
  }
}

int TimeAggregateObject::interval_at(double time) const {
  const auto it = std::upper_bound(times_.begin(), times_.end(), time);
  const int i = int(it - times_.begin()) - 1;
  return std::clamp(i, 0, sample_count() - 2);
}

size_t TimeAggregateObject::memory_bytes() const {
  return times_.capacity() * sizeof(double) + positions_.capacity() * sizeof(Vec3) +
         normals_.capacity() * sizeof(Vec3f) + triangles_.capacity() * sizeof(triangles_[0]) +
         uvs_.capacity() * sizeof(Vec2) + reference_positions_.capacity() * sizeof(Vec3) +
         edges_.capacity() * sizeof(edges_[0]) +
         triangle_edges_.capacity() * sizeof(triangle_edges_[0]) +
         (edge_triangle_start_.capacity() + edge_triangles_.capacity()) * sizeof(int);
}

}  // namespace impasto
