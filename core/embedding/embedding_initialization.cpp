#include "embedding/embedding_initialization.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace impasto {

LevelTrace trace_to_level(const CanvasField& field, const ViewRay& ray, double level,
                          const TraceSettings& settings) {
  const LevelSetMarch march = march_to_level(field, ray.origin, ray.direction, level, ray.t_near,
                                             ray.t_far, settings.tolerance, settings.max_steps);
  LevelTrace trace;
  trace.hit = march.hit;
  trace.t = march.t;
  trace.closest_t = march.closest_t;
  trace.closest_distance = march.closest_distance;
  trace.queries = march.queries;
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
