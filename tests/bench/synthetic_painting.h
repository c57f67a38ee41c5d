#pragma once
// Synthetic paintings at the scale of thesis Table 2.1: short strokes wrapped around a unit
// sphere and a shell just outside it, seen by a 50 mm camera at 960x720, one stroke in
// `hotspot_every` repainting a small detail. Deterministic for a given seed.
#include "base/camera.h"
#include "stroke/strokes.h"

namespace impasto::bench {

struct SyntheticPainting {
  Camera camera;
  Strokes strokes;
};

SyntheticPainting make_synthetic_painting(int stroke_count, int hotspot_every, int width = 960,
                                          int height = 720, uint64_t seed = 1);

// Portrait (14k strokes, 246k splats, 19M fragments, 662 per pixel at most): 14000 strokes,
// 250k splats, 19.6M fragments, 667 per pixel at most.
SyntheticPainting make_portrait_scale_painting();

// Bee (118M fragments, 5002 per pixel at most): 80000 strokes, a busier detail.
SyntheticPainting make_bee_scale_painting();

}  // namespace impasto::bench
