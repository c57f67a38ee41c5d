#include "motion/traces.h"

#include "motion/ray_triangle.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace impasto {

namespace {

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

// (time - begin) / (end - begin) clamped to [0, 1], for begin < end. At the ends, where it is
// exactly 0 and 1 (end points of segments and sample times, which most trace points are), the
// division is skipped.
double fraction_of(double time, double begin, double end) {
  if (time == begin) return 0.0;
  if (time == end) return 1.0;
  return std::clamp((time - begin) / (end - begin), 0.0, 1.0);
}

// Whether the line origin + t direction meets triangle f, its corners moving linearly over
// sample interval `interval`, at `time` in that interval.
bool ray_meets_triangle_at(const TimeAggregateObject& tao, int f, int interval, double time,
                           const Vec3& origin, const Vec3& direction) {
  const double r = fraction_of(time, tao.times()[size_t(interval)], tao.times()[size_t(interval) + 1]);
  const auto& t = tao.triangles()[size_t(f)];
  Vec3 p[3];
  for (int c = 0; c < 3; ++c) {
    const Vec3& a = tao.position(interval, t[c]);
    p[c] = a + r * (tao.position(interval + 1, t[c]) - a);
  }
  double u, v, distance;
  if (!ray_triangle_hit(origin, direction, p[0], p[1], p[2], u, v, distance)) return false;
  return u >= 0.0 && v >= 0.0 && u + v <= 1.0;
}

int find_root(int* parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}
void unite(int* parent, int a, int b) {
  a = find_root(parent, a), b = find_root(parent, b);
  if (a != b) parent[std::max(a, b)] = std::min(a, b);
}

// Number of bits needed to write values 0 ... n - 1 (at least 1).
int bit_width(uint64_t n) {
  int bits = 1;
  while (bits < 64 && (uint64_t(1) << bits) < n) ++bits;
  return bits;
}

// Sorts `keys` ascending: std::sort for the few keys of a typical ray (in Embree's order, too
// shuffled for an insertion sort), else least significant digit radix sort on bits
// [sorted_bits, key_bits) (8 bits a pass), which beats comparison sorts on the hundreds of
// random keys of a finely sampled TAO. The keys must
// already be ascending in their `sorted_bits` low bits wherever the higher bits are equal
// (the radix sort is stable).
void sort_keys(std::vector<uint64_t>& keys, std::vector<uint64_t>& scratch, int sorted_bits,
               int key_bits) {
  const size_t n = keys.size();
  if (n <= 48) {
    std::sort(keys.begin(), keys.end());
    return;
  }
  scratch.resize(n);
  uint64_t* from = keys.data();
  uint64_t* to = scratch.data();
  for (int shift = sorted_bits; shift < key_bits; shift += 8) {
    size_t count[257] = {0};
    for (size_t i = 0; i < n; ++i) ++count[((from[i] >> shift) & 0xff) + 1];
    if (count[((from[0] >> shift) & 0xff) + 1] == n) continue;  // one digit value: nothing to do
    for (int d = 0; d < 256; ++d) count[d + 1] += count[d];
    for (size_t i = 0; i < n; ++i) to[count[(from[i] >> shift) & 0xff]++] = from[i];
    std::swap(from, to);
  }
  if (from != keys.data()) std::copy(from, from + n, keys.data());
}

// Per-thread storage of build_trace_segments, reused from ray to ray.
struct SegmentScratch {
  std::vector<uint64_t> keys, sort_buffer;
  std::vector<int> parent, label, kept;
};

}  // namespace

std::vector<TraceSegment> build_trace_segments(const TimeAggregateObject& tao,
                                               const std::vector<TaoHit>& hits,
                                               const Vec3& origin, const Vec3& direction) {
  std::vector<TraceSegment> segments;
  build_trace_segments(tao, hits, origin, direction, segments);
  return segments;
}

