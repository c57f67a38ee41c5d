// scripts/bench compositing: per-pixel compositing of the synthetic Portrait-scale painting
// (thesis Table 2.1: 19M fragments, 662 per pixel at most, mixed order 17 s on one CPU core,
// 1.1 s on a GTX 480). All fragments are rasterised once, in paint order, into an A-buffer of
// the whole frame; then, in one process on the same fragments, every pixel is composited by
//   sort_over_s     a plain per-pixel depth sort and front-to-back over (the floor),
//   depth_offset_s  a per-pixel sort by offset depth z - c s (Eq. 2.3) and over,
//   mixed_order_s   mixed_order_composite (§2.2.5, default settings),
// and mixed_order_frame_s is a whole FrameRenderer frame with the MixedOrder method
// (stamping, rasterisation into tile A-buffers, compositing). Prints "name: value" lines;
// timings are medians of several runs, all on TBB's threads.
#include "composite/a_buffer.h"
#include "composite/mixed_order.h"
#include "render/frame_renderer.h"
#include "stroke/stamping.h"
#include "median_seconds.h"
#include "synthetic_painting.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numeric>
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
}  // namespace

int main() {
  const bench::SyntheticPainting painting = bench::make_portrait_scale_painting();
  const std::vector<Brush> brushes{Brush::soft_round()};
  SplatShading shading;
  shading.brushes = &brushes;
  const SplatList splats = stamp_strokes(painting.strokes, painting.camera, StampingSettings{}).splats;
  std::vector<uint32_t> paint_order(splats.size());
  std::iota(paint_order.begin(), paint_order.end(), 0u);
  std::stable_sort(paint_order.begin(), paint_order.end(), [&](uint32_t a, uint32_t b) {
    return splats[a].stroke_number < splats[b].stroke_number;
  });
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
