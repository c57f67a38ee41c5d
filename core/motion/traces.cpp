#include "motion/traces.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace impasto {

namespace {

struct TveEntry {
  uint64_t tve;  // interval * N_F + triangle
  int hit;
  bool operator<(const TveEntry& o) const { return tve != o.tve ? tve < o.tve : hit < o.hit; }
};

// The weights of triangle f's corners at `hit`, which lies on its boundary: the barycentric
// (u, v) of a triangle hit, or 1 - s and s on the two corners of a patch hit's edge.
Vec3 hit_barycentric(const TimeAggregateObject& tao, const TaoHit& hit, int f) {
  if (!hit.on_patch) return Vec3(1.0 - hit.a - hit.b, hit.a, hit.b);
  const auto& edge = tao.edges()[size_t(hit.primitive)];
  const auto& t = tao.triangles()[size_t(f)];
  Vec3 w(0.0);
  for (int c = 0; c < 3; ++c) {
    if (t[c] == edge[0]) w[c] = 1.0 - hit.b;
    if (t[c] == edge[1]) w[c] = hit.b;
  }
  return w;
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[size_t(i)] != i) {
    parent[size_t(i)] = parent[size_t(parent[size_t(i)])];
    i = parent[size_t(i)];
  }
  return i;
}
void unite(std::vector<int>& parent, int a, int b) {
  a = find_root(parent, a), b = find_root(parent, b);
  if (a != b) parent[size_t(std::max(a, b))] = std::min(a, b);
}

}  // namespace

std::vector<TraceSegment> build_trace_segments(const TimeAggregateObject& tao,
                                               const std::vector<TaoHit>& hits) {
  std::vector<TraceSegment> segments;
  build_trace_segments(tao, hits, segments);
  return segments;
}