void build_trace_segments(const TimeAggregateObject& tao, const std::vector<TaoHit>& hits,
                          const Vec3& origin, const Vec3& direction,
                          std::vector<TraceSegment>& segments) {
  if (hits.empty()) {
    segments.clear();
    return;
  }
  thread_local SegmentScratch scratch;
  SegmentScratch& s = scratch;
  const uint64_t n_f = uint64_t(tao.triangle_count());
  const int last_interval = tao.sample_count() - 2;
  // Each (TVE, hit) pair as one integer key: from the high bits down, the TVE's interval, its
  // triangle and the hit's index. Sorting the keys sorts by TVE (interval-major, as
  // interval * N_F + triangle); each TVE's few hits are then put in ray order (ray_order).
  const int hit_bits = bit_width(uint64_t(hits.size()));
  const int triangle_bits = bit_width(n_f);
  const int tve_shift = hit_bits + triangle_bits;  // of the interval
  const int key_bits = tve_shift + bit_width(uint64_t(tao.sample_count() - 1));
  if (key_bits > 64)  // would need more than 2^64 bytes of TAO and hits
    throw std::length_error("build_trace_segments: too many TVEs and hits for 64-bit keys");
  const uint64_t hit_mask = (uint64_t(1) << hit_bits) - 1;
  const uint64_t triangle_mask = (uint64_t(1) << triangle_bits) - 1;
  const auto& edge_start = tao.edge_triangle_start();
  const auto& edge_triangles = tao.edge_triangles();
  // Written through a pointer into storage sized for two TVEs a hit (a manifold mesh), grown
  // for edges of more triangles.
  if (s.keys.size() < 2 * hits.size()) s.keys.resize(2 * hits.size());
  size_t count = 0;
  for (size_t h = 0; h < hits.size(); ++h) {
    const TaoHit& hit = hits[h];
    const uint64_t step = uint64_t(hit.step) << tve_shift;
    // Triangle and patch hits come mixed in no pattern a branch predictor could learn: both
    // keys of either kind are computed, and the right ones kept (the compiler selects without
    // branching). The triangle at sample i closes TVE i-1 and opens TVE i; a patch hit on an
    // edge of two triangles lies on both of their TVEs. (A triangle hit reads the first two
    // entries of edge_triangles without using them: there are three or more, one per corner
    // of each triangle.)
    const size_t edge = hit.on_patch ? size_t(hit.primitive) : 0;
    const int begin = edge_start[edge];
    if (hit.on_patch && edge_start[edge + 1] - begin != 2) {
      // An open or non-manifold edge: one TVE per triangle of the edge.
      const int end = edge_start[edge + 1];
      if (count + size_t(end - begin) + 2 * (hits.size() - h) > s.keys.size())
        s.keys.resize(2 * s.keys.size() + size_t(end - begin));
      for (int k = begin; k < end; ++k)
        s.keys[count++] = step | (uint64_t(edge_triangles[size_t(k)]) << hit_bits) | h;
      continue;
    }
    const uint64_t triangle_key = step | (uint64_t(hit.primitive) << hit_bits) | h;
    const uint64_t patch_key0 = step | (uint64_t(edge_triangles[size_t(begin)]) << hit_bits) | h;
    const uint64_t patch_key1 = step | (uint64_t(edge_triangles[size_t(begin) + 1]) << hit_bits) | h;
    // A TVE that faces away from the ray (TaoHit::back_facing) gets no key, so no segment.
    s.keys[count] = hit.on_patch ? patch_key0 : triangle_key - (uint64_t(1) << tve_shift);
    count += size_t((hit.on_patch || hit.step >= 1) && !(hit.back_facing & 1));
    s.keys[count] = hit.on_patch ? patch_key1 : triangle_key;
    count += size_t((hit.on_patch || hit.step <= last_interval) && !(hit.back_facing & 2));
  }
  s.keys.resize(count);
  // Keys are written in hit order, so the hit bits need no sorting pass.
  sort_keys(s.keys, s.sort_buffer, hit_bits, key_bits);
  std::vector<uint64_t>& keys = s.keys;
  const auto hit_of = [&](size_t k) { return int(keys[k] & hit_mask); };

  s.parent.resize(hits.size());
  int* const parent = s.parent.data();
  std::iota(s.parent.begin(), s.parent.end(), 0);
  const double time_tolerance = 1e-9 * (tao.time_end() - tao.time_begin());
  // Distances of coincident points differ by rounding only.
  const auto same_distance = [&](const TaoHit& a, const TaoHit& b) {
    return std::abs(a.distance - b.distance) <= 1e-9 * std::max(1.0, std::abs(b.distance));
  };
  // At most one segment per two keys: the storage is sized once and cut to the segments made
  // at the end. Every member of a segment is written by add_segment, so the entries kept from
  // the previous call (not cleared) need no fill; only those beyond them get one.
  segments.resize(keys.size() / 2);
  size_t segment_count = 0;
  // One segment from a consecutive entry / exit pair of a TVE, hits ordered in time.
  const auto add_segment = [&](uint64_t tve, int hit0, int hit1) {
    const int interval = int(tve >> triangle_bits);
    const int triangle = int(tve & triangle_mask);
    const TaoHit& h0 = hits[size_t(hit0)];
    const TaoHit& h1 = hits[size_t(hit1)];
    // Written in place: a local copied in would be stored in 8-byte pieces and reloaded in
    // 16-byte ones, which stalls store forwarding.
    TraceSegment& seg = segments[segment_count++];
    seg.triangle = triangle;
    seg.interval = interval;
    const bool swap = h1.time < h0.time;
    const TaoHit& a = swap ? h1 : h0;
    const TaoHit& b = swap ? h0 : h1;
    seg.time0 = a.time, seg.time1 = b.time;
    seg.depth0 = a.distance, seg.depth1 = b.distance;
    seg.barycentric0 = hit_barycentric(tao, a, triangle);
    seg.barycentric1 = hit_barycentric(tao, b, triangle);
    seg.hit0 = swap ? hit1 : hit0;
    seg.hit1 = swap ? hit0 : hit1;
    seg.component = hit0;  // replaced by the component number below
    unite(parent, hit0, hit1);
  };
  std::vector<int>& kept = s.kept;  // indices into keys
  for (size_t first = 0; first < keys.size();) {
    const uint64_t tve = keys[first] >> hit_bits;
    size_t last = first + 1;
    while (last < keys.size() && (keys[last] >> hit_bits) == tve) ++last;
    // The TVE's hits in ray order (insertion sort: there are two, as a rule).
    for (size_t i = first + 1; i < last; ++i) {
      const uint64_t key = keys[i];
      const TaoHit& hit = hits[size_t(key & hit_mask)];
      size_t j = i;
      for (; j > first && ray_order(hit, hits[size_t(keys[j - 1] & hit_mask)]); --j)
        keys[j] = keys[j - 1];
      keys[j] = key;
    }
    if (last == first + 1) {  // a lone hit: no segment
      first = last;
      continue;
    }
    // The usual TVE: one entry and one exit at distinct distances.
    if (last == first + 2 &&
        !same_distance(hits[size_t(hit_of(first))], hits[size_t(hit_of(first + 1))])) {
      add_segment(tve, hit_of(first), hit_of(first + 1));
      first = last;
      continue;
    }
    // Duplicates: one boundary point reported by several primitives of this TVE (shared edges,
    // or an edge at a sample time, seen by its patches and its triangles). Ties are compared
    // with every kept hit of (nearly) the same distance, not just the last one.
    kept.clear();
    for (size_t k = first; k < last; ++k) {
      const TaoHit& b = hits[size_t(hit_of(k))];
      bool duplicate = false;
      for (size_t j = kept.size(); j-- > 0;) {
        const TaoHit& a = hits[size_t(hit_of(size_t(kept[j])))];
        if (!same_distance(a, b)) break;
        if (std::abs(a.time - b.time) <= time_tolerance) {
          unite(parent, hit_of(size_t(kept[j])), hit_of(k));
          duplicate = true;
          break;
        }
      }
      if (!duplicate) kept.push_back(int(k));
    }
    // The trace runs through the TVE in time: between two consecutive kept hits in time order
    // the ray meets the moving triangle throughout or not at all, which the middle instant
    // tells. Pairing the hits two by two would trust their count, which near an edge or a
    // vertex the boundary's primitives do not always agree on: Embree's float test may report
    // a triangle the ray passes a hair outside of next to the patch it truly crosses, and two
    // edges' patches report one point where the ray passes through a vertex's path, which
    // may be an entry, or a touch. (Stable insertion sort: ties in time, as seen face on, keep
    // the ray order.)
    for (size_t i = 1; i < kept.size(); ++i) {
      const int k = kept[i];
      const double time = hits[size_t(hit_of(size_t(k)))].time;
      size_t j = i;
      for (; j > 0 && hits[size_t(hit_of(size_t(kept[j - 1])))].time > time; --j) kept[j] = kept[j - 1];
      kept[j] = k;
    }
    const int interval = int(tve >> triangle_bits), triangle = int(tve & triangle_mask);
    for (size_t k = 0; k + 1 < kept.size(); ++k) {
      const int hit0 = hit_of(size_t(kept[k])), hit1 = hit_of(size_t(kept[k + 1]));
      const double middle = 0.5 * (hits[size_t(hit0)].time + hits[size_t(hit1)].time);
      if (ray_meets_triangle_at(tao, triangle, interval, middle, origin, direction))
        add_segment(tve, hit0, hit1);
    }
    first = last;
  }
  segments.resize(segment_count);
  // Number the components 0, 1, ... in the order of the segments.
  s.label.assign(hits.size(), -1);
  int components = 0;
  for (TraceSegment& seg : segments) {
    const int root = find_root(parent, seg.component);
    if (s.label[size_t(root)] < 0) s.label[size_t(root)] = components++;
    seg.component = s.label[size_t(root)];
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

void evaluate_segment(const TimeAggregateObject& tao, const TraceSegment& s, double time,
                      const Vec3& origin, const Vec3& direction, unsigned fields, TracePoint& p) {
  const double span = s.time1 - s.time0;
  const double x = span > 0.0 ? fraction_of(time, s.time0, s.time1) : 0.5;
  const Vec3 w = s.barycentric0 + x * (s.barycentric1 - s.barycentric0);
  const auto& t = tao.triangles()[size_t(s.triangle)];
  const double r = fraction_of(time, tao.times()[size_t(s.interval)],
                               tao.times()[size_t(s.interval) + 1]);
  p.time = span > 0.0 ? time : s.time0;
  p.depth = s.depth0 + x * (s.depth1 - s.depth0);
  p.position = origin + p.depth * direction;
  Vec3 n(0.0);
  for (int c = 0; c < 3; ++c) {
    const Vec3 n0(tao.normal(s.interval, t[c])), n1(tao.normal(s.interval + 1, t[c]));
    n += w[c] * (n0 + r * (n1 - n0));
  }
  p.uv = Vec2(0.0);
  if (tao.has_uvs())
    for (int c = 0; c < 3; ++c) p.uv += w[c] * tao.uv(t[c]);
  p.motion = Vec3(0.0);
  if (fields & kTraceMotion)
    for (int c = 0; c < 3; ++c) {
      const Vec3 m0 = tao.motion_vector(s.interval, t[c]), m1 = tao.motion_vector(s.interval + 1, t[c]);
      p.motion += w[c] * (m0 + r * (m1 - m0));
    }
  p.reference = Vec3(0.0);
  if (fields & kTraceReference)
    for (int c = 0; c < 3; ++c) p.reference += w[c] * tao.reference_position(t[c]);
  const double length = glm::length(n);
  p.normal = length > 0.0 ? n / length : Vec3(0.0, 0.0, 1.0);
}

namespace {
// Time and depth only, the other members at their defaults: what visibility needs.
void set_time_and_depth(double time, double depth, TracePoint& p) {
  p.time = time;
  p.depth = depth;
  p.position = Vec3(0.0);
  p.normal = Vec3(0.0, 0.0, 1.0);
  p.uv = Vec2(0.0);
  p.motion = Vec3(0.0);
  p.reference = Vec3(0.0);
}
}  // namespace

TracePoint evaluate_segment(const TimeAggregateObject& tao, const TraceSegment& s, double time,
                            const Vec3& origin, const Vec3& direction, unsigned fields) {
  TracePoint p;
  evaluate_segment(tao, s, time, origin, direction, fields, p);
  return p;
}

void evaluate_fragment(const TimeAggregateObject& tao, const TraceSegment& segment,
                       const Vec3& origin, const Vec3& direction, TraceFragment& f) {
  const double center_time = f.center.time;
  f.left = evaluate_segment(tao, segment, f.left.time, origin, direction);
  f.right = evaluate_segment(tao, segment, f.right.time, origin, direction);
  f.center = interpolate(f, center_time);
}

SegmentCells segment_cells(double time0, double time1, double time_step) {
  SegmentCells c;
  c.time0 = time0, c.time1 = time1, c.time_step = time_step;
  c.first = std::floor(time0 / time_step);
  c.last = std::floor(time1 / time_step);
  const double sliver = 1e-9 * time_step;
  if (c.last > c.first && time1 - c.last * time_step < sliver) c.last -= 1.0;
  if (c.last > c.first && (c.first + 1.0) * time_step - time0 < sliver) c.first += 1.0;
  return c;
}

void resample_trace_times(const std::vector<TraceSegment>& segments, double time_step, int object,
                          std::vector<FragmentTimes>& fragments, double needed_begin,
                          double needed_end, const TimeCellSet* cells) {
  const double first_needed = std::floor(std::max(needed_begin, -1e300) / time_step);
  const double last_needed = std::floor(std::min(needed_end, 1e300) / time_step);
  for (size_t index = 0; index < segments.size(); ++index) {
    const TraceSegment& s = segments[index];
    const double span = s.time1 - s.time0;
    if (span == 0.0) {
      const double cell = std::floor(s.time0 / time_step);
      if (cell < first_needed || cell > last_needed || (cells && !cells->contains(cell))) continue;
      FragmentTimes& f = fragments.emplace_back();
      f.object = object;
      f.segment = int(index);
      f.cell = cell;
      f.time0 = f.time1 = f.center_time = s.time0;
      f.depth0 = f.depth1 = f.center_depth = s.depth0 + 0.5 * (s.depth1 - s.depth0);
      continue;
    }
    const SegmentCells cut = segment_cells(s.time0, s.time1, time_step);
    const double first_cell = std::max(cut.first, first_needed);
    const double last_cell = std::min(cut.last, last_needed);
    if (first_cell > last_cell) continue;
    // The depth at `time` in [time0, time1], linear along the segment.
    const auto depth_at = [&](double time) {
      return s.depth0 + fraction_of(time, s.time0, s.time1) * (s.depth1 - s.depth0);
    };
    // Each cut is computed once, so neighbours share it (the depth at a cut only when a
    // fragment ends or begins there).
    double begin = cut.piece_begin(first_cell);
    double begin_depth = 0.0;
    bool begin_depth_known = false;
    for (double cell = first_cell; cell <= last_cell; cell += 1.0) {
      const double end = cut.piece_end(cell);
      if (end > begin && (!cells || cells->contains(cell))) {
        if (!begin_depth_known) begin_depth = depth_at(begin);
        const double end_depth = depth_at(end);
        // Written in place (a local copied in would stall store forwarding).
        FragmentTimes& f = fragments.emplace_back();
        f.object = object;
        f.segment = int(index);
        f.time0 = begin, f.depth0 = begin_depth;
        f.time1 = end, f.depth1 = end_depth;
        f.center_time = 0.5 * (begin + end);
        f.center_depth = depth_at(f.center_time);
        f.cell = cell;
        begin_depth = end_depth;
        begin_depth_known = true;
      } else {
        begin_depth_known = false;
      }
      begin = end;
    }
  }
}

TraceFragment make_trace_fragment(const TimeAggregateObject& tao, const TraceSegment& segment,
                                  const FragmentTimes& times, const Vec3& origin,
                                  const Vec3& direction, bool evaluate) {
  TraceFragment f;
  make_trace_fragment(tao, segment, times, origin, direction, evaluate, kAllTraceFields, nullptr,
                      nullptr, f);
  return f;
}

void make_trace_fragment(const TimeAggregateObject& tao, const TraceSegment& segment,
                         const FragmentTimes& times, const Vec3& origin, const Vec3& direction,
                         bool evaluate, unsigned fields, const TracePoint* left,
                         const TracePoint* right, TraceFragment& f) {
  f.object = times.object;
  f.component = segment.component;
  f.triangle = segment.triangle;
  f.segment = times.segment;
  f.visible = times.visible;
  if (!evaluate) {
    set_time_and_depth(times.time0, times.depth0, f.left);
    set_time_and_depth(times.time1, times.depth1, f.right);
    set_time_and_depth(times.center_time, times.center_depth, f.center);
    return;
  }
  if (left) f.left = *left;
  else evaluate_segment(tao, segment, times.time0, origin, direction, fields, f.left);
  if (times.time1 == times.time0) {
    f.right = f.left;
    f.center = f.left;
    return;
  }
  if (right) f.right = *right;
  else evaluate_segment(tao, segment, times.time1, origin, direction, fields, f.right);
  if (fields & kTraceCenter) f.center = interpolate(f, times.center_time);
  else set_time_and_depth(times.center_time, times.center_depth, f.center);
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

namespace {
// Whether fragment f (its center time t and the depth `nearer` just in front of its center)
// is hidden by fragment g: g covers t at a depth smaller than `nearer`.
bool occludes(const FragmentTimes& g, double t, double nearer) {
  if (t < g.time0 || t > g.time1) return false;
  const double span = g.time1 - g.time0;
  const double x = span > 0.0 ? (t - g.time0) / span : 0.5;
  return g.depth0 + x * (g.depth1 - g.depth0) < nearer;
}
double nearer_than_center(const FragmentTimes& f) {
  return f.center_depth - 1e-9 * std::max(1.0, f.center_depth);
}
}  // namespace

namespace {
// Marks the candidates among the fragments `first` ... `last` (indices into `fragments`, one
// time cell) hidden when some other fragment of the cell hides their center.
void mark_hidden_in_cell(std::vector<FragmentTimes>& fragments, const int* first, const int* last,
                         const uint8_t* candidates) {
  for (const int* a = first; a != last; ++a) {
    if (candidates && !candidates[*a]) continue;
    FragmentTimes& f = fragments[size_t(*a)];
    const double t = f.center_time, nearer = nearer_than_center(f);
    for (const int* b = first; b != last; ++b)
      if (b != a && occludes(fragments[size_t(*b)], t, nearer)) {
        f.visible = false;
        break;
      }
  }
}
}  // namespace

void mark_visible_times(std::vector<FragmentTimes>& fragments, const uint8_t* candidates) {
  const size_t n = fragments.size();
  if (n == 0) return;
  if (n <= 64) {
    // The few fragments of a typical ray, ordered by cell with an insertion sort (they come
    // nearly in cell order, segment after segment), on the stack.
    int order[64];
    for (size_t i = 0; i < n; ++i) {
      fragments[i].visible = true;
      const double cell = fragments[i].cell;
      size_t j = i;
      for (; j > 0 && fragments[size_t(order[j - 1])].cell > cell; --j) order[j] = order[j - 1];
      order[j] = int(i);
    }
    for (size_t first = 0; first < n;) {
      size_t last = first + 1;
      const double cell = fragments[size_t(order[first])].cell;
      while (last < n && fragments[size_t(order[last])].cell == cell) ++last;
      if (last - first > 1) mark_hidden_in_cell(fragments, order + first, order + last, candidates);
      first = last;
    }
    return;
  }
  // Group the fragments by time cell: a counting sort on the cell numbers when they span a
  // range comparable to the fragment count (always, unless an effect reads all of time at a
  // fine step), else a comparison sort.
  thread_local std::vector<double> cell;
  thread_local std::vector<int> order, group_start;
  cell.resize(n);
  order.resize(n);
  double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
  for (size_t i = 0; i < n; ++i) {
    fragments[i].visible = true;
    cell[i] = fragments[i].cell;
    lowest = std::min(lowest, cell[i]);
    highest = std::max(highest, cell[i]);
  }
  group_start.clear();
  if (highest - lowest <= double(4 * n + 64)) {
    const size_t cells = size_t(highest - lowest) + 1;
    group_start.assign(cells + 1, 0);
    for (size_t i = 0; i < n; ++i) ++group_start[size_t(cell[i] - lowest) + 1];
    for (size_t c = 0; c < cells; ++c) group_start[c + 1] += group_start[c];
    thread_local std::vector<int> next;
    next.assign(group_start.begin(), group_start.end() - 1);
    for (size_t i = 0; i < n; ++i) order[size_t(next[size_t(cell[i] - lowest)]++)] = int(i);
  } else {
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return cell[size_t(a)] != cell[size_t(b)] ? cell[size_t(a)] < cell[size_t(b)] : a < b;
    });
    for (size_t k = 0; k < n; ++k)
      if (k == 0 || cell[size_t(order[k])] != cell[size_t(order[k - 1])]) group_start.push_back(int(k));
    group_start.push_back(int(n));
  }
  // A fragment is hidden when some other fragment of its cell covers its center time at a
  // smaller depth. Small cells compare every pair; large ones (a surface folded many times
  // along the ray) look at candidates in order of their nearest depth and stop at the first
  // that lies entirely behind (up to rounding of the interpolated depth, far below the 1e-9
  // tolerance): both give the same answer.
  thread_local std::vector<std::pair<double, int>> nearest_first;
  for (size_t c = 0; c + 1 < group_start.size(); ++c) {
    const int* const first = order.data() + group_start[c];
    const int* const last = order.data() + group_start[c + 1];
    const size_t count = size_t(last - first);
    if (count < 2) continue;
    if (count <= 24) {
      mark_hidden_in_cell(fragments, first, last, candidates);
      continue;
    }
    nearest_first.clear();
    for (const int* b = first; b != last; ++b) {
      const FragmentTimes& g = fragments[size_t(*b)];
      nearest_first.emplace_back(std::min(g.depth0, g.depth1), *b);
    }
    std::sort(nearest_first.begin(), nearest_first.end());
    for (const int* a = first; a != last; ++a) {
      if (candidates && !candidates[*a]) continue;
      FragmentTimes& f = fragments[size_t(*a)];
      const double t = f.center_time, nearer = nearer_than_center(f);
      for (const auto& [nearest, index] : nearest_first) {
        if (nearest - 1e-12 * std::max(1.0, std::abs(nearest)) >= nearer) break;
        if (index != *a && occludes(fragments[size_t(index)], t, nearer)) {
          f.visible = false;
          break;
        }
      }
    }
  }
}

void mark_visible_fragments(std::vector<TraceFragment>& fragments, double time_step) {
  thread_local std::vector<FragmentTimes> times;
  times.clear();
  for (const TraceFragment& f : fragments) {
    FragmentTimes t;
    t.time0 = f.left.time, t.time1 = f.right.time, t.center_time = f.center.time;
    t.depth0 = f.left.depth, t.depth1 = f.right.depth, t.center_depth = f.center.depth;
    t.cell = std::floor(f.center.time / time_step);
    times.push_back(t);
  }
  mark_visible_times(times);
  for (size_t i = 0; i < fragments.size(); ++i) fragments[i].visible = times[i].visible;
}

}  // namespace impasto
