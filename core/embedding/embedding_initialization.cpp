#include "embedding/embedding_initialization.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace impasto {

namespace {

// The field as the march sees it, recording every sample along the ray.
class RecordingField final : public CanvasField {
 public:
  RecordingField(const CanvasField& field, const ViewRay& ray, std::vector<RaySample>* samples)
      : field_(field), ray_(ray), samples_(samples) {}
  FieldSample sample(const Vec3& x) const override {
    const FieldSample s = field_.sample(x);
    samples_->push_back({glm::dot(x - ray_.origin, ray_.direction), s.value,
                         glm::dot(s.gradient, ray_.direction)});
    return s;
  }
  double lipschitz_bound() const override { return field_.lipschitz_bound(); }
  double level_set_clearance(const Vec3& x, double value, double level) const override {
    return field_.level_set_clearance(x, value, level);
  }

 private:
  const CanvasField& field_;
  const ViewRay& ray_;
  std::vector<RaySample>* samples_;
};

}  // namespace

LevelTrace trace_to_level(const CanvasField& field, const ViewRay& ray, double level,
                          const TraceSettings& settings) {
  LevelTrace trace;
  const RecordingField recording(field, ray, &trace.samples);
  const LevelSetMarch march = march_to_level(recording, ray.origin, ray.direction, level,
                                             ray.t_near, ray.t_far, settings.tolerance,
                                             settings.max_steps);
  trace.hit = march.hit;
  trace.t = march.t;
  trace.closest_t = march.closest_t;
  trace.closest_distance = march.closest_distance;
  trace.queries = march.queries;
  return trace;
}

namespace {

// The parts of [ray.t_near, ray.t_far] that no ball of `neighbours`' clear_balls covers, in
// order, into *gaps. Adds to *useful the balls that extend the covered part in a sweep along
// the ray (a cover of what is covered).
void uncovered_gaps(const ViewRay& ray, const std::vector<const LevelTrace*>& neighbours,
                    std::vector<std::pair<double, double>>* gaps, std::vector<ClearBall>* useful) {
  struct Chord {
    double start, end;
    const ClearBall* ball;
    bool operator<(const Chord& o) const { return start < o.start; }
  };
  thread_local std::vector<Chord> covered;  // scratch: no allocation per ray
  covered.clear();
  for (const LevelTrace* n : neighbours)
    for (const ClearBall& b : n->clear_balls) {
      const Vec3 offset = b.centre - ray.origin;
      const double along = glm::dot(offset, ray.direction);
      const Vec3 across = offset - along * ray.direction;
      const double half_chord_squared = b.radius * b.radius - glm::dot(across, across);
      if (!(half_chord_squared > 0.0)) continue;
      const double half_chord = std::sqrt(half_chord_squared);
      if (along + half_chord <= ray.t_near || along - half_chord >= ray.t_far) continue;
      covered.push_back({along - half_chord, along + half_chord, &b});
    }
  std::sort(covered.begin(), covered.end());
  gaps->clear();
  double t = ray.t_near;
  for (size_t c = 0; c < covered.size() && t < ray.t_far;) {
    if (covered[c].start > t) {
      gaps->emplace_back(t, std::min(covered[c].start, ray.t_far));
      t = covered[c].start;
    }
    // Of the chords starting by t, the one reaching farthest.
    size_t best = c;
    for (; c < covered.size() && covered[c].start <= t; ++c)
      if (covered[c].end > covered[best].end) best = c;
    if (covered[best].end > t) {
      t = covered[best].end;
      useful->push_back(*covered[best].ball);
    }
  }
  if (t < ray.t_far) gaps->emplace_back(t, ray.t_far);
}

// The closest approach of a ray that misses, from the previous ray's (whose samples include
// two near its closest approach): a sample at the previous closest_t, then one Newton step on
// the slope there with the previous ray's curvature (the slopes' secant of its two samples
// nearest its closest approach), at least a tenth of the distance to the level away so that
// the two samples give this ray's curvature in turn. Two queries.
void closest_approach_near(const CanvasField& recording, const ViewRay& ray, double level,
                           const LevelTrace& previous, LevelTrace* trace) {
  const auto take = [&](double t) {
    const FieldSample s = recording.sample(ray.at(t));
    ++trace->queries;
    if (std::abs(s.value - level) < trace->closest_distance)
      trace->closest_distance = std::abs(s.value - level), trace->closest_t = t;
    return glm::dot(s.gradient, ray.direction);
  };
  const double t0 = std::clamp(previous.closest_t, ray.t_near, ray.t_far);
  const double slope = take(t0);
  // The previous ray's two samples nearest its closest_t.
  const std::vector<RaySample>& p = previous.samples;
  const RaySample* a = nullptr;
  const RaySample* b = nullptr;
  for (const RaySample& s : p) {
    const double d = std::abs(s.t - previous.closest_t);
    if (!a || d < std::abs(a->t - previous.closest_t)) b = a, a = &s;
    else if (!b || d < std::abs(b->t - previous.closest_t)) b = &s;
  }
  double step = 0.0;
  if (a && b && a->t != b->t) {
    const double curvature = (a->slope - b->slope) / (a->t - b->t);
    if (curvature > 0.0) step = -slope / curvature;
  }
  const double least = 0.1 * std::max(trace->closest_distance, 1e-9 * (1.0 + std::abs(t0)));
  if (!(std::abs(step) >= least)) step = slope > 0.0 ? -least : least;
  const double t1 = std::clamp(t0 + step, ray.t_near, ray.t_far);
  if (t1 != t0) take(t1);
}

}  // namespace

