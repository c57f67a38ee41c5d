#include "motion/traces.h"

#include "motion/adaptive_sampling.h"
#include "motion/tao_intersector.h"
#include "motion_test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

namespace impasto {
namespace {

const double kPi = 3.14159265358979323846;

std::vector<TraceSegment> trace(const TimeAggregateObject& tao, const Vec3& origin,
                                const Vec3& direction, std::vector<TaoHit>* hits_out = nullptr) {
  TaoIntersector intersector(tao);
  std::vector<TaoHit> hits;
  intersector.intersect_all(origin, direction, 0.0, 1e30, hits);
  if (hits_out) *hits_out = hits;
  return build_trace_segments(tao, hits, origin, direction);
}

// The union of the segments' time intervals, asserting they chain without gaps or overlaps.
std::pair<double, double> chained_time_range(std::vector<TraceSegment> segments, double tolerance) {
  std::sort(segments.begin(), segments.end(),
            [](const TraceSegment& a, const TraceSegment& b) { return a.time0 < b.time0; });
  for (size_t k = 1; k < segments.size(); ++k)
    EXPECT_NEAR(segments[k].time0, segments[k - 1].time1, tolerance) << "segment " << k;
  return {segments.front().time0, segments.back().time1};
}

TEST(Traces, TranslatingTriangleGivesTheAnalyticCrossingTimes) {
  // Triangle (-0.5,-0.5) (0.5,-0.5) (0,0.5), moving by (4, 0, 0.3) per time unit from x = -2.
  // Along y = 0 it spans x in [-0.25, 0.25], so the vertical ray at (0.1, 0) is inside for
  // t in [(2.1 - 0.25) / 4, (2.1 + 0.25) / 4] = [0.4625, 0.5875].
  test::MeshData tri;
  tri.vertices = {{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0, 0.5, 0}};
  tri.triangles = {{0, 1, 2}};
  const auto motion = [](const Vec3& p, double t) { return p + Vec3(-2 + 4 * t, 0, 0.3 * t); };
  for (int count : {4, 11, 37}) {
    const auto tao = test::sample_motion(tri, uniform_sample_times(0.0, 1.0, count), motion);
    const std::vector<TraceSegment> segments = trace(*tao, {0.1, 0, 5}, {0, 0, -1});
    ASSERT_FALSE(segments.empty());
    const auto [enter, exit] = chained_time_range(segments, 1e-12);
    EXPECT_NEAR(enter, 0.4625, 0.4625 * 1e-9) << count << " samples";
    EXPECT_NEAR(exit, 0.5875, 0.5875 * 1e-9) << count << " samples";
    for (const TraceSegment& s : segments) {
      EXPECT_EQ(s.component, 0);
      // Depth along the ray from z = 5 to the plane z = 0.3 t.
      EXPECT_NEAR(s.depth0, 5 - 0.3 * s.time0, 1e-9);
      EXPECT_NEAR(s.depth1, 5 - 0.3 * s.time1, 1e-9);
    }
  }
}

TEST(Traces, EveryHitKnowsItsTime) {
  test::MeshData tri;
  tri.vertices = {{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0, 0.5, 0}};
  tri.triangles = {{0, 1, 2}};
  const auto tao = test::sample_motion(tri, uniform_sample_times(0.0, 1.0, 11), [](const Vec3& p, double t) {
    return p + Vec3(-2 + 4 * t, 0, 0.3 * t);
  });
  std::vector<TaoHit> hits;
  trace(*tao, {0.1, 0, 5}, {0, 0, -1}, &hits);
  // Two patch crossings (Eq. 5.3) and the samples t_i in between (triangles).
  int patches = 0, triangles = 0;
  for (const TaoHit& h : hits) {
    if (h.on_patch) {
      ++patches;
      EXPECT_NEAR(h.time, tao->times()[size_t(h.step)] + h.a * 0.1, 1e-15);
    } else {
      ++triangles;
      EXPECT_EQ(h.time, tao->times()[size_t(h.step)]);
      EXPECT_GT(h.time, 0.4625);
      EXPECT_LT(h.time, 0.5875);
    }
    EXPECT_NEAR(h.distance, 5 - 0.3 * h.time, 1e-9);
  }
  EXPECT_EQ(patches, 2);
  EXPECT_EQ(triangles, 1);  // t = 0.5 only
}

// A rectangle [0.2, 1.2] x [-0.1, 0.1] spinning about z at omega: the vertical ray at polar
// (rho, phi) sees it for phi - theta in [-asin(0.1 / rho), asin(0.1 / rho)].
double rod_trace_error(int samples) {
  test::MeshData rod;
  rod.vertices = {{0.2, -0.1, 0}, {1.2, -0.1, 0}, {1.2, 0.1, 0}, {0.2, 0.1, 0}};
  rod.triangles = {{0, 1, 2}, {0, 2, 3}};
  const double omega = kPi;  // half a turn per time unit
  const auto tao = test::sample_motion(rod, uniform_sample_times(0.0, 1.0, samples),
                                       [&](const Vec3& p, double t) { return test::rotate_z(p, omega * t); });
  const double rho = 0.7, phi = 1.0;
  const std::vector<TraceSegment> segments =
      trace(*tao, {rho * std::cos(phi), rho * std::sin(phi), 3}, {0, 0, -1});
  if (segments.empty()) return 1e9;
  const auto [enter, exit] = chained_time_range(segments, 1e-9);
  const double half = std::asin(0.1 / rho);
  return std::max(std::abs(enter - (phi - half) / omega), std::abs(exit - (phi + half) / omega));
}

TEST(Traces, RotatingRodConvergesToTheAnalyticTrace) {
  const double e9 = rod_trace_error(9), e17 = rod_trace_error(17), e33 = rod_trace_error(33),
               e129 = rod_trace_error(129);
  EXPECT_LT(e17, e9);
  EXPECT_LT(e33, e17);
  EXPECT_LT(e129, e33);
  EXPECT_LT(e129, 1e-4);
  // Linear interpolation of a rotation: the error falls with the square of the step.
  EXPECT_LT(e129, e33 / 8);
}

// §5.3.4 cuts segments at the multiples of dt. With the renderer's default step, the sample
// spacing of a uniformly sampled TAO, the cuts fall on the sample times, which every segment
// starts or ends at (it lies in one interval): each segment is then one fragment, not one plus
// a sliver of rounding error in the next cell (k dt and the sample time i / (N - 1) differ in
// the last bit). With a step that does not divide the intervals, the pieces of a segment still
// cover it exactly, cut at the multiples of dt.
TEST(Traces, ResamplingAtTheSampleSpacingLeavesNoSlivers) {
  const int samples = 100;
  const test::MeshData mesh = test::uv_sphere(8, 12, 1.0);
  const auto tao = test::sample_motion(mesh, uniform_sample_times(0.0, 1.0, samples),
                                       [](const Vec3& p, double t) {
                                         return test::rotate_z(p, 7.0 * t) + Vec3(2.0 * t - 1.0, 0, 0);
                                       });
  size_t segment_count = 0;
  for (int k = 0; k < 40; ++k) {
    const Vec3 origin(-1.2 + 0.06 * k, 0.05 * std::sin(double(k)), 5.0), direction(0, 0, -1);
    const std::vector<TraceSegment> segments = trace(*tao, origin, direction);
    segment_count += segments.size();
    for (const double step : {1.0 / (samples - 1), 0.0037}) {
      std::vector<FragmentTimes> fragments;
      resample_trace_times(segments, step, 0, fragments);
      std::vector<double> covered(segments.size(), 0.0);
      for (const FragmentTimes& f : fragments) {
        const TraceSegment& s = segments[size_t(f.segment)];
        covered[size_t(f.segment)] += f.time1 - f.time0;
        // Interior cuts lie on the grid; the first and last pieces end at the segment's ends.
        EXPECT_TRUE(f.time0 == s.time0 || f.time0 == f.cell * step);
        EXPECT_TRUE(f.time1 == s.time1 || f.time1 == (f.cell + 1.0) * step);
        if (s.time1 > s.time0) {
          EXPECT_GT(f.time1 - f.time0, 1e-9 * step);
        }
      }
      for (size_t i = 0; i < segments.size(); ++i)
        EXPECT_NEAR(covered[i], segments[i].time1 - segments[i].time0, 1e-15);
      if (step == 1.0 / (samples - 1)) {
        EXPECT_EQ(fragments.size(), segments.size());
      }
    }
  }
  EXPECT_GT(segment_count, 400u);
}

// The renderer takes the hits in Embree's order, some of them twice: the segments must be
// those of the sorted hits, field for field, components numbered alike.
TEST(Traces, SegmentsDoNotDependOnTheOrderOfTheHits) {
  const test::MeshData mesh = test::uv_sphere(6, 8, 1.0);
  const auto tao = test::sample_motion(mesh, uniform_sample_times(0.0, 1.0, 17),
                                       [](const Vec3& p, double t) {
                                         return test::rotate_z(test::rotate_y(p, 4.0 * t), 3.0 * t) +
                                                Vec3(1.5 * t - 0.75, 0, 0);
                                       });
  std::mt19937 random(11);
  size_t segment_count = 0;
  for (int k = 0; k < 60; ++k) {
    const Vec3 origin(-1.0 + 0.035 * k, 0.3 * std::sin(double(k)), 5.0), direction(0, 0, -1);
    std::vector<TaoHit> hits;
    const std::vector<TraceSegment> sorted = trace(*tao, origin, direction, &hits);
    segment_count += sorted.size();
    std::vector<TaoHit> shuffled = hits;
    for (size_t i = 0; i < hits.size(); i += 3) shuffled.push_back(hits[i]);  // repeats
    std::shuffle(shuffled.begin(), shuffled.end(), random);
    const std::vector<TraceSegment> segments = build_trace_segments(*tao, shuffled, origin, direction);
    ASSERT_EQ(segments.size(), sorted.size());
    for (size_t i = 0; i < sorted.size(); ++i) {
      const TraceSegment &a = sorted[i], &b = segments[i];
      EXPECT_EQ(a.triangle, b.triangle);
      EXPECT_EQ(a.interval, b.interval);
      EXPECT_EQ(a.component, b.component);
      EXPECT_EQ(a.time0, b.time0);
      EXPECT_EQ(a.time1, b.time1);
      EXPECT_EQ(a.depth0, b.depth0);
      EXPECT_EQ(a.depth1, b.depth1);
      EXPECT_EQ(a.barycentric0, b.barycentric0);
      EXPECT_EQ(a.barycentric1, b.barycentric1);
    }
  }
  EXPECT_GT(segment_count, 300u);
}

TEST(Traces, SharedEdgeHitAtASampleTimeIsCountedOnce) {
  // Square of two triangles split by the diagonal y = x, translating along x; at t = 0.5 (a
  // sample) the diagonal passes exactly through the ray at the origin.
  test::MeshData square;
  square.vertices = {{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}};
  square.triangles = {{0, 1, 2}, {0, 2, 3}};
  const auto tao = test::sample_motion(square, uniform_sample_times(0.0, 1.0, 5),
                                       [](const Vec3& p, double t) { return p + Vec3(-2 + 4 * t, 0, 0); });
  std::vector<TaoHit> hits;
  const std::vector<TraceSegment> segments = trace(*tao, {0, 0, 5}, {0, 0, -1}, &hits);
  ASSERT_EQ(segments.size(), 2u);
  const auto [enter, exit] = chained_time_range(segments, 1e-12);
  EXPECT_NEAR(enter, 0.375, 1e-12);
  EXPECT_NEAR(exit, 0.625, 1e-12);
  double duration = 0.0;
  std::set<int> components;
  for (const TraceSegment& s : segments) {
    duration += s.time1 - s.time0;
    components.insert(s.component);
    EXPECT_GT(s.time1 - s.time0, 0.1);
  }
  EXPECT_NEAR(duration, 0.25, 1e-12);  // no piece counted twice
  EXPECT_EQ(components.size(), 1u);    // connected through the shared edge
  // The raw hits do contain the same point several times (patches and triangles).
  int at_half = 0;
  for (const TaoHit& h : hits) at_half += std::abs(h.time - 0.5) < 1e-12;
  EXPECT_GE(at_half, 3);
}

// How many times the ray meets the mesh of `tao` at `time` (its corners interpolated linearly
// between samples, as the TVEs sweep them), in double precision.
int crossings_at(const TimeAggregateObject& tao, double time, const Vec3& origin,
                 const Vec3& direction) {
  const std::vector<double>& times = tao.times();
  const size_t i = size_t(std::upper_bound(times.begin(), times.end(), time) - times.begin()) - 1;
  const double r = (time - times[i]) / (times[i + 1] - times[i]);
  int count = 0;
  for (const auto& t : tao.triangles()) {
    Vec3 p[3];
    for (int c = 0; c < 3; ++c)
      p[c] = tao.position(int(i), t[c]) + r * (tao.position(int(i) + 1, t[c]) - tao.position(int(i), t[c]));
    const glm::dmat3 m(p[1] - p[0], p[2] - p[0], -direction);
    const Vec3 x = glm::inverse(m) * (origin - p[0]);  // (u, v, distance)
    count += x[0] >= 0 && x[1] >= 0 && x[0] + x[1] <= 1 && x[2] > 0;
  }
  return count;
}

TEST(Traces, NoHolesWhereRaysPassEdgesAndVerticesAtSampleTimes) {
  // Rays from an eye through points of edges (and vertices) of the sampled meshes, a hair to
  // either side: there the triangles and patches of a TVE's boundary meet, and the float and
  // double tests disagree on who is hit. At times in between, the segments covering a time
  // must be as many as the mesh's crossings of the ray at that time: a TVE without its
  // segment is a hole in the trace. A spinning rod (capped, so that rays graze the caps) and
  // a wobbling sphere with poles.
  const auto rod = test::spinning_rod(false);
  const auto sphere = test::sample_motion(test::uv_sphere(12, 24, 1.5), uniform_sample_times(0.0, 1.0, 30),
                                          [](const Vec3& p, double t) {
                                            const double wobble = 1.0 + 0.08 * std::sin(5.0 * p.z + 8.0 * t);
                                            return test::rotate_z(p * wobble, 1.5 * t) + Vec3(-1.0 + 2.0 * t, 0, 0);
                                          });
  std::mt19937 random(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const auto& tao : {rod, sphere}) {
    const TaoIntersector intersector(*tao);
    const Vec3 eye(0.3, -0.2, 10.0);
    int probes = 0, covered = 0;
    for (int probe = 0; probe < 4000; ++probe) {
      const int sample = 1 + int(unit(random) * (tao->sample_count() - 2));
      const auto& edge = tao->edges()[size_t(unit(random) * tao->edge_count())];
      const double s = probe % 4 == 0 ? 0.0 : unit(random);  // every fourth through a vertex
      const Vec3 a = tao->position(sample, edge[0]), b = tao->position(sample, edge[1]);
      const Vec3 point = a + s * (b - a);
      const Vec3 aside = glm::normalize(glm::cross(b - a, point - eye));
      const double offset = (int(probe / 4) % 3 - 1) * 1e-9;  // -1e-9, 0, 1e-9
      const Vec3 direction = point + offset * aside - eye;
      std::vector<TaoHit> hits;
      intersector.intersect_all(eye, direction, 0.0, 1e30, hits);
      const std::vector<TraceSegment> segments = build_trace_segments(*tao, hits, eye, direction);
      // Times in the two intervals around the sample, away from every segment's ends.
      for (int k = 0; k < 8; ++k) {
        const int interval = sample - 1 + k % 2;
        const double time = tao->times()[size_t(interval)] +
                            (0.02 + 0.96 * unit(random)) * (tao->times()[size_t(interval) + 1] -
                                                            tao->times()[size_t(interval)]);
        int covering = 0;
        bool at_an_end = false;
        for (const TraceSegment& g : segments) {
          at_an_end |= std::abs(g.time0 - time) < 1e-9 || std::abs(g.time1 - time) < 1e-9;
          covering += g.time0 < time && time < g.time1;
        }
        if (at_an_end) continue;
        const int crossings = crossings_at(*tao, time, eye, direction);
        EXPECT_EQ(covering, crossings) << "sample " << sample << " edge " << edge[0] << "-"
                                       << edge[1] << " s " << s << " offset " << offset
                                       << " time " << time;
        ++probes;
        covered += crossings > 0;
      }
    }
    EXPECT_GT(probes, 10000);
    EXPECT_GT(covered, probes / 2);
  }
}

TEST(Traces, OccludedFragmentsAreKeptAndMarked) {
  // A closed box translating across the ray: while the box covers the ray, the front face is
  // seen and the back face is hidden.
  const test::MeshData cube = test::box({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}, 2);
  const auto tao = test::sample_motion(cube, uniform_sample_times(0.0, 1.0, 9),
                                       [](const Vec3& p, double t) { return p + Vec3(-2 + 4 * t, 0, 0); });
  const Vec3 origin(0.05, 0.1, 5), direction(0, 0, -1);
  const std::vector<TraceSegment> segments = trace(*tao, origin, direction);
  std::vector<TraceFragment> fragments;
  resample_trace_segments(*tao, segments, origin, direction, 0.01, 0, fragments);
  mark_visible_fragments(fragments, 0.01);
  double visible = 0.0, hidden = 0.0;
  for (const TraceFragment& f : fragments) {
    EXPECT_LE(f.right.time - f.left.time, 0.01 + 1e-12);
    EXPECT_GE(f.left.time, 0.0);
    (f.visible ? visible : hidden) += f.right.time - f.left.time;
    // The side faces, parallel to the ray and to the motion, pass it in a single instant.
    if (f.right.time == f.left.time) continue;
    if (f.visible) EXPECT_NEAR(f.center.depth, 4.5, 1e-9);
    else EXPECT_NEAR(f.center.depth, 5.5, 1e-9);
    EXPECT_NEAR(glm::length(f.center.motion - Vec3(4, 0, 0)), 0.0, 1e-9);
  }
  // x = 0.05 is inside the box for t in [(2.05 - 0.5) / 4, (2.05 + 0.5) / 4].
  EXPECT_NEAR(visible, 0.25, 1e-9);
  EXPECT_NEAR(hidden, 0.25, 1e-9);
}

TEST(Traces, VisibilityIsTheNearestSurfaceAtTheCenterWithinEachCell) {
  // Random fragments in a few time cells, in small and large numbers (the small-ray, the
  // bucketed and the depth-sorted paths of mark_visible_times): a fragment is hidden exactly when
  // another fragment of its cell covers its center time at a depth in front of its center, and
  // candidates restrict the work, not the answer.
  uint64_t state = 12345;
  const auto uniform = [&]() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) / double(1ull << 53);
  };
  const double step = 0.1;
  for (int count : {3, 20, 64, 65, 300}) {
    for (int cells : {1, 4}) {
      std::vector<FragmentTimes> fragments(static_cast<size_t>(count));
      for (FragmentTimes& f : fragments) {
        f.cell = std::floor(uniform() * cells);
        f.time0 = (f.cell + uniform()) * step;
        f.time1 = std::min((f.cell + 1) * step, f.time0 + uniform() * 0.05);
        if (uniform() < 0.1) f.time1 = f.time0;  // a surface passing the ray in an instant
        f.center_time = 0.5 * (f.time0 + f.time1);
        f.depth0 = 1.0 + 4.0 * uniform();
        f.depth1 = f.depth0 + uniform() - 0.5;
        f.center_depth = 0.5 * (f.depth0 + f.depth1);
      }
      std::vector<uint8_t> candidates(fragments.size());
      for (uint8_t& c : candidates) c = uniform() < 0.5;
      std::vector<FragmentTimes> all = fragments, some = fragments;
      mark_visible_times(all);
      mark_visible_times(some, candidates.data());
      int hidden = 0;
      for (size_t a = 0; a < fragments.size(); ++a) {
        const FragmentTimes& f = fragments[a];
        bool expected = true;
        for (size_t b = 0; b < fragments.size(); ++b) {
          const FragmentTimes& g = fragments[b];
          if (b == a || g.cell != f.cell || f.center_time < g.time0 || f.center_time > g.time1) continue;
          const double x = g.time1 > g.time0 ? (f.center_time - g.time0) / (g.time1 - g.time0) : 0.5;
          if (g.depth0 + x * (g.depth1 - g.depth0) < f.center_depth - 1e-9 * std::max(1.0, f.center_depth))
            expected = false;
        }
        EXPECT_EQ(all[a].visible, expected) << count << " fragments, fragment " << a;
        if (candidates[a]) {
          EXPECT_EQ(some[a].visible, expected) << count << " fragments, fragment " << a;
        }
        hidden += !expected;
      }
      if (count >= 20) {
        EXPECT_GT(hidden, 0) << count;
      }
    }
  }
}

}  // namespace
}  // namespace impasto
