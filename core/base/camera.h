#pragma once
// A pinhole or orthographic camera that projects world points to pixels exactly as Blender
// does for a render (BKE_camera_params_compute_viewplane: sensor fit, pixel aspect, shift,
// clipping), or as a 3D viewport does from its view and window matrices.
#include "base/vec.h"

#include <string>

namespace impasto {

enum class SensorFit { Auto, Horizontal, Vertical };

// Parses "AUTO", "HORIZONTAL" or "VERTICAL" (Blender's Camera.sensor_fit); throws
// std::invalid_argument naming the value otherwise.
SensorFit parse_sensor_fit(const std::string& name);

// The parameters of a Blender camera object and the render settings that shape its frame.
struct BlenderCameraParams {
  Mat4 world_from_camera{1.0};  // camera object's matrix_world, without scale
  bool perspective = true;
  double lens_mm = 50.0;            // focal length (perspective)
  double ortho_scale = 6.0;         // width of the fitted frame dimension (orthographic)
  double sensor_width_mm = 36.0;
  double sensor_height_mm = 24.0;
  SensorFit sensor_fit = SensorFit::Auto;
  double shift_x = 0.0;             // fractions of the fitted frame dimension
  double shift_y = 0.0;
  double clip_start = 0.1;
  double clip_end = 100.0;
  int resolution_x = 1920;          // pixels after the resolution percentage
  int resolution_y = 1080;
  double pixel_aspect_x = 1.0;
  double pixel_aspect_y = 1.0;
};

// A projected point: pixel coordinates of the full frame, origin at its bottom-left corner
// (pixel (i, j) covers [i, i+1) x [j, j+1)), and depth along the view axis in scene units.
struct ScreenPoint {
  Vec2 pixel;
  double depth;
};

class Camera {
 public:
  // A render camera, matching Blender's projection for the given parameters exactly.
  // Throws std::invalid_argument on a non-positive resolution, lens, sensor or ortho scale,
  // or clip_start >= clip_end.
  static Camera from_blender(const BlenderCameraParams& params);

  // A 3D-viewport camera from RegionView3D.view_matrix (world to view) and window_matrix
  // (OpenGL projection) and the region size in pixels.
  static Camera from_matrices(const Mat4& view_from_world, const Mat4& projection, int width,
                              int height);

  // Projects a world point. Depth is the distance in front of the camera along its view axis
  // (negative behind it); the pixel of a point at depth <= 0 under perspective is undefined.
  ScreenPoint project(const Vec3& world_point) const;

  // Pixels per scene unit for a length parallel to the image plane at `depth`
  // (the screen size of a world radius; Algorithm 2's transformToScreen).
  double pixels_per_unit(double depth) const;

  // Blender's bpy_extras.object_utils.world_to_camera_view: (x, y) in [0, 1] over the frame,
  // z = depth.
  Vec3 world_to_camera_view(const Vec3& world_point) const;

  // Unit vector from the eye (perspective) or along the view axis (orthographic) towards a
  // world point: the view direction of the thesis's dominant-direction test (§2.1.5).
  Vec3 view_direction(const Vec3& world_point) const;

  // The point every view ray comes from, in homogeneous coordinates: (eye, 1) for a
  // perspective camera, and for an orthographic one the point at infinity behind it,
  // (-view axis, 0).
  Vec4 center_of_projection() const;

  // The world-space point at `pixel` and `depth` (inverse of project).
  Vec3 unproject(const Vec2& pixel, double depth) const;

  bool perspective() const { return perspective_; }
  int width() const { return width_; }
  int height() const { return height_; }
  double clip_start() const { return clip_start_; }
  double clip_end() const { return clip_end_; }
  const Mat4& camera_from_world() const { return camera_from_world_; }

 private:
  // Camera space is Blender's: x right, y up, looking down -z. A point maps to the image
  // plane coordinate u = x / -z (perspective) or u = x (orthographic), then to pixels by
  // pixel = u * pixels_per_plane_unit_ + pixel_offset_.
  Mat4 camera_from_world_{1.0};
  Mat4 world_from_camera_{1.0};
  bool perspective_ = true;
  Vec2 pixels_per_plane_unit_{1.0};
  Vec2 pixel_offset_{0.0};
  double clip_start_ = 0.0;
  double clip_end_ = 1e30;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace impasto
