#pragma once
// The smoothness measure shared by the embedding tests and the embedding_tools benchmark.
#include "base/vec.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace impasto::test {

// The largest turning angle (radians) between consecutive segments of a stroke.
inline double largest_turn(const std::vector<Vec3>& p) {
  double worst = 0.0;
  for (size_t k = 0; k + 2 < p.size(); ++k) {
    const Vec3 a = p[k + 1] - p[k], b = p[k + 2] - p[k + 1];
    const double c = glm::dot(a, b) / (glm::length(a) * glm::length(b));
    worst = std::max(worst, std::acos(std::clamp(c, -1.0, 1.0)));
  }
  return worst;
}

}  // namespace impasto::test
