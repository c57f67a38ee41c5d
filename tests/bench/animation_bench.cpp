// scripts/bench animation: configuration-space interpolation (50 keys in a 30-D configuration
// space: the per-key-set precompute and one evaluation of the weights at a new point) and one
// animation frame: skinning plus key weights for 20k strokes / 200k points in 10 keyed layers
// (5 position keys + opacity each) on a ~10k-vertex proxy, multithreaded.
// Prints "name: value" lines; timings are medians of several runs.
#include "animation/configuration_interpolation.h"
#include "animation/keyed_points.h"
#include "animation/skinning.h"
#include "animation/temporal_keys.h"
#include "median_seconds.h"
#include "../core/animation/proxy_meshes.h"

#include <chrono>

#include <tbb/global_control.h>

#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <memory>
#include <string>
#include <random>
#include <vector>

using namespace impasto;
using impasto::bench::median_seconds;

namespace {

Eigen::MatrixXd random_matrix(int rows, int cols, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m(r, c) = u(rng);
  return m;
}

struct Layer {
  std::vector<std::vector<Vec3f>> slots;  // rest positions per value slot (slot 0 = as painted)
  std::vector<double> opacity;            // per slot
  std::vector<int> key_slot;              // configuration key -> slot
  ConfigurationInterpolator interpolator;
  TemporalTrack temporal;
  SkinBinding binding;
  std::vector<Vec3f> posed;
};

}  // namespace

