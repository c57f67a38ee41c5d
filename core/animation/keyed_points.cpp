#include "animation/keyed_points.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace impasto {

namespace {

struct ActiveSlot {
  const Vec3f* positions;
  float weight;
};

std::vector<ActiveSlot> active_slots(const Eigen::VectorXd& weights, const std::vector<const Vec3f*>& slots) {
  if (size_t(weights.size()) != slots.size())
    throw std::invalid_argument("keyed points: " + std::to_string(weights.size()) + " weights for " +
                                std::to_string(slots.size()) + " value slots");
  if (!weights.allFinite()) throw std::invalid_argument("keyed points: a weight is not finite");
  std::vector<ActiveSlot> active;
  for (size_t k = 0; k < slots.size(); ++k) {
    if (weights(Eigen::Index(k)) == 0.0) continue;
    if (slots[k] == nullptr) throw std::invalid_argument("keyed points: value slot " + std::to_string(k) + " has no positions");
    active.push_back({slots[k], float(weights(Eigen::Index(k)))});
  }
  return active;
}

// A vertex transform as three rows (A | t) in single precision, padded to one cache line: the
// frame path reads three of them per point, in the points' (random) order over the proxy.
struct alignas(64) TransformRows {
  float m[16];
};

std::vector<TransformRows> transform_rows(const std::vector<Affine3>& transforms) {
  std::vector<TransformRows> rows(transforms.size());
  for (size_t v = 0; v < transforms.size(); ++v)
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) rows[v].m[4 * r + c] = float(transforms[v][c][r]);
    }
  return rows;
}

inline Vec3f blend_at(const std::vector<ActiveSlot>& active, size_t p) {
  Vec3f sum(0.0f);
  for (const ActiveSlot& slot : active) sum += slot.weight * slot.positions[p];
  return sum;
}

}  // namespace

void blend_keyed_points(const Eigen::VectorXd& weights, const std::vector<const Vec3f*>& slots,
                        size_t n, Vec3f* out) {
  const std::vector<ActiveSlot> active = active_slots(weights, slots);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t p = r.begin(); p != r.end(); ++p) out[p] = blend_at(active, p);
  });
}

void pose_keyed_points(const Eigen::VectorXd& weights, const std::vector<const Vec3f*>& slots,
                       const SkinBinding& binding, const std::vector<Affine3>& transforms,
                       Vec3f* posed) {
  const std::vector<ActiveSlot> active = active_slots(weights, slots);
  check_skinning_inputs(binding, transforms, binding.point_count());
  const std::vector<TransformRows> rows = transform_rows(transforms);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, binding.point_count(), 2048), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t p = r.begin(); p != r.end(); ++p) {
      const std::array<int32_t, 3>& v = binding.vertex[p];
      const Vec3f& w = binding.weight[p];
      const float* a = rows[size_t(v[0])].m;
      const float* b = rows[size_t(v[1])].m;
      const float* c = rows[size_t(v[2])].m;
      float m[12];  // Eq. 4.1: M = Σ w_i M_i
      for (int i = 0; i < 12; ++i) m[i] = w.x * a[i] + w.y * b[i] + w.z * c[i];
      const Vec3f q = blend_at(active, p);
      posed[p] = Vec3f(m[0] * q.x + m[1] * q.y + m[2] * q.z + m[3], m[4] * q.x + m[5] * q.y + m[6] * q.z + m[7],
                       m[8] * q.x + m[9] * q.y + m[10] * q.z + m[11]);
    }
  });
}

double keyed_opacity(const Eigen::VectorXd& weights, const std::vector<double>& opacity) {
  if (size_t(weights.size()) != opacity.size())
    throw std::invalid_argument("keyed opacity: " + std::to_string(weights.size()) + " weights for " +
                                std::to_string(opacity.size()) + " opacities");
  double sum = 0.0;
  for (size_t k = 0; k < opacity.size(); ++k) sum += weights(Eigen::Index(k)) * opacity[k];
  return std::clamp(sum, 0.0, 1.0);
}

}  // namespace impasto