LevelTrace trace_to_level_near(const CanvasField& field, const ViewRay& ray, double level,
                               const TraceSettings& settings,
                               const std::vector<const LevelTrace*>& neighbours) {
  LevelTrace trace;
  trace.samples.reserve(8);
  trace.clear_balls.reserve(16);
  const RecordingField recording(field, ray, &trace.samples);
  trace.closest_distance = INFINITY;
  trace.t = trace.closest_t = ray.t_near;
  thread_local std::vector<std::pair<double, double>> gaps;  // scratch
  uncovered_gaps(ray, neighbours, &gaps, &trace.clear_balls);
  for (const auto& [start, end] : gaps) {
    if (trace.queries >= settings.max_steps) break;
    const LevelSetMarch march = march_to_level(recording, ray.origin, ray.direction, level,
                                               start, end, settings.tolerance,
                                               settings.max_steps - trace.queries);
    trace.queries += march.queries;
    if (march.queries > 0 && march.closest_distance < trace.closest_distance)
      trace.closest_distance = march.closest_distance, trace.closest_t = march.closest_t;
    if (march.hit) {
      trace.hit = true;
      trace.t = march.t;
      break;
    }
  }
  if (trace.queries == 0) closest_approach_near(recording, ray, level, *neighbours.front(), &trace);
  if (!trace.hit) trace.t = trace.closest_t;
  if (!std::isfinite(trace.closest_distance)) trace.closest_distance = 0.0;
  // This ray's own samples' balls join those that covered it; shrunk by 1e-9 so that a ball
  // touching the level set leaves a gap.
  for (const RaySample& s : trace.samples) {
    const Vec3 x = ray.at(s.t);
    const double radius = (1.0 - 1e-9) * field.level_set_clearance(x, s.value, level);
    if (radius > 0.0 && std::isfinite(radius)) trace.clear_balls.push_back({x, radius});
  }
  return trace;
}

std::vector<LevelTrace> trace_rays_to_level(const CanvasField& field,
                                            const std::vector<ViewRay>& rays, double level,
                                            const TraceSettings& settings) {
  std::vector<LevelTrace> traces;
  traces.reserve(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) {
    std::vector<const LevelTrace*> previous;
    if (i > 0) previous.push_back(&traces[i - 1]);
    traces.push_back(trace_to_level_near(field, rays[i], level, settings, previous));
  }
  return traces;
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