void build_trace_segments(const TimeAggregateObject& tao, const std::vector<TaoHit>& hits,
                          std::vector<TraceSegment>& segments) {
  segments.clear();
  if (hits.empty()) return;
  const uint64_t n_f = uint64_t(tao.triangle_count());
  const int last_interval = tao.sample_count() - 2;
  thread_local std::vector<TveEntry> entries;
  entries.clear();
  for (size_t h = 0; h < hits.size(); ++h) {
    const TaoHit& hit = hits[h];
    if (!hit.on_patch) {
      // The triangle at sample i closes TVE i-1 and opens TVE i.
      if (hit.step - 1 >= 0)
        entries.push_back({uint64_t(hit.step - 1) * n_f + uint64_t(hit.primitive), int(h)});
      if (hit.step <= last_interval)
        entries.push_back({uint64_t(hit.step) * n_f + uint64_t(hit.primitive), int(h)});
    } else {
      const int begin = tao.edge_triangle_start()[size_t(hit.primitive)];
      const int end = tao.edge_triangle_start()[size_t(hit.primitive) + 1];
      for (int k = begin; k < end; ++k)
        entries.push_back(
            {uint64_t(hit.step) * n_f + uint64_t(tao.edge_triangles()[size_t(k)]), int(h)});
    }
  }
  // Hits are sorted by distance, so sorting by (TVE, hit index) keeps each TVE's hits in ray
  // order.
  std::sort(entries.begin(), entries.end());

  thread_local std::vector<int> parent;
  parent.resize(hits.size());
  std::iota(parent.begin(), parent.end(), 0);
  const double time_tolerance = 1e-9 * (tao.time_end() - tao.time_begin());
  thread_local std::vector<size_t> kept;
  for (size_t first = 0; first < entries.size();) {
    size_t last = first;
    while (last < entries.size() && entries[last].tve == entries[first].tve) ++last;
    // Duplicates: one boundary point reported by several primitives of this TVE (shared edges,
    // or an edge at a sample time, seen by its patches and its triangles). Distances of
    // coincident points differ by rounding only, so ties are compared with every kept hit of
    // (nearly) the same distance, not just the last one.
    const auto same_distance = [&](const TaoHit& a, const TaoHit& b) {
      return std::abs(a.distance - b.distance) <= 1e-9 * std::max(1.0, std::abs(b.distance));
    };
    kept.clear();
    for (size_t k = first; k < last; ++k) {
      const TaoHit& b = hits[size_t(entries[k].hit)];
      bool duplicate = false;
      for (size_t j = kept.size(); j-- > 0;) {
        const TaoHit& a = hits[size_t(entries[kept[j]].hit)];
        if (!same_distance(a, b)) break;
        if (std::abs(a.time - b.time) <= time_tolerance) {
          unite(parent, entries[kept[j]].hit, entries[k].hit);
          duplicate = true;
          break;
        }
      }
      if (!duplicate) kept.push_back(k);
    }
    // Hits at the same distance (a surface moving within its own plane, seen face on) are
    // ordered by time: the trace runs through them in time order.
    for (size_t run = 0; run < kept.size();) {
      size_t end = run + 1;
      while (end < kept.size() && same_distance(hits[size_t(entries[kept[end - 1]].hit)],
                                                hits[size_t(entries[kept[end]].hit)]))
        ++end;
      std::sort(kept.begin() + long(run), kept.begin() + long(end), [&](size_t x, size_t y) {
        return hits[size_t(entries[x].hit)].time < hits[size_t(entries[y].hit)].time;
      });
      run = end;
    }
    if (kept.size() % 2 == 0) {
      const int interval = int(entries[first].tve / n_f);
      const int triangle = int(entries[first].tve % n_f);
      for (size_t k = 0; k + 1 < kept.size(); k += 2) {
        const TveEntry& e0 = entries[kept[k]];
        const TveEntry& e1 = entries[kept[k + 1]];
        const TaoHit& h0 = hits[size_t(e0.hit)];
        const TaoHit& h1 = hits[size_t(e1.hit)];
        TraceSegment s;
        s.triangle = triangle;
        s.interval = interval;
        const bool swap = h1.time < h0.time;
        const TaoHit& a = swap ? h1 : h0;
        const TaoHit& b = swap ? h0 : h1;
        s.time0 = a.time, s.time1 = b.time;
        s.depth0 = a.distance, s.depth1 = b.distance;
        s.barycentric0 = hit_barycentric(tao, a, triangle);
        s.barycentric1 = hit_barycentric(tao, b, triangle);
        s.component = e0.hit;  // replaced by the component number below
        unite(parent, e0.hit, e1.hit);
        segments.push_back(s);
      }
    }
    first = last;
  }
  // Number the components 0, 1, ... in order of their first hit along the ray.
  thread_local std::vector<int> label;
  label.assign(hits.size(), -1);
  int components = 0;
  for (TraceSegment& s : segments) {
    const int root = find_root(parent, s.component);
    if (label[size_t(root)] < 0) label[size_t(root)] = components++;
    s.component = label[size_t(root)];
  }
}

TracePoint interpolate(const TraceFragment& f, double time) {
  const double span = f.right.time - f.left.time;
  const double x = span > 0.0 ? std::clamp((time - f.left.time) / span, 0.0, 1.0) : 0.5;
  TracePoint p;
  p.time = span > 0.0 ? std::clamp(time, f.left.time, f.right.time) : f.left.time;
  p.depth = f.left.depth + x * (f.right.depth - f.left.depth);
  p.position = f.left.position + x * (f.right.position - f.left.position);
  const Vec3 n = f.left.normal + x * (f.right.normal - f.left.normal);
  const double length = glm::length(n);
  p.normal = length > 0.0 ? n / length : f.left.normal;
  p.uv = f.left.uv + x * (f.right.uv - f.left.uv);
  p.motion = f.left.motion + x * (f.right.motion - f.left.motion);
  p.reference = f.left.reference + x * (f.right.reference - f.left.reference);
  return p;
}