int main(int argc, char** argv) {
  // --threads N limits TBB (default: all cores).
  std::unique_ptr<tbb::global_control> threads;
  if (argc == 3 && std::string(argv[1]) == "--threads")
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    size_t(std::atoi(argv[2])));
  std::mt19937 rng(1);
  constexpr int dims = 30;

  // --- Interpolation: 50 keys, 30-D ------------------------------------------------------
  const Eigen::MatrixXd keys = random_matrix(50, dims, rng);
  const double precompute_s = median_seconds(5, [&] { ConfigurationInterpolator interpolator(keys); });
  const ConfigurationInterpolator interpolator(keys);
  std::vector<Eigen::VectorXd> queries;
  for (int q = 0; q < 1000; ++q) {
    // Points among the keys: a random convex mix of three keys plus noise.
    std::uniform_int_distribution<int> pick(0, 49);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double a = u(rng), b = u(rng) * (1.0 - a);
    queries.push_back(a * keys.row(pick(rng)).transpose() + b * keys.row(pick(rng)).transpose() +
                      (1.0 - a - b) * keys.row(pick(rng)).transpose() + 0.05 * random_matrix(dims, 1, rng));
  }
  double sink = 0.0;
  const double weights_s = median_seconds(9, [&] {
    for (const Eigen::VectorXd& x : queries) sink += interpolator.weights(x)(0);
  }) / double(queries.size());

  // --- One animation frame ---------------------------------------------------------------
  const test::TriangleMesh mesh = test::cylinder(0.5, 4.0, 100, 100);  // 10002 vertices
  const SkinningProxy proxy(mesh.vertices, mesh.triangles);
  constexpr int layer_count = 10, strokes_per_layer = 2000, points_per_stroke = 10, slot_count = 5;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Layer> layers;
  double binding_s = 0.0;
  for (int l = 0; l < layer_count; ++l) {
    std::vector<Vec3f> painted;
    for (int s = 0; s < strokes_per_layer; ++s) {
      const double angle = 6.283185307 * u(rng), z = 0.2 + 3.6 * u(rng), radius = 0.5 + 0.1 * u(rng);
      for (int p = 0; p < points_per_stroke; ++p)
        painted.emplace_back(radius * std::cos(angle + 0.01 * p), radius * std::sin(angle + 0.01 * p), z + 0.01 * p);
    }
    std::vector<std::vector<Vec3f>> slots(slot_count, painted);
    for (int k = 1; k < slot_count; ++k)
      for (Vec3f& p : slots[size_t(k)]) p += Vec3f(0.02f * float(k), 0.0f, 0.01f);
    // 5 configuration keys (one per slot) in the 30-D space, and a temporal track on half the
    // layers (sentinel, two keys, sentinel).
    std::vector<TemporalKey> temporal;
    if (l % 2 == 0) temporal = {{0.0, -1, true}, {10.0, 1, false}, {20.0, 3, false}, {30.0, -1, true}};
    const auto start = std::chrono::steady_clock::now();
    SkinBinding binding = proxy.bind(painted);
    binding_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    layers.push_back(Layer{std::move(slots), {1.0, 0.8, 0.6, 0.4, 0.2}, {0, 1, 2, 3, 4},
                           ConfigurationInterpolator(random_matrix(slot_count, dims, rng)),
                           TemporalTrack(std::move(temporal), slot_count), std::move(binding),
                           std::vector<Vec3f>(painted.size())});
  }
  size_t point_count = 0;
  for (const Layer& layer : layers) point_count += layer.binding.point_count();

  const Eigen::VectorXd configuration = 0.3 * random_matrix(dims, 1, rng);
  int frame = 0;
  double opacity_sum = 0.0;
  const std::clock_t cpu_start = std::clock();
  const double frame_s = median_seconds(21, [&] {
    ++frame;
    const std::vector<Affine3> transforms =
        proxy.vertex_transforms(test::bent(mesh.vertices, 2.0, 0.02 * (frame % 40)));
    for (Layer& layer : layers) {
      const Eigen::VectorXd slot = slot_weights(layer.interpolator.weights(configuration), layer.key_slot, slot_count);
      const Eigen::VectorXd w = layer.temporal.blend(double(frame % 40), slot);
      opacity_sum += keyed_opacity(w, layer.opacity);
      std::vector<const Vec3f*> slots;
      for (const auto& s : layer.slots) slots.push_back(s.data());
      pose_keyed_points(w, slots, layer.binding, transforms, layer.posed.data());
    }
  });
  // CPU time of all threads per frame: on a machine shared with other work, wall time over-
  // states the cost; on two idle cores a frame takes about half of this.
  const double frame_cpu_s = double(std::clock() - cpu_start) / CLOCKS_PER_SEC / 21.0;
  // The pose itself (bent vertices) is made inside the timing, as a depsgraph export would be
  // outside it; measure it alone to subtract.
  const double pose_s = median_seconds(21, [&] { sink += test::bent(mesh.vertices, 2.0, 0.3)[0].x; });

  // The two halves of the frame, for the record.
  const std::vector<Vec3> bent_vertices = test::bent(mesh.vertices, 2.0, 0.3);
  std::vector<Affine3> transforms;
  const double transforms_s = median_seconds(21, [&] { transforms = proxy.vertex_transforms(bent_vertices); });
  const double keyed_s = median_seconds(21, [&] {
    for (Layer& layer : layers) {
      std::vector<const Vec3f*> slots;
      for (const auto& s : layer.slots) slots.push_back(s.data());
      pose_keyed_points(Eigen::VectorXd::Constant(slot_count, 1.0 / slot_count), slots, layer.binding,
                        transforms, layer.posed.data());
    }
  });

  std::printf("interp_keys: 50\n");
  std::printf("interp_dimensions: %d\n", dims);
  std::printf("interp_precompute_ms: %.3f\n", 1e3 * precompute_s);
  std::printf("interp_weights_us: %.2f\n", 1e6 * weights_s);
  std::printf("proxy_vertices: %d\n", proxy.vertex_count());
  std::printf("layers: %d\n", layer_count);
  std::printf("strokes: %d\n", layer_count * strokes_per_layer);
  std::printf("points: %zu\n", point_count);
  std::printf("skin_binding_ms: %.2f\n", 1e3 * binding_s);
  std::printf("animation_frame_ms: %.3f\n", 1e3 * (frame_s - pose_s));
  std::printf("animation_frame_cpu_ms: %.3f\n", 1e3 * frame_cpu_s);
  std::printf("vertex_transforms_ms: %.3f\n", 1e3 * transforms_s);
  std::printf("keyed_points_all_slots_ms: %.3f\n", 1e3 * keyed_s);
  std::printf("(checksum: %g)\n", sink + opacity_sum + double(layers[0].posed[0].x));
  return 0;
}
