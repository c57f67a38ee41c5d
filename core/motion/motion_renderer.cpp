#include "motion/motion_renderer.h"

#include "composite/splat_rasterizer.h"  // kEmptyDepth
#include "motion/back_faces.h"
#include "motion/traces.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

namespace impasto {

namespace {
PixelRect checked_window(const Camera& camera, PixelRect window) {
  if (window.empty()) return {0, 0, camera.width(), camera.height()};
  if (window.x0 < 0 || window.y0 < 0 || window.x1() > camera.width() ||
      window.y1() > camera.height())
    throw std::invalid_argument("render window lies outside the camera frame");
  return window;
}

// The sample intervals of `tao` that cover the times [begin, end]; {0, -1} when none do.
std::pair<int, int> intervals_covering(const TimeAggregateObject& tao, double begin, double end) {
  if (!(end >= begin) || end < tao.time_begin() || begin > tao.time_end()) return {0, -1};
  return {tao.interval_at(std::max(begin, tao.time_begin())),
          tao.interval_at(std::min(end, tao.time_end()))};
}

// What collect_fragments reads of an active effect: its time range (effect_time_range), the
// triangles it reads (one byte per triangle, or null for all) and the bits it sets in
// RayWorkspace::readers.
struct ActiveEffect {
  double begin, end;
  const uint8_t* triangles;
  uint8_t readers;
};

// The per-thread buffers of one ray.
struct RayWorkspace {
  std::vector<std::vector<TraceSegment>> segments;  // per object
  std::vector<FragmentTimes> times;
  // Per entry of `times`: bit 0 set when an active effect reads it if it is visible, bit 1
  // when one reads it even hidden (include_occluded).
  std::vector<uint8_t> readers;
  // The active effects of all objects, object k's at [object_effects[k], object_effects[k + 1]).
  std::vector<ActiveEffect> active_effects;
  std::vector<size_t> object_effects;
  std::vector<uint8_t> cell_keep;  // the time cells some active effect reads (read_cells)
  TimeCellSet cells;
  std::vector<std::pair<double, double>> ranges;  // read_cells: the active effects' times
  // The ray's fragments are fragments[0, fragment_count); the vector only grows, so that its
  // elements are not constructed again for every ray.
  std::vector<TraceFragment> fragments;
  size_t fragment_count = 0;
  std::vector<CoverageFragment> emitted;
  // Per hit of the object being evaluated (collect_fragments): the first of its segments that
  // ends there, and the trace point there once evaluated.
  std::vector<int> hit_segment;
  std::vector<uint8_t> hit_evaluated;
  std::vector<TracePoint> hit_points;
};
}  // namespace

// What the effects need at one pixel (pixel_needs): the times [begin, end] that they read,
// per object the sample intervals covering them, and per effect (flat) whether it can emit.
struct MotionPixelNeeds {
  double begin = 0.0, end = -1.0;
  std::vector<std::pair<int, int>> intervals;
  std::vector<uint8_t> active;
  bool any() const { return end >= begin; }  // some effect can emit here
};

MotionRenderer::MotionRenderer(const Camera& camera, std::vector<MotionObject> objects,
                               const MotionRenderSettings& settings, PixelRect window)
    : camera_(camera),
      objects_(std::move(objects)),
      settings_(settings),
      grid_(checked_window(camera, window), settings.tile_size) {
  rays_per_side_ = int(std::lround(std::sqrt(double(std::max(settings.rays_per_pixel, 0)))));
  if (settings.rays_per_pixel < 1 || rays_per_side_ * rays_per_side_ != settings.rays_per_pixel)
    throw std::invalid_argument("rays per pixel must be a positive square (1, 4, 9, ...)");
  if (!(settings.trace_time_step >= 0.0) || !std::isfinite(settings.trace_time_step))
    throw std::invalid_argument("trace time step must be a finite non-negative number");
  // The default step: the smallest mean sample spacing of the TAOs. Not the smallest spacing
  // of any two samples: adaptive sampling (Eq. 5.1) packs samples tightly around a kink, and
  // the fragment count grows as 1 / dt.
  double smallest_mean_spacing = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < objects_.size(); ++k) {
    if (!objects_[k].tao)
      throw std::invalid_argument("motion object " + std::to_string(k) + " has no TAO");
    for (const MotionEffect& e : objects_[k].effects) validate_motion_effect(e, *objects_[k].tao);
    const TimeAggregateObject& tao = *objects_[k].tao;
    smallest_mean_spacing = std::min(smallest_mean_spacing, (tao.time_end() - tao.time_begin()) /
                                                                double(tao.sample_count() - 1));
  }
  time_step_ = settings.trace_time_step > 0.0 ? settings.trace_time_step
               : std::isfinite(smallest_mean_spacing) ? smallest_mean_spacing
                                                      : 1.0;
  needed_begin_ = std::numeric_limits<double>::infinity();
  needed_end_ = -needed_begin_;
  for (const MotionObject& o : objects_)
    for (const MotionEffect& e : o.effects) {
      const auto [begin, end] = effect_time_range(e);
      needed_begin_ = std::min(needed_begin_, begin);
      needed_end_ = std::max(needed_end_, end);
    }
  for (const MotionObject& o : objects_) {
    unsigned fields = 0;
    for (const MotionEffect& e : o.effects) {
      effect_ranges_.push_back(effect_time_range(e));
      fields |= effect_trace_fields(e);
    }
    object_fields_.push_back(fields);
  }
  for (const MotionObject& o : objects_) {
    bool occluded = false;
    for (const MotionEffect& e : o.effects) occluded |= e.include_occluded;
    include_occluded_.push_back(occluded);
    const TimeAggregateObject& tao = *o.tao;
    needed_intervals_.push_back(intervals_covering(tao, needed_begin_, needed_end_));
  }
  const PixelRect& w = grid_.window();
  color_ = ImageRGBA(w.width, w.height, settings.background);
  depth_ = ImageFloat(w.width, w.height, kEmptyDepth);
}