TracePoint evaluate_segment(const TimeAggregateObject& tao, const TraceSegment& s, double time,
                            const Vec3& origin, const Vec3& direction) {
  const double span = s.time1 - s.time0;
  const double x = span > 0.0 ? std::clamp((time - s.time0) / span, 0.0, 1.0) : 0.5;
  const Vec3 w = s.barycentric0 + x * (s.barycentric1 - s.barycentric0);
  const auto& t = tao.triangles()[size_t(s.triangle)];
  const double t_i = tao.times()[size_t(s.interval)], t_next = tao.times()[size_t(s.interval) + 1];
  const double r = std::clamp((time - t_i) / (t_next - t_i), 0.0, 1.0);
  TracePoint p;
  p.time = span > 0.0 ? time : s.time0;
  p.depth = s.depth0 + x * (s.depth1 - s.depth0);
  p.position = origin + p.depth * direction;
  Vec3 n(0.0);
  for (int c = 0; c < 3; ++c) {
    const Vec3 n0(tao.normal(s.interval, t[c])), n1(tao.normal(s.interval + 1, t[c]));
    n += w[c] * (n0 + r * (n1 - n0));
    p.uv += w[c] * tao.uv(t[c]);
    const Vec3 m0 = tao.motion_vector(s.interval, t[c]), m1 = tao.motion_vector(s.interval + 1, t[c]);
    p.motion += w[c] * (m0 + r * (m1 - m0));
    p.reference += w[c] * tao.reference_position(t[c]);
  }
  const double length = glm::length(n);
  p.normal = length > 0.0 ? n / length : Vec3(0.0, 0.0, 1.0);
  return p;
}

namespace {
// Time and depth only: what visibility needs.
TracePoint time_and_depth(double time, double depth) {
  TracePoint p;
  p.time = time;
  p.depth = depth;
  return p;
}
}  // namespace

void evaluate_fragment(const TimeAggregateObject& tao, const TraceSegment& segment,
                       const Vec3& origin, const Vec3& direction, TraceFragment& f) {
  const double center_time = f.center.time;
  f.left = evaluate_segment(tao, segment, f.left.time, origin, direction);
  f.right = evaluate_segment(tao, segment, f.right.time, origin, direction);
  f.center = interpolate(f, center_time);
}

void resample_trace_times(const std::vector<TraceSegment>& segments, double time_step, int object,
                          std::vector<FragmentTimes>& fragments, double needed_begin,
                          double needed_end) {
  const double first_needed = std::floor(std::max(needed_begin, -1e300) / time_step);
  const double last_needed = std::floor(std::min(needed_end, 1e300) / time_step);
  for (size_t index = 0; index < segments.size(); ++index) {
    const TraceSegment& s = segments[index];
    const double first_cell = std::max(std::floor(s.time0 / time_step), first_needed);
    const double last_cell = std::min(std::floor(s.time1 / time_step), last_needed);
    if (first_cell > last_cell) continue;
    FragmentTimes f;
    f.object = object;
    f.segment = int(index);
    const double span = s.time1 - s.time0;
    if (span == 0.0) {
      f.time0 = f.time1 = f.center_time = s.time0;
      f.depth0 = f.depth1 = f.center_depth = s.depth0 + 0.5 * (s.depth1 - s.depth0);
      fragments.push_back(f);
      continue;
    }
    // The depth at `time` in [time0, time1], linear along the segment.
    const auto depth_at = [&](double time) {
      const double x = span > 0.0 ? std::clamp((time - s.time0) / span, 0.0, 1.0) : 0.5;
      return s.depth0 + x * (s.depth1 - s.depth0);
    };
    // Cell k covers [k dt, (k+1) dt); each cut is computed once, so neighbours share it.
    double begin = std::max(s.time0, first_cell * time_step);
    double begin_depth = depth_at(begin);
    for (double cell = first_cell; cell <= last_cell; cell += 1.0) {
      const double end = std::min(s.time1, (cell + 1.0) * time_step);
      const double end_depth = depth_at(end);
      if (end > begin) {
        f.time0 = begin, f.depth0 = begin_depth;
        f.time1 = end, f.depth1 = end_depth;
        f.center_time = 0.5 * (begin + end);
        f.center_depth = depth_at(f.center_time);
        fragments.push_back(f);
      }
      begin = end;
      begin_depth = end_depth;
    }
  }
}

