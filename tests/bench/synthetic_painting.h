#pragma once
// A synthetic Portrait-scale painting (thesis Table 2.1: 14k strokes, ~246k splats,
// 960x720): short strokes wrapped around a unit sphere and a shell just outside it, seen by a
// 50 mm camera. Deterministic for a given seed.
#include "base/camera.h"
#include "stroke/strokes.h"

namespace impasto::bench {

struct SyntheticPainting {
  Camera camera;
  Strokes strokes;
};

SyntheticPainting make_portrait_scale_painting(int stroke_count = 14000, int width = 960,
                                               int height = 720, uint64_t seed = 1);

}  // namespace impasto::bench