MotionRenderer::~MotionRenderer() = default;

namespace {
// One byte per triangle of `tao`: 1 where speed lines `e` may emit. Algorithm 5 measures the
// distance from a seed to a fragment's path over the reference configuration, which stays inside
// the fragment's triangle: a triangle whose reference box, padded by the line width, holds no
// seed cannot emit (run_motion_effect tests the same padded box around each fragment's path).
std::vector<uint8_t> speed_line_triangles(const TimeAggregateObject& tao, const MotionEffect& e) {
  const auto& triangles = tao.triangles();
  std::vector<uint8_t> near_seed(triangles.size(), 0);
  for (size_t f = 0; f < triangles.size(); ++f) {
    const auto& t = triangles[f];
    const Vec3 lo = glm::min(glm::min(tao.reference_position(t[0]), tao.reference_position(t[1])),
                             tao.reference_position(t[2])) - Vec3(e.line_width);
    const Vec3 hi = glm::max(glm::max(tao.reference_position(t[0]), tao.reference_position(t[1])),
                             tao.reference_position(t[2])) + Vec3(e.line_width);
    for (int v : e.seed_vertices) {
      const Vec3& seed = tao.reference_position(v);
      if (!glm::any(glm::lessThan(seed, lo)) && !glm::any(glm::greaterThan(seed, hi))) near_seed[f] = 1;
    }
  }
  return near_seed;
}

// The pixels of `window` (row-major bytes, 1 = may emit) where speed lines `e` of `tao` can emit
// a fragment. One lies on a triangle of `near_seed` (speed_line_triangles) during an interval i
// that reaches the effect's times, and the pixel's ray passes through a point E of the trace
// segment between its entry and exit points, whose reference point q lies within the line
// width w of the seed. Two bounds hold for E, and the screen boxes of both are intersected:
// - while the TAO sweeps the triangle linearly over the interval it stays in the convex hull
//   of the triangle's six vertex positions;
// - with X(q, t) the affine map from the reference triangle's plane to the triangle at time t
//   and s' the seed projected onto that plane, E lies within w |J| + spread of the segment
//   X(s', t_i) -> X(s', t_{i+1}): |J| >= the norm of X's linear part at either sample (taken as
//   its Frobenius norm), and spread / 4 >= the gap between the linear trace and the surface,
//   x (1 - x) (tau_1 - tau_0) (sum of the barycentric changes times the vertex displacements),
//   for spread = the largest difference of two corners' displacements over the interval.
// Screen boxes are those of projected points (the six vertices; the corners of the cubes
// around the segment's ends), one pixel wider for the sub-pixel rays; a point behind a
// perspective camera fills the whole window.
std::vector<uint8_t> speed_line_mask(const Camera& camera, const PixelRect& window,
                                     const TimeAggregateObject& tao, const MotionEffect& e,
                                     const std::vector<uint8_t>& near_seed) {
  std::vector<uint8_t> mask(size_t(window.width) * size_t(window.height), 0);
  // The center times a fragment may have: time_begin <= t <= time_end, time - t < line_length;
  // one interval more on each side keeps fragments that end exactly at an interval's end.
  const auto [first_covered, last_covered] =
      intervals_covering(tao, std::max(e.time_begin, e.time - e.line_length), e.time_end);
  if (first_covered > last_covered) return mask;
  const int first = std::max(0, first_covered - 1);
  const int last = std::min(tao.sample_count() - 2, last_covered + 1);
  const double inf = std::numeric_limits<double>::infinity();
  bool behind = false;
  const auto include = [&](const Vec3& world, Vec2& lo, Vec2& hi) {
    const ScreenPoint p = camera.project(world);
    if ((camera.perspective() && !(p.depth > 0.0)) || !std::isfinite(p.pixel.x) ||
        !std::isfinite(p.pixel.y))
      behind = true;
    lo = glm::min(lo, p.pixel);
    hi = glm::max(hi, p.pixel);
  };
  const auto& triangles = tao.triangles();
  for (size_t f = 0; f < triangles.size(); ++f) {
    if (!near_seed[f]) continue;
    const auto& t = triangles[f];
    const Vec3 q0 = tao.reference_position(t[0]);
    const Vec3 e1 = tao.reference_position(t[1]) - q0, e2 = tao.reference_position(t[2]) - q0;
    const double g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
    const double det = g11 * g22 - g12 * g12;
    const bool flat = !(det > 1e-12 * g11 * g22);  // degenerate reference triangle
    // The seeds near this triangle (within its box padded by the width, as in
    // speed_line_triangles), as affine coordinates (a, b) of their projections s'.
    const Vec3 box_lo = glm::min(glm::min(q0, q0 + e1), q0 + e2) - Vec3(e.line_width);
    const Vec3 box_hi = glm::max(glm::max(q0, q0 + e1), q0 + e2) + Vec3(e.line_width);
    std::vector<Vec2> seeds;
    for (int v : e.seed_vertices) {
      const Vec3& seed = tao.reference_position(v);
      if (glm::any(glm::lessThan(seed, box_lo)) || glm::any(glm::greaterThan(seed, box_hi))) continue;
      const Vec3 d = seed - q0;
      const double r1 = glm::dot(d, e1), r2 = glm::dot(d, e2);
      seeds.push_back({(g22 * r1 - g12 * r2) / det, (g11 * r2 - g12 * r1) / det});
    }
    for (int i = first; i <= last; ++i) {
      Vec2 hull_lo(inf), hull_hi(-inf);
      for (int sample = i; sample <= i + 1; ++sample)
        for (int c = 0; c < 3; ++c) include(tao.position(sample, t[size_t(c)]), hull_lo, hull_hi);
      const auto fill = [&](Vec2 lo, Vec2 hi) {
        const int x0 = std::max(window.x0, int(std::floor(lo.x)) - 1);
        const int x1 = std::min(window.x1() - 1, int(std::floor(hi.x)) + 1);
        const int y0 = std::max(window.y0, int(std::floor(lo.y)) - 1);
        const int y1 = std::min(window.y1() - 1, int(std::floor(hi.y)) + 1);
        for (int y = y0; y <= y1; ++y)
          for (int x = x0; x <= x1; ++x)
            mask[size_t(y - window.y0) * size_t(window.width) + size_t(x - window.x0)] = 1;
      };
      if (flat) {
        if (behind) break;
        fill(hull_lo, hull_hi);
        continue;
      }
      // |J|_F^2 = trace((E^T E) (G^T G)^-1) at both samples; the displacement spread.
      double norm2 = 0.0, spread = 0.0;
      Vec3 p0[2], w1[2], w2[2];
      for (int k = 0; k < 2; ++k) {
        p0[k] = tao.position(i + k, t[0]);
        w1[k] = tao.position(i + k, t[1]) - p0[k];
        w2[k] = tao.position(i + k, t[2]) - p0[k];
        norm2 = std::max(norm2, (glm::dot(w1[k], w1[k]) * g22 - 2.0 * glm::dot(w1[k], w2[k]) * g12 +
                                 glm::dot(w2[k], w2[k]) * g11) / det);
      }
      for (int a = 0; a < 3; ++a)
        for (int b = a + 1; b < 3; ++b) {
          const Vec3 da = tao.position(i + 1, t[size_t(a)]) - tao.position(i, t[size_t(a)]);
          const Vec3 db = tao.position(i + 1, t[size_t(b)]) - tao.position(i, t[size_t(b)]);
          spread = std::max(spread, glm::length(da - db));
        }
      // Rounding of these bounds: a relative margin, far above double precision.
      const double radius = (e.line_width * std::sqrt(norm2) + 0.25 * spread) * (1.0 + 1e-6) + 1e-9;
      for (const Vec2& ab : seeds) {
        Vec2 lo(inf), hi(-inf);
        for (int k = 0; k < 2; ++k) {
          const Vec3 center = p0[k] + ab.x * w1[k] + ab.y * w2[k];
          for (int corner = 0; corner < 8; ++corner)
            include(center + radius * Vec3(corner & 1 ? 1 : -1, corner & 2 ? 1 : -1, corner & 4 ? 1 : -1),
                    lo, hi);
        }
        if (behind) break;
        fill(glm::max(lo, hull_lo), glm::min(hi, hull_hi));
      }
      if (behind) break;
    }
    if (behind) {
      std::fill(mask.begin(), mask.end(), uint8_t(1));
      return mask;
    }
  }
  return mask;
}

// The orientation with which the rays of `camera` may skip the back faces of object `o`
// (skip_hidden_back_faces; BackFacingTves): the mesh's solid_orientation where its effects read
// only visible fragments and not the trace components, and every sample lies beyond the near
// clip plane, so that each ray starts outside it (the view depth is affine in the position: the
// smallest over the samples' bounding box is at a corner); else 0.
int back_faces_to_skip(const Camera& camera, const MotionObject& o) {
  for (const MotionEffect& e : o.effects)
    if (e.include_occluded || e.kind == MotionEffectKind::SpeedLines) return 0;
  const TimeAggregateObject& tao = *o.tao;
  Vec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (int i = 0; i < tao.sample_count(); ++i)
    for (int j = 0; j < tao.vertex_count(); ++j) {
      lo = glm::min(lo, tao.position(i, j));
      hi = glm::max(hi, tao.position(i, j));
    }
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p(corner & 1 ? hi.x : lo.x, corner & 2 ? hi.y : lo.y, corner & 4 ? hi.z : lo.z);
    if (!(camera.project(p).depth > camera.clip_start())) return 0;
  }
  return solid_orientation(tao);
}
}  // namespace

