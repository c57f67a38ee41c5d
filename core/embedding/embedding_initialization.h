#pragma once
// Initial depths for the embedding (thesis §3.3.5): sphere tracing to the target level set,
// and the rules that give depths to the points whose rays miss it (off its silhouette).
#include "canvas/canvas_field.h"
#include "embedding/ray_field_model.h"
#include "embedding/view_ray.h"

#include <vector>

namespace impasto {

// A ball that the level set does not enter (sphere tracing's step around a sample).
struct ClearBall {
  Vec3 centre;    // world space
  double radius;  // scene units
};

// Where a ray met the level set, or how close it came.
struct LevelTrace {
  bool hit = false;         // the ray reached the level set within its [t_near, t_far]
  double t = 0.0;           // first t on the level set (hit), else closest_t
  double closest_t = 0.0;   // t where |f - level| was smallest along the march
  double closest_distance = 0.0;  // that smallest |f - level|, field units
  int queries = 0;          // field evaluations made
  std::vector<RaySample> samples;  // those evaluations (t, f, ∇f · d), in the march's order
  // trace_to_level_near: the balls around this ray's samples and those of its neighbours that
  // covered parts of it, for the traces of rays next to it. Empty from trace_to_level.
  std::vector<ClearBall> clear_balls;
};

struct TraceSettings {
  double tolerance = 1e-6;  // |f - level| counted as on the level set, field units
  // Field evaluations before the ray counts as a miss. Hits take a few (the Newton finish of
  // march_to_level); rays passing just outside the silhouette crawl past it and are counted
  // as misses, which get their neighbours' depths (§3.3.5).
  int max_steps = 96;
};

// march_to_level (canvas_field.h: sphere tracing from ray.t_near with a Newton finish) until
// |f - level| <= tolerance or t passes ray.t_far. Also records the
// closest approach, which the hair and feather tools take as "the closest approximation" of
// an end point whose ray misses its level (§3.3.5).
LevelTrace trace_to_level(const CanvasField& field, const ViewRay& ray, double level,
                          const TraceSettings& settings);

// trace_to_level for the consecutive rays of a stroke, each ray skipping what the samples of
// the rays before it already rule out. A sample at x with field value v clears the ball of
// radius field.level_set_clearance(x, v, level) around x of the level set (the radius sphere
// tracing steps by); where such balls cover an interval of the next ray, that interval cannot
// hold its first crossing, and the march runs only over the uncovered gaps, in order, stopping
// at the first hit (so the hit is the first crossing, as trace_to_level's). Neighbouring rays
// of a stroke are pixels apart, so a ray off the silhouette is mostly covered by its
// predecessors' large balls (sphere tracing a miss out to t_far costs 15-60 queries), and a
// hit's approach too. A ray covered over all of [t_near, t_far] misses: its closest approach
// is sampled once, at the closest-approach depth of the ray before it. closest_t and
// closest_distance of a miss therefore describe the samples made on the uncovered gaps only.
// `rays` in stroke order; returns one trace per ray.
std::vector<LevelTrace> trace_rays_to_level(const CanvasField& field,
                                            const std::vector<ViewRay>& rays, double level,
                                            const TraceSettings& settings);

// One ray of trace_rays_to_level: traced over what the clear_balls of `neighbours` (traces
// of nearby rays, made by this function; may be empty) leave uncovered. A ray covered all
// along samples its closest approach near the first neighbour's (which must then exist).
LevelTrace trace_to_level_near(const CanvasField& field, const ViewRay& ray, double level,
                               const TraceSettings& settings,
                               const std::vector<const LevelTrace*>& neighbours);

// Depths for every point of a stroke from its traces (§3.3.5): a hit keeps its t; a run of
// consecutive misses next to hits at both ends gets the hits' t interpolated linearly in
// `arc` (any increasing parameter along the stroke, e.g. 2D arc length); a run next to one
// hit copies that hit's t; when every point misses, all take the smallest closest-approach t
// of any point. This last rule reads "the smallest t-value encountered during ray marching"
// as the smallest of the points' closest-approach depths: the first t of every march is the
// same near-plane depth, which would place the stroke on the near plane.
// `traces` and `arc` have one entry per point (at least one).
std::vector<double> fill_missed_depths(const std::vector<LevelTrace>& traces,
                                       const std::vector<double>& arc);

}  // namespace impasto
