#include "motion/adaptive_sampling.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace impasto {

std::vector<double> uniform_sample_times(double time_begin, double time_end, int count) {
  if (count < 2) throw std::invalid_argument("a TAO needs at least 2 sample times");
  if (!std::isfinite(time_begin) || !std::isfinite(time_end) || !(time_end > time_begin))
    throw std::invalid_argument("sample time range must be finite and of positive length");
  std::vector<double> times(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i)
    times[size_t(i)] = time_begin + (time_end - time_begin) * double(i) / double(count - 1);
  times.back() = time_end;
  return times;
}

double path_nonlinearity(const std::vector<Vec3>& before, const std::vector<Vec3>& at,
                         const std::vector<Vec3>& after, const std::vector<int>& vertex_subset) {
  double alpha = 0.0;
  const auto angle_at = [&](size_t j) {
    const Vec3 ab = at[j] - before[j], bc = after[j] - at[j];
    const double la = glm::length(ab), lb = glm::length(bc);
    if (!(la > 0.0) || !(lb > 0.0)) return 0.0;
    // atan2 of |cross| and dot is accurate for small and large angles alike.
    return std::atan2(glm::length(glm::cross(ab, bc)), glm::dot(ab, bc));
  };
  if (vertex_subset.empty()) {
    for (size_t j = 0; j < at.size(); ++j) alpha = std::max(alpha, angle_at(j));
  } else {
    for (int j : vertex_subset) alpha = std::max(alpha, angle_at(size_t(j)));
  }
  return alpha;
}

std::vector<double> adaptive_sample_times(
    const std::function<std::vector<Vec3>(double)>& positions_at, double time_begin,
    double time_end, const AdaptiveSamplingSettings& settings) {
  if (settings.initial_count < 3)
    throw std::invalid_argument("adaptive sampling needs at least 3 initial samples");
  if (settings.max_samples < settings.initial_count)
    throw std::invalid_argument("adaptive sampling's max_samples is below initial_count");
  if (!(settings.coarsen_threshold_rad >= 0.0) ||
      !(settings.refine_threshold_rad >= settings.coarsen_threshold_rad))
    throw std::invalid_argument("adaptive sampling needs 0 <= coarsen <= refine threshold");
  std::vector<double> times = uniform_sample_times(time_begin, time_end, settings.initial_count);

  std::map<double, std::vector<Vec3>> cache;
  size_t vertex_count = 0;
  const auto positions = [&](double t) -> const std::vector<Vec3>& {
    auto it = cache.find(t);
    if (it == cache.end()) {
      std::vector<Vec3> p = positions_at(t);
      if (cache.empty()) vertex_count = p.size();
      if (p.size() != vertex_count)
        throw std::invalid_argument("positions_at returned a different vertex count at t = " +
                                    std::to_string(t));
      for (int j : settings.vertex_subset)
        if (j < 0 || size_t(j) >= vertex_count)
          throw std::invalid_argument("adaptive sampling vertex subset index out of range");
      it = cache.emplace(t, std::move(p)).first;
    }
    return it->second;
  };
  const auto alpha = [&](size_t i) {
    return path_nonlinearity(positions(times[i - 1]), positions(times[i]), positions(times[i + 1]),
                             settings.vertex_subset);
  };

  // Coarsening: remove the straightest interior sample while it is below the threshold.
  while (times.size() > 2) {
    size_t best = 0;
    double best_alpha = settings.coarsen_threshold_rad;
    for (size_t i = 1; i + 1 < times.size(); ++i) {
      const double a = alpha(i);
      if (a < best_alpha) best = i, best_alpha = a;
    }
    if (best == 0) break;
    times.erase(times.begin() + long(best));
  }
  // Refinement: split around the most nonlinear sample until the cap is reached.
  while (int(times.size()) + 2 <= settings.max_samples && times.size() > 2) {
    size_t best = 0;
    double best_alpha = settings.refine_threshold_rad;
    for (size_t i = 1; i + 1 < times.size(); ++i) {
      const double a = alpha(i);
      if (a > best_alpha) best = i, best_alpha = a;
    }
    if (best == 0) break;
    const double left = 0.5 * (times[best - 1] + times[best]);
    const double right = 0.5 * (times[best] + times[best + 1]);
    if (!(left > times[best - 1]) || !(right < times[best + 1])) break;  // no room left
    times.insert(times.begin() + long(best) + 1, right);
    times.insert(times.begin() + long(best), left);
  }
  return times;
}

}  // namespace impasto
