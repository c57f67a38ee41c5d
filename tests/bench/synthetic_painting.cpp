#include "synthetic_painting.h"

#include "base/hash_rng.h"

#include <cmath>

namespace impasto::bench {

SyntheticPainting make_synthetic_painting(int stroke_count, int hotspot_every, int width,
                                          int height, uint64_t seed) {
  BlenderCameraParams params;
  params.world_from_camera = Mat4(1.0);
  params.world_from_camera[3] = Vec4(0.0, 0.0, 4.2, 1.0);  // looking down -z at the origin
  params.resolution_x = width;
  params.resolution_y = height;
  SyntheticPainting painting{Camera::from_blender(params), Strokes{}};
  Strokes& s = painting.strokes;
  s.stroke_start.push_back(0);
  const HashRng rng(seed, 1);
  uint64_t n = 0;
  constexpr int kPointsPerStroke = 8;
  const Vec3 kHotspotCenter(0.35, 0.25, 0.0);
  const double width_px = 8.0;
  for (int k = 0; k < stroke_count; ++k) {
    // A point on the front hemisphere, a tangent direction, and a shell radius. One stroke in
    // `hotspot_every` is a detail painted over and over (an eye, a hair whorl) within a small
    // cap, as the Portrait's busiest pixels are (662 fragments).
    const bool hotspot = k % hotspot_every == 0;
    const double z = hotspot ? 1.0 - 0.003 * rng.uniform(n++) : rng.uniform(n++) * 0.95 + 0.05;
    const double phi = 2.0 * M_PI * rng.uniform(n++);
    Vec3 normal(std::sqrt(1.0 - z * z) * std::cos(phi), std::sqrt(1.0 - z * z) * std::sin(phi), z);
    if (hotspot) normal = glm::normalize(normal + kHotspotCenter);
    const Vec3 helper = std::abs(normal.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
    const Vec3 u = glm::normalize(glm::cross(normal, helper)), v = glm::cross(normal, u);
    const double angle = 2.0 * M_PI * rng.uniform(n++);
    const Vec3 tangent = std::cos(angle) * u + std::sin(angle) * v;
    const double shell = 1.0 + 0.05 * rng.uniform(n++);
    const double length = 0.089 + 0.053 * rng.uniform(n++);
    for (int i = 0; i < kPointsPerStroke; ++i) {
      const double t = (double(i) / (kPointsPerStroke - 1) - 0.5) * length;
      const Vec3 p = glm::normalize(normal + tangent * t) * shell;
      s.position.push_back(Vec3f(p));
      const ScreenPoint sp = painting.camera.project(p);
      s.world_radius.push_back(float(0.5 * width_px / painting.camera.pixels_per_unit(sp.depth)));
      s.pressure.push_back(1.0f);
      s.reference_screen.push_back(Vec2f(sp.pixel));
    }
    s.stroke_start.push_back(int32_t(s.position.size()));
    s.color.push_back(Vec3f(0.5f + 0.5f * float(normal.x), 0.4f + 0.3f * float(normal.y),
                            0.3f + 0.2f * float(rng.uniform(n++))));
    s.width_px.push_back(float(width_px));
    s.spacing.push_back(0.25f);
    s.flow.push_back(0.9f);
    s.stroke_number.push_back(k + 1);
    s.seed.push_back(uint32_t(k));
    s.brush.push_back(0);
    s.pressure_width.push_back(0.0f);
    s.pressure_flow.push_back(0.0f);
    s.jitter_rotation.push_back(0.0f);
    s.jitter_flow.push_back(0.0f);
    s.jitter_width.push_back(0.0f);
    s.opacity.push_back(1.0f);
  }
  return painting;
}

SyntheticPainting make_portrait_scale_painting() { return make_synthetic_painting(14000, 20); }

SyntheticPainting make_bee_scale_painting() { return make_synthetic_painting(80000, 6); }

}  // namespace impasto::bench
