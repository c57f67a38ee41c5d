#include "embedding/embedding_initialization.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace impasto {

LevelTrace trace_to_level(const CanvasField& field, const ViewRay& ray, double level,
                          const TraceSettings& settings) {
  LevelTrace trace;
  trace.closest_t = ray.t_near;
  trace.closest_distance = INFINITY;
  double t = ray.t_near;
  for (int step = 0; step < settings.max_steps && t <= ray.t_far; ++step) {
    const Vec3 x = ray.at(t);
    const double value = field.value(x);
    const double distance = std::abs(value - level);
    ++trace.queries;
    if (!std::isfinite(distance)) break;
    if (distance < trace.closest_distance) trace.closest_distance = distance, trace.closest_t = t;
    if (distance <= settings.tolerance) {
      trace.hit = true;
      trace.t = t;
      return trace;
    }
    // A ball around the point that the level set cannot enter: |f - level| / L, or larger
    // where the field knows it is gentle (a sculpted canvas away from its sculpt strokes).
    t += field.level_set_clearance(x, value, level);
  }
  trace.t = trace.closest_t;
  return trace;
}

std::vector<double> fill_missed_depths(const std::vector<LevelTrace>& traces,
                                       const std::vector<double>& arc) {
  const int n = int(traces.size());
  if (n == 0 || arc.size() != traces.size())
    throw std::invalid_argument("fill_missed_depths: needs one arc value per trace, at least one");
  std::vector<double> t(n);
  int hits = 0;
  for (int i = 0; i < n; ++i) t[i] = traces[i].t, hits += traces[i].hit;
  if (hits == 0) {
    double smallest = traces[0].closest_t;
    for (const LevelTrace& trace : traces) smallest = std::min(smallest, trace.closest_t);
    std::fill(t.begin(), t.end(), smallest);
    return t;
  }
  for (int i = 0; i < n;) {
    if (traces[i].hit) { ++i; continue; }
    int end = i;  // the run of misses is [i, end)
    while (end < n && !traces[end].hit) ++end;
    const bool before = i > 0, after = end < n;
    for (int j = i; j < end; ++j) {
      if (before && after) {
        const double span = arc[end] - arc[i - 1];
        const double f = span > 0.0 ? (arc[j] - arc[i - 1]) / span : 0.5;
        t[j] = (1.0 - f) * t[i - 1] + f * t[end];
      } else {
        t[j] = before ? t[i - 1] : t[end];
      }
    }
    i = end;
  }
  return t;
}

}  // namespace impasto
