// scripts/bench embedding_tools: the level set, hair and feather tools (thesis §3.3.3) on
// 200-point strokes, one core. Goal: <= 2 ms per stroke with the proxy's mesh distance.
// Three fields: the analytic sphere (tens of ns per query), the same sphere at about 0.3 us per
// query (suffix _mesh_cost: a union with 62 concentric inner spheres that never win the
// minimum, the cost the Embree mesh distance had on this machine, METHODS.md), and the real
// proxy distance (suffix _mesh: ProxySignedDistance of a 30k-triangle geodesic sphere inscribed
// in the unit sphere, Table 3.1's largest proxy). Prints "name: value" lines: medians over 40
// strokes of each kind (wall time, and _cpu_ms this thread's CPU time, steadier on a shared
// machine), and the mean field queries per stroke (in all and by phase) to scale to other
// query costs. An argument runs only the figures whose name contains it (for profiling, e.g.
// `impasto_bench_embedding_tools leaving_mesh_ms`; figures are named by their _ms line).
#include "canvas/proxy_distance.h"
#include "embedding/analytic_fields.h"
#include "embedding/embedding_tools.h"
#include "median_seconds.h"
#include "../core/canvas/test_meshes.h"
#include "../core/embedding/stroke_turning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <random>
#include <string>
#include <vector>

using namespace impasto;

namespace {

Camera bench_camera() {
  BlenderCameraParams p;
  p.world_from_camera = Mat4(1.0);
  p.world_from_camera[3] = Vec4(0.0, 0.0, 5.0, 1.0);
  p.resolution_x = 1280;
  p.resolution_y = 720;
  p.clip_start = 0.1;
  p.clip_end = 100.0;
  return Camera::from_blender(p);
}

// A 200-point wavy stroke from `start` in direction `angle`, `length` pixels long.
PaintedStroke wavy_stroke(std::mt19937& rng, const Vec2& start, double angle, double length) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Vec2 along(std::cos(angle), std::sin(angle)), across(-along.y, along.x);
  const double amplitude = 0.1 * length * u(rng), waves = 0.5 + 1.5 * u(rng);
  PaintedStroke s;
  for (int i = 0; i < 200; ++i) {
    const double f = i / 199.0;
    s.pixel.push_back(start + f * length * along +
                      amplitude * std::sin(6.283185307179586 * waves * f) * across);
    s.pressure.push_back(0.5 + 0.5 * std::sin(3.14159 * f));
  }
  s.width_px = 12.0;
  return s;
}

double thread_cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Measured {
  double median_ms;
  double median_cpu_ms;  // this thread's CPU time: the machine is shared, wall time is noisy
  double queries;
  double trace_queries, refinement_queries, solve_queries;  // means per stroke, by phase
  double iterations;                                         // mean L-BFGS iterations
  double evaluations;                                        // mean objective evaluations
};

