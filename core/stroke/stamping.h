#pragma once
// Brush stamping for 3D strokes (§2.1.2-2.1.5): turns strokes into screen-space splats for
// one view. Widths follow depth point by point (r_i projected to the screen and interpolated
// linearly), spacing is a fraction of the current splat width (Algorithm 2), the stroke end
// is always covered and the second-last splat fades with its distance to it (end-point
// coherence), pressure scales width and flow, and jittered strokes fix their splats in 3D.
#include "base/camera.h"
#include "base/frame_memory.h"
#include "stroke/canvas_texture.h"
#include "stroke/strokes.h"

#include <cmath>
#include <cstdint>
#include <vector>

namespace impasto {

// One textured quad: the brush square of side 2 * radius centred at `center`, rotated.
struct Splat {
  Vec2f center;           // full-frame pixels
  float radius;           // pixels, half the splat width
  float depth;            // view-axis depth of the splat centre, scene units
  Vec2f axis{1.0f, 0.0f}; // the brush's x axis on screen, (cos, sin) of its rotation
  float alpha;            // flow x pressure x jitter x end-point factor, in [0, 1]
  Vec3f color;            // linear RGB, not premultiplied
  int32_t stroke;         // index of the stroke in its Strokes
  int32_t stroke_number;  // s, paint order
  int32_t brush;          // brush index
};

using SplatList = FrameVector<Splat>;

// The unit axis of a brush rotated by `radians` counter-clockwise, and back.
inline Vec2f rotation_axis(double radians) {
  return Vec2f(float(std::cos(radians)), float(std::sin(radians)));
}
inline float splat_rotation(const Splat& splat) { return std::atan2(splat.axis.y, splat.axis.x); }

struct StampingSettings {
  bool canvas_texture = false;  // compute the per-stroke canvas texture mappings
  CanvasFadeRanges canvas_fades;
  // Splats are placed at least this far apart (pixels), so that strokes far away or seen
  // end-on cannot produce unbounded numbers of sub-pixel splats.
  float min_step_px = 0.25f;
};

struct StampedStrokes {
  // Splats stroke after stroke, each stroke's in order along it.
  SplatList splats;
  // Per stroke, when settings.canvas_texture is set: its canvas texture mapping (§2.1.5).
  std::vector<CanvasTextureMapping> canvas_mapping;
};

// Stamps every stroke for `camera` (strokes must pass validate_strokes). Parts of a stroke in
// front of the near clip plane are cut off at it; splats beyond the far plane are dropped.
// Parallel over strokes; the result does not depend on the number of threads.
StampedStrokes stamp_strokes(const Strokes& strokes, const Camera& camera,
                             const StampingSettings& settings);

}  // namespace impasto
