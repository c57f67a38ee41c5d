// scripts/bench compositing: per-pixel compositing of the synthetic Portrait-scale painting
// (thesis Table 2.1: 19M fragments, 662 per pixel at most, mixed order 17 s on one CPU core,
// 1.1 s on a GTX 480). All fragments are rasterised once, in paint order, and kept
// (compositing_methods.h); then, in one process on the same fragments, every pixel is composited by
//   sort_over_s     a plain per-pixel depth sort and front-to-back over (the floor),
//   depth_offset_s  a per-pixel sort by offset depth z - c s (Eq. 2.3) and over,
//   mixed_order_s   mixed_order_composite (§2.2.5, default settings),
// and mixed_order_frame_s is a whole FrameRenderer frame with the MixedOrder method
// (stamping, rasterisation into tile A-buffers, compositing). Then a Bee-scale painting
// (Table 2.1: 118M fragments, 5002 per pixel; 162 s on one core, 9.8 s on a GTX 480) renders
// one mixed-order frame under the default fragment memory budget: bee_frame_s and the
// frame's peak resident memory, bee_peak_rss_mib. Prints "name: value" lines; timings are
// medians of several runs (the Bee frame: one), all on TBB's threads. With the argument
// `portrait` only the Portrait-scale figures are measured (quicker, for comparing builds).
#include "compositing_methods.h"
#include "composite/a_buffer.h"
#include "composite/mixed_order.h"
#include "render/frame_renderer.h"
#include "stroke/stamping.h"
#include "median_seconds.h"
#include "synthetic_painting.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

using namespace impasto;
using impasto::bench::median_seconds;

namespace {

// The fragments of every pixel, counted one small tile at a time so that memory stays
// bounded whatever the painting.
struct FragmentCount {
  size_t total = 0;
  size_t max_per_pixel = 0;
};
FragmentCount count_fragments(const SplatList& splats, const std::vector<uint32_t>& order,
                              const SplatShading& shading, const Camera& camera) {
  const TileGrid grid(PixelRect{0, 0, camera.width(), camera.height()}, 16);
  const TileBins bins = bin_splats_to_tiles(splats, FrameVector<uint32_t>(order.begin(), order.end()), grid);
  tbb::enumerable_thread_specific<TileABuffer> buffers;
  std::atomic<size_t> total{0}, max_per_pixel{0};
  parallel_for_tiles(0, grid.tile_count(), [&](int tile) {
    TileABuffer& buffer = buffers.local();
    buffer.fill(splats, bins.begin(tile), bins.end(tile), shading, grid.tile(tile));
    size_t most = 0;
    for (int y = 0; y < buffer.rect().height; ++y)
      for (int x = 0; x < buffer.rect().width; ++x) most = std::max(most, buffer.pixel_count(x, y));
    total += buffer.fragment_count();
    for (size_t seen = max_per_pixel; seen < most && !max_per_pixel.compare_exchange_weak(seen, most);) {}
  });
  return {total, max_per_pixel};
}

// Starts a new peak of the resident set (Linux: clear_refs 5), and reads it (VmHWM), MiB.
void reset_peak_rss() { std::ofstream("/proc/self/clear_refs") << "5"; }
double peak_rss_mib() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
  return -1.0;
}

// One mixed-order frame of the Bee-scale painting under the default memory budget.
void bee_scale_frame(const std::vector<Brush>& brushes, const SplatShading& shading) {
  const bench::SyntheticPainting bee = bench::make_bee_scale_painting();
  const SplatList splats = stamp_strokes(bee.strokes, bee.camera, StampingSettings{}).splats;
  const FragmentCount count = count_fragments(splats, bench::splats_in_paint_order(splats), shading, bee.camera);
  RenderSettings settings;
  settings.method = CompositeMethod::MixedOrder;
  reset_peak_rss();
  const double bee_frame_s = median_seconds(1, [&] {
    FrameRenderer renderer(bee.camera, bee.strokes, brushes, std::nullopt, settings);
    renderer.render();
  });
  std::printf("bee_strokes: %d\n", bee.strokes.stroke_count());
  std::printf("bee_splats: %zu\n", splats.size());
  std::printf("bee_fragments: %zu\n", count.total);
  std::printf("bee_max_fragments_per_pixel: %zu\n", count.max_per_pixel);
  std::printf("bee_fragment_memory_budget_mib: %zu\n", settings.fragment_memory_budget >> 20);
  std::printf("bee_frame_s: %.4f\n", bee_frame_s);
  std::printf("bee_peak_rss_mib: %.0f\n", peak_rss_mib());
}
}  // namespace

int main(int argc, char** argv) {
  const bool portrait_only = argc > 1 && std::string(argv[1]) == "portrait";
  const bench::SyntheticPainting painting = bench::make_portrait_scale_painting();
  const std::vector<Brush> brushes{Brush::soft_round()};
  SplatShading shading;
  shading.brushes = &brushes;
  // First, while the process is small: the Bee frame's peak memory is its own.
  if (!portrait_only) bee_scale_frame(brushes, shading);

  const SplatList splats = stamp_strokes(painting.strokes, painting.camera, StampingSettings{}).splats;
  const PixelRect frame{0, 0, painting.camera.width(), painting.camera.height()};
  const bench::FrameFragments fragments = bench::rasterize_frame(splats, shading, frame);

  ImageRGBA out(frame.width, frame.height);
  const double sort_over_s = median_seconds(5, [&] { bench::composite_sort_over(fragments, out); });
  const double offset_per_stroke = RenderSettings{}.depth_offset_per_stroke;
  const double depth_offset_s = median_seconds(5, [&] {
    bench::composite_depth_offset(fragments, offset_per_stroke, out);
  });
  const MixedOrderSettings mixed;
  const double mixed_order_s = median_seconds(5, [&] {
    bench::composite_mixed_order(fragments, mixed, out);
  });
  RenderSettings frame_settings;
  frame_settings.method = CompositeMethod::MixedOrder;
  const double mixed_order_frame_s = median_seconds(5, [&] {
    FrameRenderer renderer(painting.camera, painting.strokes, brushes, std::nullopt, frame_settings);
    renderer.render();
  });

  std::printf("resolution: %dx%d\n", frame.width, frame.height);
  std::printf("splats: %zu\n", splats.size());
  std::printf("fragments: %zu\n", fragments.fragment_count());
  std::printf("max_fragments_per_pixel: %zu\n", fragments.max_fragments_per_pixel());
  std::printf("sort_over_s: %.4f\n", sort_over_s);
  std::printf("depth_offset_s: %.4f\n", depth_offset_s);
  std::printf("mixed_order_s: %.4f\n", mixed_order_s);
  std::printf("mixed_order_frame_s: %.4f\n", mixed_order_frame_s);
  return 0;
}
