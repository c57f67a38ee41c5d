#pragma once
// Sample times for a time aggregate object (thesis §5.3.1): uniform, or adaptive by the
// maximum nonlinearity of the vertex paths between adjacent samples (Eq. 5.1).
#include "base/vec.h"

#include <functional>
#include <vector>

namespace impasto {

// `count` times spread evenly over [time_begin, time_end], both included. Throws
// std::invalid_argument when count < 2 or the range is empty or not finite.
std::vector<double> uniform_sample_times(double time_begin, double time_end, int count);

struct AdaptiveSamplingSettings {
  int initial_count = 16;               // uniform samples to start from (>= 3)
  double coarsen_threshold_rad = 0.01;  // remove t_i while alpha_i is below this
  double refine_threshold_rad = 0.1;    // refine around t_i while alpha_i exceeds this
  int max_samples = 200;                // cap on the number of samples (>= initial_count)
  std::vector<int> vertex_subset;       // vertices considered in Eq. 5.1; empty = all
};

// Eq. 5.1: alpha_i = max_j angle(v_j(t_{i-1}), v_j(t_i), v_j(t_{i+1})), the angle between the
// segments AB and BC (0 for a straight path; vertices that do not move on either side count 0).
// positions_before/at/after: the vertex positions at the three times (same size).
double path_nonlinearity(const std::vector<Vec3>& positions_before,
                         const std::vector<Vec3>& positions_at,
                         const std::vector<Vec3>& positions_after,
                         const std::vector<int>& vertex_subset);

// Adaptive sample times over [time_begin, time_end] (§5.3.1): starting from uniform samples,
// removes interior samples (smallest alpha first) while alpha_i < coarsen threshold, then
// repeatedly takes the sample with the largest alpha_i and, while it exceeds the refine
// threshold, inserts the midpoints (t_{i-1}+t_i)/2 and (t_i+t_{i+1})/2, until max_samples is
// reached. positions_at(t) returns the mesh's vertex positions at time t (always the same
// count). The end times are always kept. Throws std::invalid_argument on bad settings or a
// callback whose vertex count changes.
std::vector<double> adaptive_sample_times(
    const std::function<std::vector<Vec3>(double)>& positions_at, double time_begin,
    double time_end, const AdaptiveSamplingSettings& settings);

}  // namespace impasto
