#pragma once
// Applying a layer's key weights (configuration-space and temporal, one weight per value slot)
// to its keyed values: the rest-pose positions of all its points, and its opacity (§4.4).
// One weight vector serves every value of the layer, as the interpolation is linear in them.
#include "animation/skinning.h"

#include <Eigen/Core>

#include <vector>

namespace impasto {

// out[p] = Σ_k weights[k] · slots[k][p] for p < n: the layer's rest positions at one
// configuration. slots: one array of n positions per value slot (weights.size() of them).
// Slots whose weight is 0 are not read. Multithreaded. Throws std::invalid_argument on a size
// mismatch or a non-finite weight.
void blend_keyed_points(const Eigen::VectorXd& weights, const std::vector<const Vec3f*>& slots,
                        size_t n, Vec3f* out);

// The fused frame path: posed[p] = M_p (Σ_k weights[k] slots[k][p]) with M_p of Eq. 4.1 from
// the point's binding (made once, at rest, on the layer's unkeyed positions) and the pose's
// vertex transforms, blended in single precision. Each point is read and written once. Same
// errors as blend_keyed_points
// and skin_points; n = binding.point_count().
void pose_keyed_points(const Eigen::VectorXd& weights, const std::vector<const Vec3f*>& slots,
                       const SkinBinding& binding, const std::vector<Affine3>& transforms,
                       Vec3f* posed);

// The layer opacity Σ_k weights[k] · opacity[k], clamped to [0, 1] (weights can be slightly
// negative near keys, §4.4.3). Throws std::invalid_argument on a size mismatch.
double keyed_opacity(const Eigen::VectorXd& weights, const std::vector<double>& opacity);

}  // namespace impasto
