#include "base/camera.h"

#include <cmath>
#include <stdexcept>

namespace impasto {

SensorFit parse_sensor_fit(const std::string& name) {
  if (name == "AUTO") return SensorFit::Auto;
  if (name == "HORIZONTAL") return SensorFit::Horizontal;
  if (name == "VERTICAL") return SensorFit::Vertical;
  throw std::invalid_argument("unknown sensor fit '" + name +
                              "' (expected AUTO, HORIZONTAL or VERTICAL)");
}

Camera Camera::from_blender(const BlenderCameraParams& p) {
  if (p.resolution_x <= 0 || p.resolution_y <= 0)
    throw std::invalid_argument("camera resolution must be positive");
  if (!(p.pixel_aspect_x > 0.0) || !(p.pixel_aspect_y > 0.0))
    throw std::invalid_argument("pixel aspect must be positive");
  if (!(p.clip_start < p.clip_end))
    throw std::invalid_argument("camera clip start must be smaller than clip end");
  if (p.perspective && (!(p.lens_mm > 0.0) || !(p.sensor_width_mm > 0.0) ||
                        !(p.sensor_height_mm > 0.0) || !(p.clip_start > 0.0)))
    throw std::invalid_argument("perspective camera needs positive lens, sensor and clip start");
  if (!p.perspective && !(p.ortho_scale > 0.0))
    throw std::invalid_argument("orthographic camera needs a positive ortho scale");

  // BKE_camera_params_compute_viewplane, in double precision. The view plane lies at
  // distance clip_start (perspective) and spans winx x (ycor * winy) "pixels" of size pixsize.
  const double winx = p.resolution_x, winy = p.resolution_y;
  const double ycor = p.pixel_aspect_y / p.pixel_aspect_x;
  SensorFit fit = p.sensor_fit;
  double pixsize;
  if (p.perspective) {
    const double sensor_size = fit == SensorFit::Vertical ? p.sensor_height_mm : p.sensor_width_mm;
    pixsize = sensor_size * p.clip_start / p.lens_mm;
  } else {
    pixsize = p.ortho_scale;
  }
  if (fit == SensorFit::Auto)
    fit = p.pixel_aspect_x * winx >= p.pixel_aspect_y * winy ? SensorFit::Horizontal
                                                             : SensorFit::Vertical;
  const double viewfac = fit == SensorFit::Horizontal ? winx : ycor * winy;
  pixsize /= viewfac;
  const double dx = p.shift_x * viewfac, dy = p.shift_y * viewfac;
  const double xmin = (-0.5 * winx + dx) * pixsize, xmax = (0.5 * winx + dx) * pixsize;
  const double ymin = (-0.5 * ycor * winy + dy) * pixsize, ymax = (0.5 * ycor * winy + dy) * pixsize;

  Camera camera;
  camera.world_from_camera_ = p.world_from_camera;
  camera.camera_from_world_ = glm::inverse(p.world_from_camera);
  camera.perspective_ = p.perspective;
  camera.width_ = p.resolution_x;
  camera.height_ = p.resolution_y;
  camera.clip_start_ = p.clip_start;
  camera.clip_end_ = p.clip_end;
  // Plane coordinate u = x / -z lies on the plane at distance 1; the view plane is at clip_start.
  const double plane_distance = p.perspective ? p.clip_start : 1.0;
  camera.pixels_per_plane_unit_ =
      Vec2(winx * plane_distance / (xmax - xmin), winy * plane_distance / (ymax - ymin));
  camera.pixel_offset_ = Vec2(-xmin / (xmax - xmin) * winx, -ymin / (ymax - ymin) * winy);
  return camera;
}

Camera Camera::from_matrices(const Mat4& view_from_world, const Mat4& projection, int width,
                             int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("viewport size must be positive");
  Camera camera;
  camera.camera_from_world_ = view_from_world;
  camera.world_from_camera_ = glm::inverse(view_from_world);
  camera.width_ = width;
  camera.height_ = height;
  // GLM is column-major: projection[column][row]. An OpenGL perspective matrix has row 3
  // equal to (0, 0, -1, 0), so clip w = -z.
  camera.perspective_ = projection[2][3] < -0.5;
  const double p00 = projection[0][0], p11 = projection[1][1];
  const double p22 = projection[2][2], p23 = projection[3][2];
  if (camera.perspective_) {
    // ndc.x = p00 * u - projection[2][0], with u = x / -z.
    camera.pixels_per_plane_unit_ = Vec2(p00 * width / 2.0, p11 * height / 2.0);
    camera.pixel_offset_ =
        Vec2((1.0 - projection[2][0]) * width / 2.0, (1.0 - projection[2][1]) * height / 2.0);
    camera.clip_start_ = p23 / (p22 - 1.0);
    camera.clip_end_ = p23 / (p22 + 1.0);
  } else {
    // ndc.x = p00 * x + projection[3][0].
    camera.pixels_per_plane_unit_ = Vec2(p00 * width / 2.0, p11 * height / 2.0);
    camera.pixel_offset_ =
        Vec2((1.0 + projection[3][0]) * width / 2.0, (1.0 + projection[3][1]) * height / 2.0);
    camera.clip_start_ = (p23 + 1.0) / p22;
    camera.clip_end_ = (p23 - 1.0) / p22;
  }
  return camera;
}

ScreenPoint Camera::project(const Vec3& world_point) const {
  const Vec4 c = camera_from_world_ * Vec4(world_point, 1.0);
  const double depth = -c.z;
  const Vec2 plane = perspective_ ? Vec2(c.x, c.y) / depth : Vec2(c.x, c.y);
  return {plane * pixels_per_plane_unit_ + pixel_offset_, depth};
}

double Camera::pixels_per_unit(double depth) const {
  return perspective_ ? pixels_per_plane_unit_.x / depth : pixels_per_plane_unit_.x;
}

Vec3 Camera::world_to_camera_view(const Vec3& world_point) const {
  const ScreenPoint s = project(world_point);
  return Vec3(s.pixel.x / width_, s.pixel.y / height_, s.depth);
}

Vec3 Camera::view_direction(const Vec3& world_point) const {
  if (perspective_) {
    const Vec3 eye = Vec3(world_from_camera_[3]);
    return glm::normalize(world_point - eye);
  }
  return glm::normalize(-Vec3(world_from_camera_[2]));
}

Vec4 Camera::center_of_projection() const {
  // Camera space looks down -z: +z points back along the view axis.
  return perspective_ ? world_from_camera_[3] : Vec4(Vec3(world_from_camera_[2]), 0.0);
}

Vec3 Camera::unproject(const Vec2& pixel, double depth) const {
  const Vec2 plane = (pixel - pixel_offset_) / pixels_per_plane_unit_;
  const Vec3 c = perspective_ ? Vec3(plane * depth, -depth) : Vec3(plane, -depth);
  return Vec3(world_from_camera_ * Vec4(c, 1.0));
}

}  // namespace impasto
