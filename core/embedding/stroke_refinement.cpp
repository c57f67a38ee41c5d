#include "embedding/stroke_refinement.h"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace impasto {

Vec2 four_point_midpoint(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const Vec2 linear = 0.5 * (b + c);
  const double bc = glm::length(c - b);
  if (!(bc > 0.0)) return linear;
  // Chord-length parameters and the Lagrange weights of the cubic at the middle of b-c.
  const double s[4] = {-glm::length(b - a), 0.0, bc, bc + glm::length(d - c)};
  if (!(s[0] < 0.0) || !(s[3] > bc)) return linear;
  const double x = 0.5 * bc;
  const Vec2 point[4] = {a, b, c, d};
  Vec2 result(0.0);
  for (int j = 0; j < 4; ++j) {
    double w = 1.0;
    for (int k = 0; k < 4; ++k)
      if (k != j) w *= (x - s[k]) / (s[j] - s[k]);
    result += w * point[j];
  }
  const double along = glm::dot(result - b, c - b) / (bc * bc);
  return along > 0.0 && along < 1.0 ? result : linear;
}

std::vector<double> initial_depths(const std::vector<StrokeSample>& samples) {
  // Scratch kept per thread (this runs twice per refinement pass): traces holding only the
  // fields fill_missed_depths reads, not the samples and balls.
  thread_local std::vector<LevelTrace> traces;
  thread_local std::vector<double> arc;
  traces.resize(samples.size());
  arc.resize(samples.size());
  double length = 0.0;
  for (size_t i = 0; i < samples.size(); ++i) {
    if (i > 0) length += glm::length(samples[i].pixel - samples[i - 1].pixel);
    LevelTrace& trace = traces[i];
    trace.hit = samples[i].trace.hit;
    trace.t = samples[i].trace.t;
    trace.closest_t = samples[i].trace.closest_t;
    trace.closest_distance = samples[i].trace.closest_distance;
    arc[i] = length;
  }
  return fill_missed_depths(traces, arc);
}

namespace {

struct Refiner {
  const CanvasField& field;
  const Camera& camera;
  double level;
  const TraceSettings& trace;
  const RefinementSettings& settings;
  long* queries;

  // A new point between the samples a and b on screen, traced over what their traces'
  // clearance balls leave uncovered (trace_to_level_near).
  StrokeSample sample_at(const Vec2& pixel, double pressure, const StrokeSample& a,
                         const StrokeSample& b) const {
    StrokeSample s{pixel, pressure, view_ray(camera, pixel), {}};
    s.trace = trace_to_level_near(field, s.ray, level, trace, {&a.trace, &b.trace});
    *queries += s.trace.queries;
    return s;
  }

  // 3D segment lengths of the filled depths.
  std::vector<double> segment_lengths(const std::vector<StrokeSample>& s,
                                      std::vector<Vec3>* points) const {
    const std::vector<double> t = initial_depths(s);
    points->resize(s.size());
    for (size_t i = 0; i < s.size(); ++i) (*points)[i] = s[i].ray.at(t[i]);
    std::vector<double> lengths(s.size() > 0 ? s.size() - 1 : 0);
    for (size_t k = 0; k + 1 < s.size(); ++k) lengths[k] = glm::length((*points)[k + 1] - (*points)[k]);
    return lengths;
  }

  // 3D length of `min_segment_px` pixels at the depth of point p.
  double floor_length(const Vec3& p) const {
    const double depth = camera.project(p).depth;
    const double ppu = camera.pixels_per_unit(camera.perspective() ? std::max(depth, 1e-300) : depth);
    return settings.min_segment_px / ppu;
  }

  // Bisects the bridge a-b on screen until it is shorter than min_split_px: its ends converge
  // to two 3D points on either side of the occluding contour (Fig. 3.8). Each new point joins
  // the end it lies nearer to in 3D, at its own traced (or closest-approach) depth: a ray that
  // grazes the near surface and runs out of steps belongs to the near side.
  std::pair<StrokeSample, StrokeSample> converge_bridge(StrokeSample a, StrokeSample b) const {
    for (int step = 0; step < 60 && glm::length(b.pixel - a.pixel) >= settings.min_split_px; ++step) {
      const StrokeSample m = sample_at(0.5 * (a.pixel + b.pixel), 0.5 * (a.pressure + b.pressure), a, b);
      const Vec3 pm = m.ray.at(m.trace.t);
      const double to_a = glm::length(pm - a.ray.at(a.trace.t));
      const double to_b = glm::length(b.ray.at(b.trace.t) - pm);
      (to_a <= to_b ? a : b) = m;
    }
    return {a, b};
  }
};

}  // namespace

