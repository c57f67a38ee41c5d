#pragma once
// One frame holding both a painting and stylized motion (DESIGN "One frame, as data"; thesis
// §5.3.6): per pixel, the stroke fragments of the painting and the coverage fragments that the
// motion-effect programs emit are merged front to back by depth, so a painted character in
// front of a moving object hides it, and one behind it is hidden.
#include "base/image.h"
#include "base/tiles.h"
#include "composite/deep_image.h"
#include "motion/coverage_composite.h"
#include "motion/motion_renderer.h"

#include <functional>
#include <vector>

namespace impasto {

// Composites one ray's fragments front to back by depth, starting from nothing, with alpha A
// accumulated as it goes:
// - stroke samples (premultiplied colour c and alpha α, in depth order as a DeepImage holds
//   them) with the over operator: (C, A) += (1 - A) (c, α);
// - motion coverage fragments (any order; sorted here by depth, stable) with the clamped
//   additive model of §5.3.6: (C, A) += k (colour, 1) with k = min(coverage, 1 - A), so the
//   fragment that reaches A = 1 is cut back to reach it exactly and later ones add nothing.
// At equal depth the stroke sample comes first. Without strokes this is composite_coverage;
// without motion fragments it is the over-flattening of the stroke samples.
// Returns premultiplied RGBA (no background) and the depth of the nearest fragment that added
// alpha (`empty_depth` where none did).
CoveragePixel merge_pixel_fragments(const DeepSample* stroke_samples, size_t stroke_count,
                                    std::vector<CoverageFragment>& motion_fragments,
                                    double empty_depth);

// A deep image with one sample per pixel: the flat painting `premultiplied` at its `depth`
// pass (pixels with alpha 0 get none). The stroke side of a merge when the painting has no
// deep samples (Depth Offset, or layers with opacity below 1): it then merges as one layer.
// Throws std::invalid_argument if the two images differ in size.
DeepImage flat_deep_image(const ImageRGBA& premultiplied, const ImageFloat& depth);

struct FrameMergeSettings {
  // Motion rays per pixel: a square n x n (1, 4, 9, ...) of stratified sub-pixel rays, each
  // merged with the pixel's stroke samples and averaged (box filter); the strokes are already
  // anti-aliased per pixel.
  int rays_per_pixel = 1;
  int tile_size = 32;      // pixels
  Vec4f background{0.0f};  // premultiplied RGBA under the merged frame
};

class MergedFrameRenderer {
 public:
  // `motion`: the frame's motion objects (kept by reference; its own background and ray count
  // are not used); `strokes`: the painting's deep samples over the same window (a 0 x 0 image
  // for no painting). Throws std::invalid_argument if the stroke image is not window-sized or
  // the ray count is not a positive square.
  MergedFrameRenderer(MotionRenderer& motion, DeepImage strokes, const FrameMergeSettings& settings);

  // Adds fragments that come from outside the motion renderer (effects written in Python) to
  // full-frame pixel (x, y) of the window: merged with the motion fragments of every sub-pixel
  // ray of that pixel. Call before render(), from one thread. Throws std::invalid_argument
  // for a pixel outside the window or a coverage that is not finite.
  void add_coverage_fragment(int x, int y, const CoverageFragment& fragment);

  // Merges every tile on TBB's threads; progress(tiles_done, tile_count) on this thread as in
  // MotionRenderer::render (false cancels). Returns false if cancelled.
  bool render(const std::function<bool(int, int)>& progress = {},
              double progress_interval_s = 0.1);

  int tile_count() const { return grid_.tile_count(); }
  const ImageRGBA& combined() const { return color_; }  // window-sized, premultiplied
  const ImageFloat& depth() const { return depth_; }    // window-sized, 1e10 where empty

 private:
  void render_tile(int index);

  MotionRenderer& motion_;
  DeepImage strokes_;
  FrameMergeSettings settings_;
  int rays_per_side_ = 1;
  TileGrid grid_;
  ImageRGBA color_;
  ImageFloat depth_;
  std::vector<std::vector<CoverageFragment>> added_;  // per window pixel, once fragments are added
};

// The trace fragments (all objects, visibility marked; MotionRenderer::trace_fragments) of the
// rays through the centres of the pixels of `rect` (full-frame pixels), computed in parallel:
// what an effect program written outside the core (Python) reads. `motion.prepare()` must have
// run. Fragments are grouped by pixel, pixels in row-major order from the bottom-left of `rect`.
struct RectTraceFragments {
  std::vector<int> pixel_x, pixel_y;  // full-frame pixel of each fragment
  std::vector<TraceFragment> fragments;
};
RectTraceFragments rect_trace_fragments(const MotionRenderer& motion, const PixelRect& rect);

}  // namespace impasto
