#include "embedding/view_ray.h"

#include <glm/geometric.hpp>

namespace impasto {

ViewRay view_ray(const Camera& camera, const Vec2& pixel) {
  // Depth 0 is the eye under perspective (every pixel's ray starts there) and the camera
  // plane under orthographic projection; depth 1 is one unit further along the view axis.
  const Vec3 origin = camera.unproject(pixel, 0.0);
  const Vec3 toward = camera.unproject(pixel, 1.0) - origin;
  const double length_per_depth = glm::length(toward);
  return {origin, toward / length_per_depth, camera.clip_start() * length_per_depth,
          camera.clip_end() * length_per_depth};
}

}  // namespace impasto
