#pragma once
// Small builders shared by the core tests: cameras looking down -z, strokes from point lists,
// and exact comparisons of splats and images.
#include "base/camera.h"
#include "base/image.h"
#include "stroke/stamping.h"
#include "stroke/strokes.h"

#include <cstring>
#include <random>
#include <vector>

namespace impasto::test {

// A Blender camera at `eye` looking down -z (identity rotation), 50 mm lens on a 36 mm sensor.
inline BlenderCameraParams camera_params_at(const Vec3& eye, int width, int height,
                                            bool perspective = true) {
  BlenderCameraParams p;
  p.world_from_camera = Mat4(1.0);
  p.world_from_camera[3] = Vec4(eye, 1.0);
  p.perspective = perspective;
  p.resolution_x = width;
  p.resolution_y = height;
  p.clip_start = 0.1;
  p.clip_end = 1000.0;
  return p;
}

inline Camera camera_at(const Vec3& eye, int width, int height, bool perspective = true) {
  return Camera::from_blender(camera_params_at(eye, width, height, perspective));
}

// A rotation taking the camera's axes to a random orientation (columns: x, y, z axes).
inline Mat4 random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3 a(n(rng), n(rng), n(rng)), b(n(rng), n(rng), n(rng));
  a = glm::normalize(a);
  b = glm::normalize(b - glm::dot(a, b) * a);
  const Vec3 c = glm::cross(a, b);
  Mat4 m(1.0);
  m[0] = Vec4(a, 0.0);
  m[1] = Vec4(b, 0.0);
  m[2] = Vec4(c, 0.0);
  return m;
}

// Per-stroke attributes for add_stroke; the defaults are a plain opaque mouse stroke.
struct StrokeStyleParams {
  Vec3f color{1.0f, 0.5f, 0.25f};
  float width_px = 10.0f;
  float spacing = 0.1f;
  float flow = 1.0f;
  int32_t stroke_number = 0;
  uint32_t seed = 1;
  int32_t brush = 0;
  float pressure_width = 0.0f;
  float pressure_flow = 0.0f;
  float jitter_rotation = 0.0f;
  float jitter_flow = 0.0f;
  float jitter_width = 0.0f;
  float opacity = 1.0f;
};

// Appends one stroke through `points` with world radii `radii` (one per point, or a single
// value for all) and pressures (empty: all 1).
inline void add_stroke(Strokes& s, const std::vector<Vec3f>& points, std::vector<float> radii,
                       const StrokeStyleParams& style = {}, std::vector<float> pressure = {}) {
  if (s.stroke_start.empty()) s.stroke_start.push_back(0);
  if (radii.size() == 1) radii.assign(points.size(), radii[0]);
  if (pressure.empty()) pressure.assign(points.size(), 1.0f);
  for (size_t i = 0; i < points.size(); ++i) {
    s.position.push_back(points[i]);
    s.world_radius.push_back(radii[i]);
    s.pressure.push_back(pressure[i]);
    s.reference_screen.push_back(Vec2f(0.0f));
  }
  s.stroke_start.push_back(int32_t(s.position.size()));
  s.color.push_back(style.color);
  s.width_px.push_back(style.width_px);
  s.spacing.push_back(style.spacing);
  s.flow.push_back(style.flow);
  s.stroke_number.push_back(style.stroke_number);
  s.seed.push_back(style.seed);
  s.brush.push_back(style.brush);
  s.pressure_width.push_back(style.pressure_width);
  s.pressure_flow.push_back(style.pressure_flow);
  s.jitter_rotation.push_back(style.jitter_rotation);
  s.jitter_flow.push_back(style.jitter_flow);
  s.jitter_width.push_back(style.jitter_width);
  s.opacity.push_back(style.opacity);
}

// `count` random strokes of 2-6 points inside the box [lo, hi], colours and numbers random.
inline Strokes random_strokes(std::mt19937& rng, int count, const Vec3& lo, const Vec3& hi,
                              float radius_lo, float radius_hi, int brush_count = 1) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Strokes s;
  for (int k = 0; k < count; ++k) {
    const int n = 2 + int(rng() % 5);
    std::vector<Vec3f> points;
    std::vector<float> radii;
    Vec3 p = lo + (hi - lo) * Vec3(u(rng), u(rng), u(rng));
    for (int i = 0; i < n; ++i) {
      points.push_back(Vec3f(p));
      radii.push_back(float(radius_lo + (radius_hi - radius_lo) * u(rng)));
      p = glm::clamp(p + 0.15 * (hi - lo) * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5), lo, hi);
    }
    StrokeStyleParams style;
    style.color = Vec3f(float(u(rng)), float(u(rng)), float(u(rng)));
    style.spacing = float(0.05 + 0.2 * u(rng));
    style.flow = float(0.3 + 0.7 * u(rng));
    style.stroke_number = k;
    style.seed = uint32_t(rng());
    style.brush = int32_t(rng() % uint32_t(brush_count));
    add_stroke(s, points, radii, style);
  }
  return s;
}

inline bool same_splat(const Splat& a, const Splat& b) {
  return std::memcmp(&a.center, &b.center, sizeof a.center) == 0 &&
         std::memcmp(&a.radius, &b.radius, sizeof a.radius) == 0 &&
         std::memcmp(&a.depth, &b.depth, sizeof a.depth) == 0 &&
         std::memcmp(&a.axis, &b.axis, sizeof a.axis) == 0 &&
         std::memcmp(&a.alpha, &b.alpha, sizeof a.alpha) == 0 &&
         std::memcmp(&a.color, &b.color, sizeof a.color) == 0 && a.stroke == b.stroke &&
         a.stroke_number == b.stroke_number && a.brush == b.brush;
}

template <typename Pixel>
bool bitwise_equal(const Image<Pixel>& a, const Image<Pixel>& b) {
  return a.width() == b.width() && a.height() == b.height() &&
         std::memcmp(a.data(), b.data(), a.pixel_count() * sizeof(Pixel)) == 0;
}

}  // namespace impasto::test
