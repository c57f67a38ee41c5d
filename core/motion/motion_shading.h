#pragma once
// SHADE of the effect programs (thesis §5.4.1): a surface's base colour, constant or from an
// RGBA texture through the trace point's uv, lit by directional and point lights with Lambert's
// law plus an ambient term.
#include "base/image.h"
#include "base/vec.h"
#include "motion/traces.h"

#include <memory>
#include <vector>

namespace impasto {

struct MotionLight {
  bool directional = true;
  Vec3 vector{0.0, 0.0, 1.0};  // directional: direction towards the light; point: position
  Vec3 color{1.0};             // linear RGB intensity (no distance falloff for point lights)
};

struct SurfaceShader {
  Vec3 base_color{0.8};                      // linear RGB, used when there is no texture
  std::shared_ptr<const ImageRGBA> texture;  // optional; sampled bilinearly, wrapping, at uv
  Vec3 ambient{0.1};                         // ambient light, linear RGB
  std::vector<MotionLight> lights;
};

// The lit colour at trace point `p` seen along `view_direction` (from the eye towards p): the
// normal is turned towards the viewer (two-sided), then
// colour = base * (ambient + sum_lights color * max(0, n . l)).
Vec3 shade(const SurfaceShader& shader, const TracePoint& p, const Vec3& view_direction);

}  // namespace impasto
