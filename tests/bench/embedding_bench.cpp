// scripts/bench embedding: the implicit canvas and the stroke embedding of thesis ch. 3.
// Prints "name: value" lines, one function per figure; timings are medians of several runs.
//   sdf_queries_per_s   f_proxy and ∇f_proxy (§3.3.4) per second on one core, for a closed
//                       30k-triangle proxy (Table 3.1's largest), points near the surface in
//                       stroke-like runs.
#include "canvas/proxy_distance.h"
#include "median_seconds.h"
#include "../core/canvas/test_meshes.h"

#include <tbb/task_arena.h>

#include <cstdio>
#include <random>
#include <vector>

using namespace impasto;
using impasto::bench::median_seconds;

namespace {

// A bumpy geodesic sphere of 20 * 39² = 30420 triangles.
constexpr int kProxyFrequency = 39;
constexpr double kProxyNoise = 0.08;

// Points in strokes of 64 points, steps of 0.01 (about a third of a triangle edge), levels
// within ±0.1 of the surface.
std::vector<Vec3> stroke_points(int runs) {
  std::mt19937 rng(7);
  return test::stroke_runs_near_sphere(rng, runs, 64, 0.01, 0.1, [](const Vec3& d) {
    return 1.0 + test::sphere_noise(d, kProxyNoise);
  });
}

// Distance + gradient queries per second, single-threaded, in stroke order.
double sdf_queries_per_s(const ProxySignedDistance& proxy, const std::vector<Vec3>& points) {
  double checksum = 0.0;
  tbb::task_arena one_core(1);
  const double seconds = median_seconds(7, [&] {
    one_core.execute([&] {
      for (const Vec3& p : points) {
        const FieldSample s = proxy.sample(p);
        checksum += s.value + s.gradient.x;
      }
    });
  });
  if (checksum == 12345.678) std::printf("#\n");  // keeps the loop
  return double(points.size()) / seconds;
}

void print_sdf_figures() {
  const test::MeshArrays arrays = test::geodesic_sphere(kProxyFrequency, 1.0, kProxyNoise);
  const ProxyMesh mesh = arrays.mesh();
  const std::vector<Vec3> points = stroke_points(3000);
  const ProxySignedDistance proxy(mesh);
  const ProxySignedDistance reference(mesh, ClosestPointMethod::EmbreePointQuery);
  std::printf("proxy_triangles: %d\n", mesh.topology().triangle_count);
  std::printf("proxy_topology: %s\n", mesh.topology().describe().c_str());
  std::printf("sdf_query_points: %zu\n", points.size());
  std::printf("sdf_queries_per_s: %.0f\n", sdf_queries_per_s(proxy, points));
  std::printf("sdf_queries_per_s_embree_point_query: %.0f\n", sdf_queries_per_s(reference, points));
}

}  // namespace

int main() {
  print_sdf_figures();
  return 0;
}