TraceFragment make_trace_fragment(const TimeAggregateObject& tao, const TraceSegment& segment,
                                  const FragmentTimes& times, const Vec3& origin,
                                  const Vec3& direction, bool evaluate) {
  TraceFragment f;
  f.object = times.object;
  f.component = segment.component;
  f.triangle = segment.triangle;
  f.segment = times.segment;
  f.visible = times.visible;
  if (!evaluate) {
    f.left = time_and_depth(times.time0, times.depth0);
    f.right = time_and_depth(times.time1, times.depth1);
    f.center = time_and_depth(times.center_time, times.center_depth);
    return f;
  }
  f.left = evaluate_segment(tao, segment, times.time0, origin, direction);
  f.right = times.time1 == times.time0 ? f.left
                                       : evaluate_segment(tao, segment, times.time1, origin, direction);
  f.center = times.time1 == times.time0 ? f.left : interpolate(f, times.center_time);
  return f;
}

void resample_trace_segments(const TimeAggregateObject& tao,
                             const std::vector<TraceSegment>& segments, const Vec3& origin,
                             const Vec3& direction, double time_step, int object,
                             std::vector<TraceFragment>& fragments, double needed_begin,
                             double needed_end, bool evaluate) {
  thread_local std::vector<FragmentTimes> times;
  times.clear();
  resample_trace_times(segments, time_step, object, times, needed_begin, needed_end);
  for (const FragmentTimes& t : times)
    fragments.push_back(
        make_trace_fragment(tao, segments[size_t(t.segment)], t, origin, direction, evaluate));
}

void mark_visible_times(std::vector<FragmentTimes>& fragments, double time_step) {
  thread_local std::vector<std::pair<double, int>> order;
  order.clear();
  for (size_t i = 0; i < fragments.size(); ++i) {
    fragments[i].visible = true;
    order.emplace_back(std::floor(fragments[i].center_time / time_step), int(i));
  }
  std::sort(order.begin(), order.end());
  // Within a cell, candidates for occluding a fragment in order of their nearest depth: the
  // search stops at the first that lies entirely behind it (up to rounding of the
  // interpolated depth, far below the 1e-9 tolerance).
  thread_local std::vector<std::pair<double, int>> nearest_first;
  for (size_t first = 0; first < order.size();) {
    size_t last = first;
    while (last < order.size() && order[last].first == order[first].first) ++last;
    nearest_first.clear();
    for (size_t b = first; b < last; ++b) {
      const FragmentTimes& g = fragments[size_t(order[b].second)];
      nearest_first.emplace_back(std::min(g.depth0, g.depth1), order[b].second);
    }
    std::sort(nearest_first.begin(), nearest_first.end());
    for (size_t a = first; a < last; ++a) {
      FragmentTimes& f = fragments[size_t(order[a].second)];
      const double t = f.center_time;
      const double nearer = f.center_depth - 1e-9 * std::max(1.0, f.center_depth);
      for (const auto& [nearest, index] : nearest_first) {
        if (nearest - 1e-12 * std::max(1.0, std::abs(nearest)) >= nearer || !f.visible) break;
        if (index == order[a].second) continue;
        const FragmentTimes& g = fragments[size_t(index)];
        if (t < g.time0 || t > g.time1) continue;
        const double span = g.time1 - g.time0;
        const double x = span > 0.0 ? (t - g.time0) / span : 0.5;
        const double depth = g.depth0 + x * (g.depth1 - g.depth0);
        if (depth < nearer) f.visible = false;
      }
    }
    first = last;
  }
}

void mark_visible_fragments(std::vector<TraceFragment>& fragments, double time_step) {
  thread_local std::vector<FragmentTimes> times;
  times.clear();
  for (const TraceFragment& f : fragments) {
    FragmentTimes t;
    t.time0 = f.left.time, t.time1 = f.right.time, t.center_time = f.center.time;
    t.depth0 = f.left.depth, t.depth1 = f.right.depth, t.center_depth = f.center.depth;
    times.push_back(t);
  }
  mark_visible_times(times, time_step);
  for (size_t i = 0; i < fragments.size(); ++i) fragments[i].visible = times[i].visible;
}

}  // namespace impasto
