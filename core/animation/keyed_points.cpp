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
  tbb::parallel_for(tbb::blocked_range<size_t>(0, binding.point_count(), 2048), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t p = r.begin(); p != r.end(); ++p) {
      const Affine3 m = blended_motion(binding, transforms, p);  // Eq. 4.1
      posed[p] = Vec3f(m * Vec4(Vec3(blend_at(active, p)), 1.0));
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