void MotionRenderer::prepare() {
  if (intersectors_.size() == objects_.size()) return;
  intersectors_.clear();
  for (const MotionObject& o : objects_) intersectors_.push_back(std::make_unique<TaoIntersector>(*o.tao));
  back_faces_.clear();
  for (size_t k = 0; k < objects_.size(); ++k) {
    const int orientation =
        settings_.skip_hidden_back_faces ? back_faces_to_skip(camera_, objects_[k]) : 0;
    back_faces_.push_back(orientation == 0 ? nullptr
                                           : std::make_unique<BackFacingTves>(
                                                 *objects_[k].tao, camera_.center_of_projection(),
                                                 orientation, needed_intervals_[k].first,
                                                 needed_intervals_[k].second));
  }
  effect_masks_.clear();
  effect_triangles_.clear();
  for (const MotionObject& o : objects_)
    for (const MotionEffect& e : o.effects) {
      const bool lines = e.kind == MotionEffectKind::SpeedLines;
      effect_triangles_.push_back(lines ? speed_line_triangles(*o.tao, e) : std::vector<uint8_t>{});
      effect_masks_.push_back(lines ? speed_line_mask(camera_, grid_.window(), *o.tao, e,
                                                      effect_triangles_.back())
                                    : std::vector<uint8_t>{});
    }
}

