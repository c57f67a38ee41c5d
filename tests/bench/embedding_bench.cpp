// scripts/bench embedding: the implicit canvas and the stroke embedding of thesis ch. 3.
// Prints "name: value" lines, one function per figure.
//   sdf_queries_per_s   f_proxy and ∇f_proxy (§3.3.4) per second on one core, for a closed
//                       30k-triangle proxy (Table 3.1's largest), points near the surface in
//                       stroke-like runs (levels within ±0.1 of a unit-radius proxy).
#include "canvas/proxy_distance.h"
#include "../core/canvas/test_meshes.h"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <initializer_list>
#include <random>
#include <string>
#include <vector>

using namespace impasto;

namespace {

// A bumpy geodesic sphere of 20 * 39² = 30420 triangles (edges about 0.027 long).
constexpr int kProxyFrequency = 39;
constexpr double kProxyNoise = 0.08;

const ProxyMesh& bench_proxy_mesh() {
  static const ProxyMesh mesh = test::geodesic_sphere(kProxyFrequency, 1.0, kProxyNoise).mesh();
  return mesh;
}

// 3000 strokes of 64 points, steps of 0.01 (about a third of a triangle edge), each at a level
// drawn from [-level, level].
std::vector<Vec3> stroke_points(double level) {
  std::mt19937 rng(7);
  return test::stroke_runs_near_sphere(rng, 3000, 64, 0.01, level, [](const Vec3& d) {
    return 1.0 + test::sphere_noise(d, kProxyNoise);
  });
}

double thread_cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Distance + gradient queries per second on one core (this thread, no parallelism), in stroke
// order: the median over runs of the thread's CPU time (the machine is shared, so wall time
// would count other programs).
double queries_per_s(const ProxySignedDistance& proxy, const std::vector<Vec3>& points) {
  double checksum = 0.0;
  std::vector<double> seconds;
  for (int run = 0; run < 9; ++run) {
    const double start = thread_cpu_seconds();
    for (const Vec3& p : points) {
      const FieldSample s = proxy.sample(p);
      checksum += s.value + s.gradient.x;
    }
    seconds.push_back(thread_cpu_seconds() - start);
  }
  if (checksum == 12345.678) std::printf("#\n");  // keeps the loop
  std::sort(seconds.begin(), seconds.end());
  return double(points.size()) / seconds[seconds.size() / 2];
}

void print_proxy() {
  std::printf("proxy_triangles: %d\n", bench_proxy_mesh().topology().triangle_count);
  std::printf("proxy_topology: %s\n", bench_proxy_mesh().topology().describe().c_str());
}

void print_sdf_queries_per_s() {
  const ProxySignedDistance proxy(bench_proxy_mesh());
  const std::vector<Vec3> points = stroke_points(0.1);
  std::printf("sdf_query_points: %zu\n", points.size());
  std::printf("sdf_queries_per_s: %.0f\n", queries_per_s(proxy, points));
}

// The same runs on the surface and at levels within ±0.02: the work per query grows with the
// distance to the surface.
void print_sdf_queries_per_s_by_level() {
  const ProxySignedDistance proxy(bench_proxy_mesh());
  std::printf("sdf_queries_per_s_level_0: %.0f\n", queries_per_s(proxy, stroke_points(0.0)));
  std::printf("sdf_queries_per_s_levels_0.02: %.0f\n", queries_per_s(proxy, stroke_points(0.02)));
}

// Embree's rtcPointQuery with the same closest-point test and previous-answer radius, for
// reference (shared/METHODS.md: about 750k per second on a 20k-triangle mesh).
void print_sdf_queries_per_s_embree_point_query() {
  const ProxySignedDistance proxy(bench_proxy_mesh(), ClosestPointMethod::EmbreePointQuery);
  std::printf("sdf_queries_per_s_embree_point_query: %.0f\n", queries_per_s(proxy, stroke_points(0.1)));
}

}  // namespace

// With an argument, only the figure of that name (e.g. sdf_queries_per_s_level_0), for
// profiling one of them.
int main(int argc, char** argv) {
  const std::string only = argc > 1 ? argv[1] : "";
  auto wanted = [&](std::initializer_list<const char*> names) {
    return only.empty() || std::find(names.begin(), names.end(), only) != names.end();
  };
  print_proxy();
  if (wanted({"sdf_queries_per_s"})) print_sdf_queries_per_s();
  if (wanted({"sdf_queries_per_s_level_0", "sdf_queries_per_s_levels_0.02"})) print_sdf_queries_per_s_by_level();
  if (wanted({"sdf_queries_per_s_embree_point_query"})) print_sdf_queries_per_s_embree_point_query();
  return 0;
}