Measured measure(const std::vector<PaintedStroke>& strokes,
                 const std::function<EmbeddingResult(const PaintedStroke&)>& embed) {
  std::vector<double> ms, cpu_ms;
  Measured m{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  for (const PaintedStroke& s : strokes) {
    EmbeddingStats stats;
    std::vector<double> cpu;
    ms.push_back(1e3 * bench::median_seconds(3, [&] {
      const double start = thread_cpu_seconds();
      stats = embed(s).stats;
      cpu.push_back(thread_cpu_seconds() - start);
    }));
    std::sort(cpu.begin(), cpu.end());
    cpu_ms.push_back(1e3 * cpu[cpu.size() / 2]);
    m.queries += double(stats.field_queries);
    m.trace_queries += double(stats.trace_queries);
    m.refinement_queries += double(stats.refinement_queries);
    m.solve_queries += double(stats.solve_queries);
    m.iterations += double(stats.solver_iterations);
    m.evaluations += double(stats.objective_evaluations);
  }
  std::sort(ms.begin(), ms.end());
  std::sort(cpu_ms.begin(), cpu_ms.end());
  m.median_ms = ms[ms.size() / 2];
  m.median_cpu_ms = cpu_ms[cpu_ms.size() / 2];
  const double count = double(strokes.size());
  m.queries /= count, m.trace_queries /= count, m.refinement_queries /= count;
  m.solve_queries /= count, m.iterations /= count, m.evaluations /= count;
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string only = argc > 1 ? argv[1] : "";
  const auto wanted = [&](const std::string& figure) { return figure.find(only) != std::string::npos; };
  const Camera camera = bench_camera();
  const SphereField sphere(Vec3(0.0), 1.0);
  std::vector<SphereField> layers{sphere};
  for (int k = 0; k < 62; ++k) layers.emplace_back(Vec3(0.0), 0.01 + 0.01 * k);
  const SphereUnionField costly(layers);
  const ProxySignedDistance mesh(test::geodesic_sphere(39, 1.0, 0.0).mesh());  // 30420 triangles

  // Field query cost, measured.
  double sink = 0.0;
  const auto query_ns = [&](const CanvasField& field) {
    const int count = 200000;
    return 1e9 / count * bench::median_seconds(5, [&] {
      for (int i = 0; i < count; ++i) sink += field.value(Vec3(0.3 + 1e-6 * i, 0.2, 1.1));
    });
  };

  // Strokes: inside the silhouette (the sphere is about 280 px across at this distance),
  // leaving it, and hairs / feathers from the surface outwards.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Vec2 centre(640.0, 360.0);
  const double radius_px = camera.project(Vec3(1.0, 0.0, 0.0)).pixel.x - centre.x;
  std::vector<PaintedStroke> inside, leaving, hairs;
  for (int k = 0; k < 40; ++k) {
    const double a = 6.283185307179586 * u(rng);
    inside.push_back(wavy_stroke(rng, centre - 0.5 * radius_px * Vec2(std::cos(a), std::sin(a)), a, radius_px));
    leaving.push_back(wavy_stroke(rng, centre + 0.3 * radius_px * Vec2(std::cos(a), std::sin(a)), a, 1.2 * radius_px));
    hairs.push_back(wavy_stroke(rng, centre + 0.5 * radius_px * Vec2(std::cos(a), std::sin(a)), a + 0.5 * (u(rng) - 0.5), 0.4 * radius_px));
  }
  CrossLevelTool cross;
  cross.level_start = 0.0;
  cross.level_end = 0.3;

  const struct { const char* suffix; const CanvasField* field; } fields[] = {{"", &sphere}, {"_mesh_cost", &costly}, {"_mesh", &mesh}};
  for (const auto& [suffix, field] : fields) {
    const std::string s = suffix;
    if (wanted("field" + s + "_query_ns")) std::printf("field%s_query_ns: %.1f\n", suffix, query_ns(*field));
    const auto report = [&](const std::string& name, const Measured& m) {
      std::printf("%s%s_ms: %.3f\n", name.c_str(), s.c_str(), m.median_ms);
      std::printf("%s%s_cpu_ms: %.3f\n", name.c_str(), s.c_str(), m.median_cpu_ms);
      std::printf("%s%s_queries: %.0f\n", name.c_str(), s.c_str(), m.queries);
      std::printf("%s%s_queries_trace_refine_solve: %.0f %.0f %.0f\n", name.c_str(), s.c_str(),
                  m.trace_queries, m.refinement_queries, m.solve_queries);
      std::printf("%s%s_iterations: %.1f\n", name.c_str(), s.c_str(), m.iterations);
      std::printf("%s%s_evaluations: %.1f\n", name.c_str(), s.c_str(), m.evaluations);
    };
    const auto run = [&](const std::string& name, const std::vector<PaintedStroke>& strokes,
                         const std::function<EmbeddingResult(const PaintedStroke&)>& embed) {
      if (wanted(name + s + "_ms")) report(name, measure(strokes, embed));
    };
    run("embed_level_set", inside, [&](const PaintedStroke& p) { return embed_level_set(*field, camera, p, {}); });
    run("embed_level_set_leaving", leaving, [&](const PaintedStroke& p) { return embed_level_set(*field, camera, p, {}); });
    // Smoothness kept off the silhouette: the largest turning angle of any leaving stroke.
    if (wanted("embed_level_set_leaving" + s + "_largest_turn_deg")) {
      double largest_turn_deg = 0.0;
      for (const PaintedStroke& p : leaving)
        for (const EmbeddedStroke& e : embed_level_set(*field, camera, p, {}).strokes)
          largest_turn_deg = std::max(largest_turn_deg, test::largest_turn(e.position) * 180.0 / 3.141592653589793);
      std::printf("embed_level_set_leaving%s_largest_turn_deg: %.2f\n", suffix, largest_turn_deg);
    }
    run("embed_hair", hairs, [&](const PaintedStroke& p) { return embed_hair(*field, camera, p, cross); });
    run("embed_feather", hairs, [&](const PaintedStroke& p) { return embed_feather(*field, camera, p, cross); });
  }
  if (sink == 12345.0) std::printf("\n");
  return 0;
}
