#include "motion/coverage_composite.h"

#include <algorithm>

namespace impasto {

CoveragePixel composite_coverage(std::vector<CoverageFragment>& fragments, double empty_depth) {
  std::stable_sort(fragments.begin(), fragments.end(),
                   [](const CoverageFragment& a, const CoverageFragment& b) {
                     return a.depth < b.depth;
                   });
  CoveragePixel pixel{Vec4f(0.0f), empty_depth};
  double accumulated = 0.0;
  Vec3 color(0.0);
  for (const CoverageFragment& f : fragments) {
    if (!(f.coverage > 0.0f)) continue;
    if (accumulated == 0.0) pixel.depth = f.depth;
    const double coverage = std::min(double(f.coverage), 1.0 - accumulated);
    color += coverage * Vec3(f.color);
    accumulated += coverage;
    if (accumulated >= 1.0) break;
  }
  pixel.rgba = Vec4f(Vec3f(color), float(accumulated));
  return pixel;
}

}  // namespace impasto
