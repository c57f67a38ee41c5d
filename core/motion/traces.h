#pragma once
// Traces (thesis §5.3.3–5.3.4): the path a pixel's view ray leaves on a moving surface,
// reconstructed from the ray's TAO hits, connected, and resampled at a scene-wide time step
// into trace fragments for the effect programs.
#include "base/vec.h"
#include "motion/tao_intersector.h"
#include "motion/time_aggregate_object.h"

#include <cstdint>
#include <limits>
#include <vector>

namespace impasto {

// One straight piece of a trace inside one time volume element (TVE): triangle `triangle`
// swept from sample `interval` to interval + 1. Its end points are a consecutive entry / exit
// pair of the ray with the TVE, ordered so that time0 <= time1; depth and barycentric
// coordinates (weights of the triangle's corners) vary linearly in between.
struct TraceSegment {
  int triangle = 0;
  int interval = 0;
  int component = 0;  // connected component of the object's traces along this ray
  double time0 = 0.0, time1 = 0.0;
  double depth0 = 0.0, depth1 = 0.0;
  Vec3 barycentric0{0.0}, barycentric1{0.0};
  // The end points' indices in the hits given to build_trace_segments (time0's, time1's). The
  // neighbouring segments of a trace end at the same hits.
  int hit0 = -1, hit1 = -1;
};

// §5.3.3: assigns every hit of the ray origin + distance * direction to the TVEs whose
// boundary it lies on (a triangle hit at sample i to TVEs i-1 and i, a patch hit to the TVEs of
// the edge's triangles). A TVE with an entry and an exit at distinct distances, the usual
// case, gives the segment between them. Of a TVE's other hits, duplicates are removed (one
// point reported by several primitives of the TVE's boundary, as on shared edges: same
// distance and time within 1e-9 relative), and consecutive hits in time make a segment where
// the ray meets the moving triangle at their middle instant; a lone hit (the ray grazed the
// boundary) gives none. Segments that share a hit (adjacent TVEs) belong to the same connected
// component; components are numbered from 0. `hits` are those of one ray, in any order
// (intersect_all sorts them by distance; intersect_packet unsorted may repeat one): the
// segments do not depend on it. A TVE that a hit marks as facing away (TaoHit::back_facing,
// for rays that skip back faces) is given no segment.
std::vector<TraceSegment> build_trace_segments(const TimeAggregateObject& tao,
                                               const std::vector<TaoHit>& hits,
                                               const Vec3& origin, const Vec3& direction);
// The same, written to `segments` (replacing what it held), so that a caller tracing many
// rays reuses its storage.
void build_trace_segments(const TimeAggregateObject& tao, const std::vector<TaoHit>& hits,
                          const Vec3& origin, const Vec3& direction,
                          std::vector<TraceSegment>& segments);

// Surface properties at one point of a trace.
struct TracePoint {
  double time = 0.0;      // animation time
  double depth = 0.0;     // ray parameter (view depth)
  Vec3 position{0.0};     // world position on the ray
  Vec3 normal{0.0, 0.0, 1.0};  // unit, interpolated from the vertex normals at this time
  Vec2 uv{0.0};
  Vec3 motion{0.0};       // motion vector, world units per time unit, continuous in time
                          // (TimeAggregateObject::motion_vector interpolated)
  Vec3 reference{0.0};    // the same surface point in the TAO's reference configuration
};

// A trace fragment (§5.3.4): the part of a segment within one cell [k dt, (k+1) dt) of the
// scene-wide time grid. left / right are its end points (left.time <= right.time), center the
// point at the middle time. Occluded fragments are kept and flagged.
struct TraceFragment {
  TracePoint left, right, center;
  int object = 0;     // index of the object (TAO) in the scene
  int component = 0;  // trace component within the object
  int triangle = 0;
  int segment = 0;      // index of its segment in the list given to resample_trace_segments
  bool visible = true;  // nearest surface of all objects along the ray at center.time
};

// A run of fragments (one object's, in a ray's list), without copying them.
struct FragmentSpan {
  const TraceFragment* first = nullptr;
  const TraceFragment* last = nullptr;  // one past the end
  const TraceFragment* begin() const { return first; }
  const TraceFragment* end() const { return last; }
  size_t size() const { return size_t(last - first); }
  FragmentSpan() = default;
  FragmentSpan(const TraceFragment* b, const TraceFragment* e) : first(b), last(e) {}
  FragmentSpan(const std::vector<TraceFragment>& all)  // NOLINT: implicit on purpose
      : first(all.data()), last(all.data() + all.size()) {}
};

// The times and depths of a trace fragment, without surface properties: what resampling and
// visibility need (a TraceFragment holds them in left, right and center).
struct FragmentTimes {
  double time0 = 0.0, time1 = 0.0, center_time = 0.0;    // left, right, center times
  double depth0 = 0.0, depth1 = 0.0, center_depth = 0.0;  // and depths there
  double cell = 0.0;  // k of the time cell [k dt, (k+1) dt) it was cut from
  int object = 0;
  int segment = 0;  // index of its segment in the list given to resample_trace_times
  bool visible = true;
};

// A set of cells [k dt, (k+1) dt) of the time grid: cell k belongs to it when
// first_cell <= k < first_cell + size and keep[k - first_cell] != 0.
struct TimeCellSet {
  double first_cell = 0.0;
  const uint8_t* keep = nullptr;
  size_t size = 0;
  bool contains(double cell) const {
    const double i = cell - first_cell;
    return i >= 0.0 && i < double(size) && keep[size_t(i)] != 0;
  }
};

// How a segment [time0, time1] (time0 < time1) is cut at the multiples of the step dt
// (§5.3.4): into one piece per cell k = first ... last of the grid of cells [k dt, (k+1) dt),
// piece k being [k == first ? time0 : k dt, k == last ? time1 : (k+1) dt]. A piece shorter
// than 1e-9 dt at either end is joined to its neighbour rather than made a fragment of its own:
// a TAO sampled at the grid's own spacing has its sample times on the cuts, and their rounding
// against k dt would otherwise leave a sliver of rounding error at the end of every segment.
struct SegmentCells {
  double first = 0.0, last = -1.0;  // cells k (integers)
  double time0 = 0.0, time1 = 0.0, time_step = 1.0;
  double piece_begin(double cell) const { return cell == first ? time0 : cell * time_step; }
  double piece_end(double cell) const { return cell == last ? time1 : (cell + 1.0) * time_step; }
};
SegmentCells segment_cells(double time0, double time1, double time_step);

// §5.3.4 on times only: what resample_trace_segments computes, as FragmentTimes appended to
// `fragments` (same parameters, same fragments in the same order). With `cells`, only the
// fragments of those cells are produced (the others are left out, the kept ones unchanged).
void resample_trace_times(const std::vector<TraceSegment>& segments, double time_step, int object,
                          std::vector<FragmentTimes>& fragments,
                          double needed_begin = -std::numeric_limits<double>::infinity(),
                          double needed_end = std::numeric_limits<double>::infinity(),
                          const TimeCellSet* cells = nullptr);

// Sets `visible` as mark_visible_fragments does, the time cells being the fragments' `cell`.
// `candidates`, if given, holds one byte per fragment: only those with a nonzero byte get
// their visibility computed (the others, which no effect will read, stay visible = true);
// every fragment may still hide a candidate.
void mark_visible_times(std::vector<FragmentTimes>& fragments,
                        const uint8_t* candidates = nullptr);

// The surface properties a reader of trace points may skip: time, depth, position, normal and
// uv are always computed; the others only when asked for (an effect program that reads none
// of them needs only the cheap part of each point). Computed fields are the same, bit for bit,
// whatever else is asked for.
enum TraceField : unsigned {
  kTraceMotion = 1,     // TracePoint::motion (else zero)
  kTraceReference = 2,  // TracePoint::reference (else zero)
  kTraceCenter = 4,     // TraceFragment::center (else only its time and depth are set)
  kAllTraceFields = 7,
};

// The full fragment of `times` (whose segment is `segment`): the end points' surface
// properties from evaluate_segment, the center interpolated, as resample_trace_segments with
// evaluate = true gives it. With evaluate = false only times and depths are set.
TraceFragment make_trace_fragment(const TimeAggregateObject& tao, const TraceSegment& segment,
                                  const FragmentTimes& times, const Vec3& origin,
                                  const Vec3& direction, bool evaluate = true);
// The same, written to `fragment`, with only `fields` (TraceField bits) of its points computed.
// `left` and `right`, if not null, are the trace points at times.time0 and times.time1 already
// computed (with these fields), copied instead of evaluated again: the right end of the previous
// fragment of the same segment, or the point of a hit that ends the segment, which the
// neighbouring segment ends at too.
void make_trace_fragment(const TimeAggregateObject& tao, const TraceSegment& segment,
                         const FragmentTimes& times, const Vec3& origin, const Vec3& direction,
                         bool evaluate, unsigned fields, const TracePoint* left,
                         const TracePoint* right, TraceFragment& fragment);

// Linear interpolation of a fragment's end points at `time` (clamped to the fragment); the
// normal is renormalised. The thesis's INTERPOLATE.
TracePoint interpolate(const TraceFragment& fragment, double time);

// The trace point of `segment` at `time` in [time0, time1], for the ray origin + depth * direction;
// `fields` (TraceField bits) says which optional properties to compute.
TracePoint evaluate_segment(const TimeAggregateObject& tao, const TraceSegment& segment,
                            double time, const Vec3& origin, const Vec3& direction,
                            unsigned fields = kAllTraceFields);
// The same, written to `point` (every member).
void evaluate_segment(const TimeAggregateObject& tao, const TraceSegment& segment, double time,
                      const Vec3& origin, const Vec3& direction, unsigned fields,
                      TracePoint& point);

// §5.3.4: cuts every segment at the multiples of `time_step` (> 0; segment_cells) and appends
// one fragment per piece to `fragments`, tagged with `object`. A segment of zero duration gives
// one fragment. Only the cells [k dt, (k+1) dt) that overlap [needed_begin, needed_end] are
// produced (the times some effect of the scene reads). With evaluate = false only the times
// and depths of the fragments' points are set (enough for mark_visible_fragments);
// evaluate_fragment fills in the rest for the fragments an effect will read.
void resample_trace_segments(const TimeAggregateObject& tao,
                             const std::vector<TraceSegment>& segments, const Vec3& origin,
                             const Vec3& direction, double time_step, int object,
                             std::vector<TraceFragment>& fragments,
                             double needed_begin = -std::numeric_limits<double>::infinity(),
                             double needed_end = std::numeric_limits<double>::infinity(),
                             bool evaluate = true);

// Fills in the surface properties of a fragment made with evaluate = false; `segment` is the
// fragment's segment (segments[fragment.segment]).
void evaluate_fragment(const TimeAggregateObject& tao, const TraceSegment& segment,
                       const Vec3& origin, const Vec3& direction, TraceFragment& fragment);

// Sets `visible` on the fragments of one ray (all objects): a fragment is occluded when another
// fragment of the same time cell (the cell of its center time) covers its center time at a
// smaller depth.
void mark_visible_fragments(std::vector<TraceFragment>& fragments, double time_step);

}  // namespace impasto
