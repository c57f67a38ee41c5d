#pragma once
// Stroke refinement and inner-silhouette splitting of thesis §3.3.6, for the level set tool:
// 2D points are inserted by 4-point interpolatory subdivision (Dubuc 1986, Dyn et al. 1987)
// and traced like the painted ones until every segment is at most twice the shortest in 3D;
// a segment whose split leaves one sub-segment shorter than `silhouette_ratio` of it bridges an
// occluding contour, and the stroke is cut there.
#include "base/camera.h"
#include "embedding/embedding_initialization.h"

#include <vector>

namespace impasto {

// One point of a stroke being embedded: where it was painted, its ray and its trace.
struct StrokeSample {
  Vec2 pixel;        // on the painted 2D stroke (or on its subdivision curve), frame pixels
  double pressure;   // in [0, 1], interpolated for inserted points
  ViewRay ray;
  LevelTrace trace;
};

struct RefinementSettings {
  // Segments up to 2 * max(shortest, floor) stay as they are, where floor is the 3D length of
  // `min_segment_px` pixels parallel to the image plane at the segment's depth: without it a
  // pair of nearly coincident painted points would force every other segment down to their
  // spacing. Pixels.
  double min_segment_px = 2.0;
  double silhouette_ratio = 0.1;  // shorter sub-segment / original below this: inner silhouette
  double min_split_px = 1e-3;     // segments shorter than this on screen are never split, pixels
  int max_points_factor = 8;      // at most this many points per painted point (plus 64)
  int max_passes = 40;            // refinement sweeps per stroke piece
};

// The 4-point interpolatory subdivision point between b and c with neighbours a and d: the
// cubic through a, b, c, d parameterised by chord length, at the middle parameter of b-c.
// For equal spacing this is the classical (-a + 9b + 9c - d) / 16; for the uneven spacing that
// refinement creates it does not overshoot c (the classical weights do). Falls back to the
// midpoint of b and c where the cubic's point does not project inside b-c.
Vec2 four_point_midpoint(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);

// Refines `samples` (traced to `level`, in painting order, at least one) and cuts it at inner
// silhouettes. Returns the pieces in order along the stroke; each piece starts where the
// previous one ended on screen. Adds the field queries it makes to *queries.
std::vector<std::vector<StrokeSample>> refine_stroke(const CanvasField& field,
                                                     const Camera& camera,
                                                     std::vector<StrokeSample> samples,
                                                     double level, const TraceSettings& trace,
                                                     const RefinementSettings& settings,
                                                     long* queries);

// The depths of `samples` after the fill rules of §3.3.5, the arc parameter being 2D arc
// length.
std::vector<double> initial_depths(const std::vector<StrokeSample>& samples);

}  // namespace impasto