namespace {

// Refines one piece; on finding an inner silhouette, cuts it and refines both halves.
void refine_piece(const Refiner& refiner, std::vector<StrokeSample> piece, size_t* budget,
                  std::vector<std::vector<StrokeSample>>* pieces) {
  const RefinementSettings& settings = refiner.settings;
  std::vector<Vec3> points;
  for (int pass = 0; pass < settings.max_passes && piece.size() >= 2; ++pass) {
    const std::vector<double> lengths = refiner.segment_lengths(piece, &points);
    double shortest = INFINITY;
    for (double l : lengths)
      if (l > 0.0) shortest = std::min(shortest, l);
    if (!std::isfinite(shortest)) break;
    std::vector<int> split;  // segments to split this pass
    for (size_t k = 0; k < lengths.size(); ++k) {
      const double floor = refiner.floor_length(0.5 * (points[k] + points[k + 1]));
      if (lengths[k] > 2.0 * std::max(shortest, floor) &&
          glm::length(piece[k + 1].pixel - piece[k].pixel) >= settings.min_split_px)
        split.push_back(int(k));
    }
    if (split.empty() || split.size() > *budget) break;
    *budget -= split.size();

    // Insert the 4-point subdivision points (end neighbours mirrored) and trace them.
    const int n = int(piece.size());
    const auto pixel = [&](int i) {
      if (i < 0) return 2.0 * piece[0].pixel - piece[1].pixel;
      if (i >= n) return 2.0 * piece[n - 1].pixel - piece[n - 2].pixel;
      return piece[i].pixel;
    };
    // The points move into `refined` (their traces' samples and balls are not copied); a
    // moved-from point keeps its pixel and pressure, all that pixel() reads of it later.
    std::vector<StrokeSample> refined;
    std::vector<int> inserted;  // index in `refined` of each new point
    refined.reserve(n + split.size());
    size_t next = 0;
    for (int i = 0; i < n; ++i) {
      refined.push_back(std::move(piece[i]));
      if (next < split.size() && split[next] == i) {
        const Vec2 p = four_point_midpoint(pixel(i - 1), pixel(i), pixel(i + 1), pixel(i + 2));
        const StrokeSample& a = refined.back();
        refined.push_back(refiner.sample_at(p, 0.5 * (a.pressure + piece[i + 1].pressure), a,
                                            piece[i + 1]));
        inserted.push_back(int(refined.size()) - 1);
        ++next;
      }
    }

    // An inner silhouette: a split leaves one half nearly as long as the whole (§3.3.6).
    const std::vector<double> refined_lengths = refiner.segment_lengths(refined, &points);
    for (size_t s = 0; s < split.size(); ++s) {
      const int m = inserted[s];
      const double shorter = std::min(refined_lengths[m - 1], refined_lengths[m]);
      if (!(shorter < settings.silhouette_ratio * lengths[split[s]])) continue;
      const int a = refined_lengths[m] >= refined_lengths[m - 1] ? m : m - 1;  // the bridge
      const auto [near, far] = refiner.converge_bridge(refined[a], refined[a + 1]);
      std::vector<StrokeSample> first(std::make_move_iterator(refined.begin()),
                                      std::make_move_iterator(refined.begin() + a + 1));
      std::vector<StrokeSample> rest(std::make_move_iterator(refined.begin() + a + 1),
                                     std::make_move_iterator(refined.end()));
      if (near.pixel != first.back().pixel) first.push_back(near);
      if (far.pixel != rest.front().pixel) rest.insert(rest.begin(), far);
      refine_piece(refiner, std::move(first), budget, pieces);
      refine_piece(refiner, std::move(rest), budget, pieces);
      return;
    }
    piece = std::move(refined);
  }
  pieces->push_back(std::move(piece));
}

}  // namespace

std::vector<std::vector<StrokeSample>> refine_stroke(const CanvasField& field,
                                                     const Camera& camera,
                                                     std::vector<StrokeSample> samples,
                                                     double level, const TraceSettings& trace,
                                                     const RefinementSettings& settings,
                                                     long* queries) {
  const Refiner refiner{field, camera, level, trace, settings, queries};
  size_t budget = size_t(std::max(settings.max_points_factor - 1, 0)) * samples.size() + 64;
  std::vector<std::vector<StrokeSample>> pieces;
  refine_piece(refiner, std::move(samples), &budget, &pieces);
  return pieces;
}

}  // namespace impasto