size_t MotionRenderer::memory_bytes() const {
  size_t bytes = 0;
  for (const MotionObject& o : objects_) bytes += o.tao->memory_bytes();
  for (const auto& i : intersectors_) bytes += i->embree_bytes();
  return bytes;
}

namespace {
// The view ray through a full-frame pixel coordinate: its parameter is the view depth.
void camera_ray(const Camera& camera, const Vec2& pixel, Vec3& origin, Vec3& direction) {
  origin = camera.unproject(pixel, 0.0);
  direction = camera.unproject(pixel, 1.0) - origin;
}

struct NeededTimes {
  double begin, end;
  const std::vector<bool>& include_occluded;  // per object: some effect reads hidden fragments
  // Null: every fragment of the needed cells is kept (hidden ones without surface properties
  // unless their object reads them), with every field. Else, one byte per effect of every
  // object in order: only the fragments that an active effect can read are kept, evaluated,
  // with the fields their object's effects read.
  const uint8_t* active = nullptr;
  const std::vector<std::vector<uint8_t>>* effect_triangles = nullptr;  // per effect, or empty
  const std::vector<std::pair<double, double>>* effect_ranges = nullptr;  // effect_time_range
  const std::vector<unsigned>* object_fields = nullptr;  // per object: TraceField bits read
};

// The time cells where an active effect reads a fragment of the ray's segments (w.segments),
// in w.cells; null when every cell is kept. Cell k of segment s holds the fragment
// [max(s.time0, k dt), min(s.time1, (k+1) dt)] (resample_trace_times), read by effect e when
// it overlaps e's time range and e reads s's triangle (as collect_fragments checks).
const TimeCellSet* read_cells(const std::vector<MotionObject>& objects, double time_step,
                              const NeededTimes& needed, RayWorkspace& w) {
  // Without triangle filters, and with active time ranges that join into one interval (the
  // needed times), nearly every cell is read: keep them all rather than check each.
  w.ranges.clear();
  bool filtered = false;
  for (size_t flat = 0; flat < needed.effect_ranges->size() && !filtered; ++flat) {
    if (!needed.active[flat]) continue;
    filtered = !(*needed.effect_triangles)[flat].empty();
    w.ranges.push_back((*needed.effect_ranges)[flat]);
  }
  if (!filtered) {
    std::sort(w.ranges.begin(), w.ranges.end());
    bool joined = true;
    for (size_t k = 1; k < w.ranges.size() && joined; ++k) {
      joined = w.ranges[k].first <= w.ranges[k - 1].second;
      w.ranges[k].second = std::max(w.ranges[k].second, w.ranges[k - 1].second);
    }
    if (joined) return nullptr;
  }
  double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
  for (const std::vector<TraceSegment>& segments : w.segments)
    for (const TraceSegment& s : segments) {
      lowest = std::min(lowest, s.time0);
      highest = std::max(highest, s.time1);
    }
  if (!(highest >= lowest)) return nullptr;
  const double first = std::floor(std::max(lowest, needed.begin) / time_step);
  const double last = std::floor(std::min(highest, needed.end) / time_step);
  if (!(last >= first) || last - first > double(1 << 16)) return nullptr;
  w.cell_keep.assign(size_t(last - first) + 1, 0);
  size_t first_effect = 0;  // flat index of object k's first effect
  for (size_t k = 0; k < objects.size(); first_effect += objects[k++].effects.size())
    for (const TraceSegment& s : w.segments[k]) {
      SegmentCells cut;
      bool cut_known = false;
      for (size_t e = 0; e < objects[k].effects.size(); ++e) {
        const size_t flat = first_effect + e;
        if (!needed.active[flat]) continue;
        const std::vector<uint8_t>& triangles = (*needed.effect_triangles)[flat];
        if (!triangles.empty() && triangles[size_t(s.triangle)] == 0) continue;
        const auto [begin, end] = (*needed.effect_ranges)[flat];
        // Every fragment of s lies in [s.time0, s.time1].
        if (s.time1 < begin || s.time0 > end) continue;
        if (s.time0 == s.time1) {  // one fragment, in the cell of its time
          const double cell = std::floor(s.time0 / time_step);
          if (cell >= first && cell <= last) w.cell_keep[size_t(cell - first)] = 1;
          continue;
        }
        if (!cut_known) {
          cut = segment_cells(s.time0, s.time1, time_step);
          cut_known = true;
        }
        // The cells of the pieces overlapping [begin, end], give or take one for rounding, each
        // checked on the piece's times as resample_trace_times cuts them.
        const double lo =
            std::max({cut.first, first, std::floor(std::max(begin, s.time0) / time_step) - 1.0});
        const double hi =
            std::min({cut.last, last, std::floor(std::min(end, s.time1) / time_step) + 1.0});
        for (double c = lo; c <= hi; c += 1.0) {
          const double time0 = cut.piece_begin(c), time1 = cut.piece_end(c);
          if (time1 > time0 && !(time1 < begin || time0 > end)) w.cell_keep[size_t(c - first)] = 1;
        }
      }
    }
  w.cells = {first, w.cell_keep.data(), w.cell_keep.size()};
  return &w.cells;
}

// Every object's hits along the view rays through `count` (1 to kPacketRays) full-frame pixel
// coordinates, ray i over the sample intervals (*intervals[i])[k] of object k, traced as one
// packet per object: (*hits[i])[k]. `back_faces`, if given, holds per object the rays'
// TaoRay::back_faces.
void trace_objects(const Camera& camera,
                   const std::vector<std::unique_ptr<TaoIntersector>>& intersectors,
                   const Vec2* pixels, const std::vector<std::pair<int, int>>* const* intervals,
                   int count, std::vector<std::vector<TaoHit>>* const* hits,
                   const std::vector<std::unique_ptr<BackFacingTves>>* back_faces = nullptr) {
  TaoRay rays[TaoIntersector::kPacketRays];
  for (int i = 0; i < count; ++i) {
    Vec3 origin, direction;
    camera_ray(camera, pixels[i], origin, direction);
    rays[i] = {origin, direction, camera.clip_start(), camera.clip_end()};
    hits[i]->resize(intersectors.size());
  }
  for (size_t k = 0; k < intersectors.size(); ++k) {
    std::vector<TaoHit>* object_hits[TaoIntersector::kPacketRays];
    for (int i = 0; i < count; ++i) {
      std::tie(rays[i].first_interval, rays[i].last_interval) = (*intervals[i])[k];
      rays[i].back_faces = back_faces ? (*back_faces)[k].get() : nullptr;
      object_hits[i] = &(*hits[i])[k];
      object_hits[i]->clear();
    }
    intersectors[k]->intersect_packet(rays, count, object_hits, /*sorted=*/false);
  }
}

// The fragments of the view ray through `pixel` from its hits (trace_objects; per object), in
// w.fragments[0, w.fragment_count); `direction` gets the ray's direction.
void collect_fragments(const Camera& camera, const std::vector<MotionObject>& objects,
                       double time_step, const NeededTimes& needed, const Vec2& pixel,
                       const std::vector<std::vector<TaoHit>>& hits, RayWorkspace& w,
                       Vec3& direction) {
  Vec3 origin;
  camera_ray(camera, pixel, origin, direction);
  w.fragment_count = 0;
  w.times.clear();
  w.segments.resize(objects.size());
  bool any_segment = false;
  for (size_t k = 0; k < objects.size(); ++k) {
    build_trace_segments(*objects[k].tao, hits[k], origin, direction, w.segments[k]);
    any_segment |= !w.segments[k].empty();
  }
  if (!any_segment) return;  // no fragments (the ray misses every object, as a rule)
  // Only the time cells where an active effect may read a fragment are resampled: visibility
  // compares the fragments of one cell only, so those of other cells never matter.
  const TimeCellSet* cells = needed.active ? read_cells(objects, time_step, needed, w) : nullptr;
  for (size_t k = 0; k < objects.size(); ++k)
    resample_trace_times(w.segments[k], time_step, int(k), w.times, needed.begin, needed.end, cells);
  if (w.times.empty()) return;
  // Which fragments an active effect reads (every effect reads only fragments that overlap its
  // time range, speed lines only those on triangles near their seeds); visibility is needed for
  // those only, though every fragment may hide one.
  if (needed.active) {
    // The active effects of each object, as what the test below reads of them.
    w.active_effects.clear();
    w.object_effects.assign(1, 0);
    for (size_t k = 0, flat = 0; k < objects.size(); ++k) {
      for (const MotionEffect& e : objects[k].effects) {
        if (needed.active[flat]) {
          const std::vector<uint8_t>& triangles = (*needed.effect_triangles)[flat];
          w.active_effects.push_back({(*needed.effect_ranges)[flat].first,
                                      (*needed.effect_ranges)[flat].second,
                                      triangles.empty() ? nullptr : triangles.data(),
                                      uint8_t(e.include_occluded ? 3 : 1)});
        }
        ++flat;
      }
      w.object_effects.push_back(w.active_effects.size());
    }
    w.readers.resize(w.times.size());
    for (size_t i = 0; i < w.times.size(); ++i) {
      const FragmentTimes& t = w.times[i];
      const size_t first = w.object_effects[size_t(t.object)];
      const size_t last = w.object_effects[size_t(t.object) + 1];
      uint8_t readers = 0;
      for (size_t e = first; e < last; ++e) {  // without branches: they would mispredict
        const ActiveEffect& a = w.active_effects[e];
        const bool overlaps = !(t.time1 < a.begin) & !(t.time0 > a.end);
        const bool on_triangle =
            !a.triangles ||
            a.triangles[size_t(w.segments[size_t(t.object)][size_t(t.segment)].triangle)] != 0;
        readers |= overlaps && on_triangle ? a.readers : 0;
      }
      w.readers[i] = readers;
    }
    mark_visible_times(w.times, w.readers.data());
  } else {
    mark_visible_times(w.times);
  }
  // Surface properties only where an effect will read them, each point once: a fragment's end
  // at a hit is the point of that hit (the neighbouring segment of the trace ends there too),
  // evaluated with the first segment that ends there, so that it does not depend on which
  // fragments are kept; consecutive fragments of a segment share their cut, the right end of
  // one being the left end of the next.
  const FragmentTimes* previous = nullptr;  // of the last fragment kept, if evaluated
  int hits_object = -1;                     // the object whose hits w.hit_points are
  for (size_t i = 0; i < w.times.size(); ++i) {
    const FragmentTimes& t = w.times[i];
    if (needed.active && !((w.readers[i] & 2) || ((w.readers[i] & 1) && t.visible))) continue;
    const TimeAggregateObject& tao = *objects[size_t(t.object)].tao;
    const std::vector<TraceSegment>& segments = w.segments[size_t(t.object)];
    const TraceSegment& segment = segments[size_t(t.segment)];
    const bool evaluate = t.visible || needed.include_occluded[size_t(t.object)];
    const unsigned fields =
        needed.object_fields ? (*needed.object_fields)[size_t(t.object)] : kAllTraceFields;
    if (w.fragment_count == w.fragments.size()) w.fragments.emplace_back();
    const TracePoint* left = nullptr;
    const TracePoint* right = nullptr;
    if (evaluate) {
      if (t.object != hits_object) {
        hits_object = t.object;
        const size_t hit_count = hits[size_t(t.object)].size();
        w.hit_segment.assign(hit_count, -1);
        w.hit_evaluated.assign(hit_count, 0);
        if (w.hit_points.size() < hit_count) w.hit_points.resize(hit_count);
        for (size_t k = segments.size(); k-- > 0;)
          w.hit_segment[size_t(segments[k].hit0)] = w.hit_segment[size_t(segments[k].hit1)] = int(k);
      }
      const auto hit_point = [&](int hit) -> const TracePoint* {
        if (!w.hit_evaluated[size_t(hit)]) {
          const TraceSegment& first = segments[size_t(w.hit_segment[size_t(hit)])];
          evaluate_segment(tao, first, first.hit0 == hit ? first.time0 : first.time1, origin,
                           direction, fields, w.hit_points[size_t(hit)]);
          w.hit_evaluated[size_t(hit)] = 1;
        }
        return &w.hit_points[size_t(hit)];
      };
      if (t.time0 == segment.time0) left = hit_point(segment.hit0);
      else if (previous && previous->object == t.object && previous->segment == t.segment &&
               previous->time1 == t.time0)
        left = &w.fragments[w.fragment_count - 1].right;
      if (t.time1 == segment.time1) right = hit_point(segment.hit1);
    }
    make_trace_fragment(tao, segment, t, origin, direction, evaluate, fields, left, right,
                        w.fragments[w.fragment_count++]);
    previous = evaluate ? &t : nullptr;
  }
}
}  // namespace

