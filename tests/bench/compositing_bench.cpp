// scripts/bench compositing: per-pixel compositing of the synthetic Portrait-scale painting
// (thesis Table 2.1: 19M fragments, 662 per pixel at most, mixed order 17 s on one CPU core,
// 1.1 s on a GTX 480). All fragments are rasterised once, in paint order, into an A-buffer of
// the whole frame; then, in one process on the same fragments, every pixel is composited by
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
#include "composite/a_buffer.h"
#include "composite/mixed_order.h"
#include "render/frame_renderer.h"
#include "stroke/stamping.h"
#include "median_seconds.h"
#include "synthetic_painting.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

using namespace impasto;
using impasto::bench::median_seconds;

namespace {

// Runs composite(fragments, count, scratch) -> Vec4f for every pixel of `buffer` in parallel
// rows, storing the results in `out`.
template <typename Scratch, typename Composite>
void composite_every_pixel(const TileABuffer& buffer, ImageRGBA& out, Composite&& composite) {
  tbb::enumerable_thread_specific<Scratch> scratch;
  const PixelRect& rect = buffer.rect();
  tbb::parallel_for(tbb::blocked_range<int>(0, rect.height, 4), [&](const tbb::blocked_range<int>& rows) {
    Scratch& local = scratch.local();
    for (int y = rows.begin(); y != rows.end(); ++y)
      for (int x = 0; x < rect.width; ++x)
        out.at(x, y) = composite(buffer.pixel_begin(x, y), buffer.pixel_count(x, y), local);
  });
}

// Sorts the fragments of a pixel by key(fragment) and composites them front to back.
struct SortScratch {
  std::vector<std::pair<float, uint32_t>> keys;
};
template <typename Key>
Vec4f sort_and_over(const MixedOrderFragment* fragments, size_t count, SortScratch& scratch,
                    Key&& key) {
  auto& keys = scratch.keys;
  keys.resize(count);
  for (size_t i = 0; i < count; ++i) keys[i] = {key(fragments[i]), uint32_t(i)};
  std::sort(keys.begin(), keys.end());
  Vec3f color(0.0f);
  float transmittance = 1.0f;
  for (const auto& k : keys) {
    const MixedOrderFragment& f = fragments[k.second];
    color += transmittance * f.color;
    transmittance *= 1.0f - f.alpha;
  }
  return Vec4f(color, 1.0f - transmittance);
}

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

std::vector<uint32_t> splats_in_paint_order(const SplatList& splats) {
  std::vector<uint32_t> order(splats.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return splats[a].stroke_number < splats[b].stroke_number;
  });
  return order;
}

// One mixed-order frame of the Bee-scale painting under the default memory budget.
void bee_scale_frame(const std::vector<Brush>& brushes, const SplatShading& shading) {
  const bench::SyntheticPainting bee = bench::make_bee_scale_painting();
  const SplatList splats = stamp_strokes(bee.strokes, bee.camera, StampingSettings{}).splats;
  const FragmentCount count = count_fragments(splats, splats_in_paint_order(splats), shading, bee.camera);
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
  const std::vector<uint32_t> paint_order = splats_in_paint_order(splats);
  const PixelRect frame{0, 0, painting.camera.width(), painting.camera.height()};
  TileABuffer buffer;
  buffer.fill(splats, paint_order.data(), paint_order.data() + paint_order.size(), shading, frame);
  size_t max_per_pixel = 0;
  for (int y = 0; y < frame.height; ++y)
    for (int x = 0; x < frame.width; ++x) max_per_pixel = std::max(max_per_pixel, buffer.pixel_count(x, y));

  ImageRGBA out(frame.width, frame.height);
  const double sort_over_s = median_seconds(5, [&] {
    composite_every_pixel<SortScratch>(buffer, out, [](const MixedOrderFragment* f, size_t n, SortScratch& s) {
      return sort_and_over(f, n, s, [](const MixedOrderFragment& g) { return g.depth; });
    });
  });
  const double offset_per_stroke = RenderSettings{}.depth_offset_per_stroke;
  const double depth_offset_s = median_seconds(5, [&] {
    composite_every_pixel<SortScratch>(buffer, out, [&](const MixedOrderFragment* f, size_t n, SortScratch& s) {
      return sort_and_over(f, n, s, [&](const MixedOrderFragment& g) {
        return float(double(g.depth) - offset_per_stroke * double(g.stroke_number));
      });
    });
  });
  const MixedOrderSettings mixed;
  const double mixed_order_s = median_seconds(5, [&] {
    composite_every_pixel<MixedOrderWorkspace>(buffer, out, [&](const MixedOrderFragment* f, size_t n, MixedOrderWorkspace& w) {
      return mixed_order_composite(f, n, mixed, w).color;
    });
  });
  RenderSettings frame_settings;
  frame_settings.method = CompositeMethod::MixedOrder;
  const double mixed_order_frame_s = median_seconds(5, [&] {
    FrameRenderer renderer(painting.camera, painting.strokes, brushes, std::nullopt, frame_settings);
    renderer.render();
  });

  std::printf("resolution: %dx%d\n", frame.width, frame.height);
  std::printf("splats: %zu\n", splats.size());
  std::printf("fragments: %zu\n", buffer.fragment_count());
  std::printf("max_fragments_per_pixel: %zu\n", max_per_pixel);
  std::printf("sort_over_s: %.4f\n", sort_over_s);
  std::printf("depth_offset_s: %.4f\n", depth_offset_s);
  std::printf("mixed_order_s: %.4f\n", mixed_order_s);
  std::printf("mixed_order_frame_s: %.4f\n", mixed_order_frame_s);
  return 0;
}
