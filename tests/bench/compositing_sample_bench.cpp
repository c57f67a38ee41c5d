// scripts/bench compositing_sample: the compositing benchmark of compositing_bench.cpp on the
// default sample (samples/painted_head.py, its front render view at 960x720) instead of the
// synthetic Portrait-scale painting. The sample's strokes, brushes and render settings come
// from a sample strokes file (sample_strokes_file.h) that tests/bench/export_sample_strokes.py
// writes from Blender; scripts/bench generates it in the build directory when it is missing
// or older than the scripts that make it.
//
//   impasto_bench_compositing_sample [FILE [VIEW]]    (FILE also from $IMPASTO_SAMPLE_STROKES)
//   impasto_bench_compositing_sample --check FILE      per view: counts and image sums
//
// All fragments are rasterised once, in paint order, and kept; then, in one process on the
// same fragments, every pixel is composited by a plain depth sort and over (the floor,
// sample_sort_over_s), by offset depth (Eq. 2.3, sample_depth_offset_s, c of the sample's
// settings) and by mixed_order_composite (§2.2.5, the sample's d, b and gamma,
// sample_mixed_order_s); sample_mixed_order_frame_s is a whole FrameRenderer frame with the
// MixedOrder method. Prints "name: value" lines; timings are medians of several runs, all on
// TBB's threads, and each also as the process CPU time of all threads (sample_*_cpu_s), which
// a busy machine disturbs less than the wall clock. --check renders every view with the file's own settings and prints what
// tests/blender/test_sample_strokes_export.py compares with the same frame rendered in Blender.
#include "compositing_methods.h"
#include "sample_strokes_file.h"

#include "render/frame_renderer.h"
#include "stroke/stamping.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <cstring>
#include <stdexcept>
#include <string>

using namespace impasto;

namespace {

struct Timing {
  double wall_s, cpu_s;  // medians over the runs
};

// Runs fn() `runs` times: the median wall-clock time and the median process CPU time.
template <typename Fn>
Timing median_timing(int runs, Fn&& fn) {
  std::vector<double> wall, cpu;
  for (int i = 0; i < runs; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    fn();
    cpu.push_back(double(std::clock() - cpu_start) / CLOCKS_PER_SEC);
    wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

// Per view: stroke, point and splat counts and the sums of the Combined pass's channels.
int check(const bench::SamplePainting& painting) {
  for (const bench::SampleView& view : painting.views) {
    FrameRenderer renderer(painting.camera(view.name), painting.strokes, painting.brushes(),
                           painting.canvas_texture(), painting.settings);
    renderer.render();
    double sum[4] = {0.0, 0.0, 0.0, 0.0};
    const ImageRGBA& image = renderer.combined();
    for (size_t i = 0; i < image.pixel_count(); ++i)
      for (int c = 0; c < 4; ++c) sum[c] += double(image.data()[i][c]);
    std::printf("%s: strokes %d points %d splats %zu size %dx%d sum %.12g %.12g %.12g %.12g\n",
                view.name.c_str(), renderer.stroke_count(), painting.strokes.point_count(),
                renderer.splat_count(), image.width(), image.height(), sum[0], sum[1], sum[2],
                sum[3]);
  }
  return 0;
}

int run_benchmark(const bench::SamplePainting& painting, const std::string& view) {
  for (float opacity : painting.strokes.opacity)
    if (opacity != 1.0f)
      throw std::invalid_argument("the sample has layers of opacity below 1; this benchmark "
                                  "composites opaque layers only");
  const Camera camera = painting.camera(view);
  const std::vector<Brush> brushes = painting.brushes();
  const std::optional<CanvasTexture> canvas = painting.canvas_texture();
  StampingSettings stamping;
  stamping.canvas_texture = canvas.has_value();
  stamping.canvas_fades = painting.settings.canvas_fades;
  const StampedStrokes stamped = stamp_strokes(painting.strokes, camera, stamping);
  SplatShading shading;
  shading.brushes = &brushes;
  if (canvas) {
    shading.canvas = &*canvas;
    shading.canvas_mapping = &stamped.canvas_mapping;
  }
  const PixelRect frame{0, 0, camera.width(), camera.height()};
  const bench::FrameFragments fragments = bench::rasterize_frame(stamped.splats, shading, frame);

  ImageRGBA out(frame.width, frame.height);
  const Timing sort_over = median_timing(5, [&] { bench::composite_sort_over(fragments, out); });
  const Timing depth_offset = median_timing(5, [&] {
    bench::composite_depth_offset(fragments, painting.settings.depth_offset_per_stroke, out);
  });
  MixedOrderSettings mixed;
  mixed.paint_order_window = painting.settings.paint_order_window;
  mixed.paint_order_window_growth = painting.settings.paint_order_window_growth;
  mixed.smoothing = painting.settings.smoothing;
  const Timing mixed_order = median_timing(5, [&] { bench::composite_mixed_order(fragments, mixed, out); });
  RenderSettings frame_settings = painting.settings;
  frame_settings.method = CompositeMethod::MixedOrder;
  const Timing mixed_order_frame = median_timing(5, [&] {
    FrameRenderer renderer(camera, painting.strokes, brushes, canvas, frame_settings);
    renderer.render();
  });

  std::printf("sample_view: %s\n", view.c_str());
  std::printf("sample_resolution: %dx%d\n", frame.width, frame.height);
  std::printf("sample_strokes: %d\n", painting.strokes.stroke_count());
  std::printf("sample_splats: %zu\n", stamped.splats.size());
  std::printf("sample_fragments: %zu\n", fragments.fragment_count());
  std::printf("sample_max_fragments_per_pixel: %zu\n", fragments.max_fragments_per_pixel());
  const std::pair<const char*, Timing> timings[] = {{"sort_over", sort_over},
                                                    {"depth_offset", depth_offset},
                                                    {"mixed_order", mixed_order},
                                                    {"mixed_order_frame", mixed_order_frame}};
  for (const auto& [name, timing] : timings) std::printf("sample_%s_s: %.4f\n", name, timing.wall_s);
  for (const auto& [name, timing] : timings) std::printf("sample_%s_cpu_s: %.4f\n", name, timing.cpu_s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const bool checking = argc > 1 && std::strcmp(argv[1], "--check") == 0;
  std::string path = IMPASTO_SAMPLE_STROKES_DEFAULT;
  if (const char* from_environment = std::getenv("IMPASTO_SAMPLE_STROKES")) path = from_environment;
  if (argc > 1 + int(checking)) path = argv[1 + int(checking)];
  const std::string view = !checking && argc > 2 ? argv[2] : "front";
  try {
    const bench::SamplePainting painting = bench::read_sample_painting(path);
    return checking ? check(painting) : run_benchmark(painting, view);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "impasto_bench_compositing_sample: %s\n", error.what());
    std::fprintf(stderr, "(scripts/bench compositing_sample writes the default sample's file, "
                         "%s, with tests/bench/export_sample_strokes.py)\n",
                 IMPASTO_SAMPLE_STROKES_DEFAULT);
    return 1;
  }
}