namespace {
// The per-thread buffers of one packet of rays: each ray's hits (per object), and one ray's.
struct PacketWorkspace {
  std::vector<std::vector<TaoHit>> hits[TaoIntersector::kPacketRays];
  RayWorkspace ray;
};
}  // namespace

std::vector<TraceFragment> MotionRenderer::trace_fragments(const Vec2& pixel) const {
  std::vector<TraceFragment> fragments;
  std::vector<TraceFragment>* const out = &fragments;
  trace_fragments(&pixel, 1, &out);
  return fragments;
}

void MotionRenderer::trace_fragments(const Vec2* pixels, int count,
                                     std::vector<TraceFragment>* const* out) const {
  if (intersectors_.size() != objects_.size())
    throw std::logic_error("MotionRenderer::prepare() must run first");
  if (count < 1 || count > TaoIntersector::kPacketRays)
    throw std::invalid_argument("trace_fragments: 1 to " +
                                std::to_string(TaoIntersector::kPacketRays) + " pixels, not " +
                                std::to_string(count));
  thread_local PacketWorkspace b;
  std::vector<std::vector<TaoHit>>* hits[TaoIntersector::kPacketRays] = {};
  const std::vector<std::pair<int, int>>* intervals[TaoIntersector::kPacketRays] = {};
  for (int i = 0; i < count; ++i) {
    hits[i] = &b.hits[i];
    intervals[i] = &needed_intervals_;
  }
  trace_objects(camera_, intersectors_, pixels, intervals, count, hits);
  for (int i = 0; i < count; ++i) {
    Vec3 direction;
    collect_fragments(camera_, objects_, time_step_, {needed_begin_, needed_end_, include_occluded_},
                      pixels[i], b.hits[i], b.ray, direction);
    out[i]->assign(b.ray.fragments.begin(), b.ray.fragments.begin() + long(b.ray.fragment_count));
  }
}

