#pragma once
// The view ray through a painted pixel (thesis §3.3, Fig. 3.2): p = o + t d, so that a point
// embedded anywhere along it projects back to the pixel where it was painted.
#include "base/camera.h"

namespace impasto {

struct ViewRay {
  Vec3 origin;     // o: the eye (perspective) or the pixel on the camera plane (orthographic)
  Vec3 direction;  // d: unit length; the same for every pixel of an orthographic camera
  double t_near;   // t at depth clip_start along the camera's view axis
  double t_far;    // t at depth clip_end

  Vec3 at(double t) const { return origin + t * direction; }
};

// The ray through `pixel` (frame pixel coordinates as Camera::project returns them, origin at
// the frame's bottom-left corner). t is the distance from the origin in scene units; the point
// at t projects to `pixel` for every t > 0 (perspective) or every t (orthographic).
ViewRay view_ray(const Camera& camera, const Vec2& pixel);

}  // namespace impasto
