// scripts/bench stamping: splat generation and one depth-offset frame for a synthetic
// Portrait-scale painting (thesis Table 2.1: 14k strokes, 246k splats, 0.25 s on a GTX 480).
// Prints "name: value" lines; timings are medians of several runs.
#include "render/frame_renderer.h"
#include "stroke/stamping.h"
#include "median_seconds.h"
#include "synthetic_painting.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

using namespace impasto;
using impasto::bench::median_seconds;


int main() {
  const bench::SyntheticPainting painting = bench::make_portrait_scale_painting();
  size_t splats = 0;
  const double stamping_s = median_seconds(15, [&] {
    splats = stamp_strokes(painting.strokes, painting.camera, StampingSettings{}).splats.size();
  });
  size_t fragments = 0;
  const double frame_s = median_seconds(15, [&] {
    FrameRenderer renderer(painting.camera, painting.strokes, {Brush::soft_round()}, std::nullopt,
                           RenderSettings{});
    renderer.render();
  });
  {
    // Fragments, counted once outside the timing.
    std::vector<Brush> brushes{Brush::soft_round()};
    SplatShading shading;
    shading.brushes = &brushes;
    const PixelRect frame{0, 0, painting.camera.width(), painting.camera.height()};
    for (const Splat& s : stamp_strokes(painting.strokes, painting.camera, StampingSettings{}).splats)
      rasterize_splat(s, shading, frame, [&](int, int, float) { ++fragments; });
  }
  std::printf("strokes: %d\n", painting.strokes.stroke_count());
  std::printf("splats: %zu\n", splats);
  std::printf("fragments: %zu\n", fragments);
  std::printf("resolution: %dx%d\n", painting.camera.width(), painting.camera.height());
  std::printf("splat_generation_s: %.4f\n", stamping_s);
  std::printf("depth_offset_frame_s: %.4f\n", frame_s);
  return 0;
}
