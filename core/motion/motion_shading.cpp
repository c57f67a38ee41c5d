#include "motion/motion_shading.h"

#include <algorithm>
#include <cmath>

namespace impasto {

namespace {
Vec3 sample_texture(const ImageRGBA& image, const Vec2& uv) {
  const double x = uv.x * image.width() - 0.5, y = uv.y * image.height() - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double ax = x - fx, ay = y - fy;
  const auto wrap = [](long i, int n) { return int(((i % n) + n) % n); };
  const auto texel = [&](long i, long j) {
    return Vec3(Vec3f(image.at(wrap(i, image.width()), wrap(j, image.height()))));
  };
  const long i = long(fx), j = long(fy);
  return (1 - ay) * ((1 - ax) * texel(i, j) + ax * texel(i + 1, j)) +
         ay * ((1 - ax) * texel(i, j + 1) + ax * texel(i + 1, j + 1));
}
}  // namespace

Vec3 shade(const SurfaceShader& shader, const TracePoint& p, const Vec3& view_direction) {
  const Vec3 base = shader.texture && shader.texture->width() > 0
                        ? sample_texture(*shader.texture, p.uv)
                        : shader.base_color;
  const Vec3 n = glm::dot(p.normal, view_direction) > 0.0 ? -p.normal : p.normal;
  Vec3 light = shader.ambient;
  for (const MotionLight& l : shader.lights) {
    Vec3 to_light = l.directional ? l.vector : l.vector - p.position;
    const double length = glm::length(to_light);
    if (!(length > 0.0)) continue;
    light += l.color * std::max(0.0, glm::dot(n, to_light / length));
  }
  return base * light;
}

}  // namespace impasto