namespace {
// Which effects can emit at the full-frame pixel (x, y) (needs.active, one byte per effect of
// every object in order; effects without a mask everywhere, speed lines where their mask says
// so, all of them outside the window), and the times those read: [begin, end] and per object
// the intervals covering them. Visibility compares the fragments of every object, so every
// object is traced over the union of the active effects' times.
void pixel_needs(const std::vector<MotionObject>& objects,
                 const std::vector<std::vector<uint8_t>>& effect_masks, const PixelRect& window,
                 int x, int y, MotionPixelNeeds& needs) {
  const bool inside = x >= window.x0 && x < window.x1() && y >= window.y0 && y < window.y1();
  const size_t pixel = inside ? size_t(y - window.y0) * size_t(window.width) + size_t(x - window.x0) : 0;
  needs.active.clear();
  needs.begin = std::numeric_limits<double>::infinity();
  needs.end = -needs.begin;
  size_t flat = 0;
  for (const MotionObject& o : objects)
    for (const MotionEffect& e : o.effects) {
      const std::vector<uint8_t>& mask = effect_masks[flat++];
      const bool active = !inside || mask.empty() || mask[pixel] != 0;
      needs.active.push_back(active);
      if (!active) continue;
      const auto [b, e_end] = effect_time_range(e);
      needs.begin = std::min(needs.begin, b);
      needs.end = std::max(needs.end, e_end);
    }
  needs.intervals.clear();
  for (const MotionObject& o : objects)
    needs.intervals.push_back(intervals_covering(*o.tao, needs.begin, needs.end));
}

// Runs every object's effect stack on the ray's fragments (grouped by object, in object order);
// `active` (one byte per effect of every object in order, or null for all) skips effects that
// cannot emit here.
void run_effects(const std::vector<MotionObject>& objects, FragmentSpan fragments,
                 const Vec3& direction, std::vector<CoverageFragment>& emitted,
                 const uint8_t* active = nullptr) {
  thread_local std::vector<size_t> first_effect;  // flat index of each object's first effect
  first_effect.clear();
  size_t flat = 0;
  if (active)
    for (const MotionObject& o : objects) {
      first_effect.push_back(flat);
      flat += o.effects.size();
    }
  const TraceFragment* run = fragments.begin();
  const TraceFragment* const all_end = fragments.end();
  while (run != all_end) {
    const TraceFragment* run_end = run;
    while (run_end != all_end && run_end->object == run->object) ++run_end;
    const MotionObject& object = objects[size_t(run->object)];
    for (size_t k = 0; k < object.effects.size(); ++k)
      if (!active || active[first_effect[size_t(run->object)] + k])
        run_motion_effect(object.effects[k], *object.tao, object.shader,
                          FragmentSpan(run, run_end), direction, emitted);
    run = run_end;
  }
}
}  // namespace

