#include "motion/coverage_composite.h"

#include <algorithm>

namespace impasto {

CoveragePixel composite_coverage(std::vector<CoverageFragment>& fragments, double empty_depth) {
  // A pixel has a few fragments: a stable insertion sort needs no temporary buffer.
  if (fragments.size() <= 32) {
    for (size_t i = 1; i < fragments.size(); ++i) {
      const CoverageFragment f = fragments[i];
      size_t j = i;
      for (; j > 0 && f.depth < fragments[j - 1].depth; --j) fragments[j] = fragments[j - 1];
      fragments[j] = f;
    }
  } else {
    std::stable_sort(fragments.begin(), fragments.end(),
                     [](const CoverageFragment& a, const CoverageFragment& b) {
                       return a.depth < b.depth;
                     });
  }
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
