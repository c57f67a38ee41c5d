#include "composite/layer_opacity.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace impasto {

OpacityPasses layer_opacity_passes(const std::vector<float>& stroke_opacity) {
  std::vector<float> levels;  // the distinct non-zero opacities α_1 < ... < α_k
  for (const float opacity : stroke_opacity) {
    if (!(opacity >= 0.0f && opacity <= 1.0f))
      throw std::invalid_argument("layer opacity must lie in [0, 1], got " +
                                  std::to_string(opacity));
    if (opacity > 0.0f) levels.push_back(opacity);
  }
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  if (levels.size() > std::numeric_limits<uint16_t>::max())
    throw std::invalid_argument("more than 65535 distinct layer opacities");
  OpacityPasses passes;
  float previous = 0.0f;
  for (const float level : levels) {
    passes.weights.push_back(level - previous);
    previous = level;
  }
  // A stroke of opacity α_i is in passes 0..i-1 (those of α_1..α_i): i of them.
  passes.stroke_pass_count.reserve(stroke_opacity.size());
  for (const float opacity : stroke_opacity) {
    const auto at = std::lower_bound(levels.begin(), levels.end(), opacity);
    passes.stroke_pass_count.push_back(opacity > 0.0f ? uint16_t(at - levels.begin() + 1) : 0);
  }
  return passes;
}

}  // namespace impasto