std::vector<CoverageFragment> MotionRenderer::coverage_fragments(const Vec2& pixel) const {
  if (intersectors_.size() != objects_.size())
    throw std::logic_error("MotionRenderer::prepare() must run first");
  MotionPixelNeeds needs;
  pixel_needs(objects_, effect_masks_, grid_.window(), int(std::floor(pixel.x)),
              int(std::floor(pixel.y)), needs);
  const MotionPixelNeeds* const needs_of_ray = &needs;
  std::vector<CoverageFragment> emitted;
  std::vector<CoverageFragment>* const out = &emitted;
  packet_fragments(&pixel, &needs_of_ray, 1, &out);
  return emitted;
}

void MotionRenderer::packet_fragments(const Vec2* pixels, const MotionPixelNeeds* const* needs,
                                      int count, std::vector<CoverageFragment>* const* out) const {
  thread_local PacketWorkspace b;
  const std::vector<std::pair<int, int>>* intervals[TaoIntersector::kPacketRays] = {};
  std::vector<std::vector<TaoHit>>* hits[TaoIntersector::kPacketRays] = {};
  for (int i = 0; i < count; ++i) {
    intervals[i] = &needs[i]->intervals;
    hits[i] = &b.hits[i];
  }
  trace_objects(camera_, intersectors_, pixels, intervals, count, hits, &back_faces_);
  for (int i = 0; i < count; ++i) {
    const MotionPixelNeeds& n = *needs[i];
    RayWorkspace& w = b.ray;
    Vec3 direction;
    collect_fragments(camera_, objects_, time_step_,
                      {n.begin, n.end, include_occluded_, n.active.data(), &effect_triangles_,
                       &effect_ranges_, &object_fields_},
                      pixels[i], b.hits[i], w, direction);
    out[i]->clear();
    run_effects(objects_, FragmentSpan(w.fragments.data(), w.fragments.data() + w.fragment_count),
                direction, *out[i], n.active.data());
  }
}

