#pragma once
// Compositing of motion-effect fragments (thesis §5.3.6): front to back, clamped additive
// coverage.
#include "base/vec.h"
#include "motion/motion_effects.h"

#include <vector>

namespace impasto {

struct CoveragePixel {
  Vec4f rgba{0.0f};  // premultiplied: sum of colour * coverage, alpha = accumulated coverage
  double depth;      // depth of the nearest fragment with coverage > 0, else `empty_depth`
};

// Sorts `fragments` by depth (stable, so equal depths keep their emission order) and
// accumulates their coverage until it reaches 1; the fragment that crosses 1 is cut back to
// reach it exactly, later ones are dropped. colour = sum of colour_k * coverage_k,
// alpha = sum of coverage_k.
CoveragePixel composite_coverage(std::vector<CoverageFragment>& fragments, double empty_depth);

}  // namespace impasto