namespace {
// The per-thread buffers of a block of pixels: each pixel's needs, the rays' sample positions
// and pixels, and a packet's coverage fragments.
struct BlockWorkspace {
  MotionPixelNeeds needs[MotionRenderer::kBlockWidth * MotionRenderer::kBlockHeight];
  std::vector<Vec2> positions;
  std::vector<int> pixel_of_ray;
  std::vector<CoverageFragment> emitted[TaoIntersector::kPacketRays];
};
}  // namespace

void MotionRenderer::trace_block(
    int x0, int y0, int x1, int y1, int rays_per_side,
    const std::function<void(int, std::vector<CoverageFragment>&)>& emit) const {
  if (intersectors_.size() != objects_.size())
    throw std::logic_error("MotionRenderer::prepare() must run first");
  thread_local BlockWorkspace b;
  const int n = rays_per_side;
  const int width = x1 - x0, pixels = width * (y1 - y0);
  // Every pixel's rays, pixel by pixel (so that packets hold neighbouring rays: the block's
  // pixels, or a few pixels' sub-pixel rays), each pixel's in row order.
  b.positions.clear();
  b.pixel_of_ray.clear();
  for (int p = 0; p < pixels; ++p) {
    const int x = x0 + p % width, y = y0 + p / width;
    pixel_needs(objects_, effect_masks_, grid_.window(), x, y, b.needs[p]);
    if (!b.needs[p].any()) {  // no effect can emit here: no fragments, nothing to trace
      for (int k = 0; k < n * n; ++k) {
        b.emitted[0].clear();
        emit(p, b.emitted[0]);
      }
      continue;
    }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        b.positions.emplace_back(x + (i + 0.5) / n, y + (j + 0.5) / n);
        b.pixel_of_ray.push_back(p);
      }
  }
  const int ray_count = int(b.positions.size());
  for (int first = 0; first < ray_count; first += TaoIntersector::kPacketRays) {
    const int count = std::min(TaoIntersector::kPacketRays, ray_count - first);
    const MotionPixelNeeds* needs[TaoIntersector::kPacketRays];
    std::vector<CoverageFragment>* emitted[TaoIntersector::kPacketRays];
    for (int i = 0; i < count; ++i) {
      needs[i] = &b.needs[b.pixel_of_ray[size_t(first + i)]];
      emitted[i] = &b.emitted[i];
    }
    packet_fragments(&b.positions[size_t(first)], needs, count, emitted);
    for (int i = 0; i < count; ++i) emit(b.pixel_of_ray[size_t(first + i)], b.emitted[i]);
  }
}

CoveragePixel MotionRenderer::render_pixel(int x, int y) const {
  CoveragePixel p;
  render_block(x, y, x + 1, y + 1, &p);
  return p;
}

void MotionRenderer::render_block(int x0, int y0, int x1, int y1, CoveragePixel* out) const {
  const int pixels = (x1 - x0) * (y1 - y0);
  Vec4 sum[kBlockWidth * kBlockHeight];
  double depth[kBlockWidth * kBlockHeight];
  std::fill(sum, sum + pixels, Vec4(0.0));
  std::fill(depth, depth + pixels, kEmptyDepth);
  trace_block(x0, y0, x1, y1, rays_per_side_, [&](int p, std::vector<CoverageFragment>& emitted) {
    const CoveragePixel c = composite_coverage(emitted, kEmptyDepth);
    sum[p] += Vec4(c.rgba);
    depth[p] = std::min(depth[p], c.depth);
  });
  const int n = rays_per_side_;
  for (int p = 0; p < pixels; ++p) {
    const Vec4f rgba(sum[p] / double(n * n));
    // The background shows through what the effects leave uncovered.
    out[p] = {rgba + (1.0f - rgba.a) * settings_.background, depth[p]};
  }
}

void MotionRenderer::render_tile(int index) {
  const PixelRect tile = grid_.tile(index);
  const PixelRect& w = grid_.window();
  for (int y0 = tile.y0; y0 < tile.y1(); y0 += kBlockHeight)
    for (int x0 = tile.x0; x0 < tile.x1(); x0 += kBlockWidth) {
      const int x1 = std::min(x0 + kBlockWidth, tile.x1());
      const int y1 = std::min(y0 + kBlockHeight, tile.y1());
      CoveragePixel block[kBlockWidth * kBlockHeight];
      render_block(x0, y0, x1, y1, block);
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
          const CoveragePixel& p = block[(y - y0) * (x1 - x0) + (x - x0)];
          color_.at(x - w.x0, y - w.y0) = p.rgba;
          depth_.at(x - w.x0, y - w.y0) = float(p.depth);
        }
    }
}

bool MotionRenderer::render(const std::function<bool(int, int)>& progress,
                            double progress_interval_s) {
  prepare();
  return render_tiles_reporting_progress(
      tile_count(), [&](int index) { render_tile(index); }, progress, progress_interval_s);
}

}  // namespace impasto
