// Bindings of core/base: the camera.
#include "arrays.h"
#include "base/camera.h"

#include <pybind11/stl.h>

namespace impasto::bindings {

namespace {
Mat4 to_mat4(const Array<double>& m, const char* name) {
  if (m.ndim() != 2 || m.shape(0) != 4 || m.shape(1) != 4)
    throw py::value_error(std::string(name) + " must be a 4x4 matrix");
  Mat4 out;
  // numpy is row-major (m[row][column]); GLM is column-major (out[column][row]).
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[c][r] = m.at(r, c);
  return out;
}
// Applies fn (Vec3 -> Vec3) to every row of an (N,3) array.
template <typename Fn>
Array<double> map_points(const Array<double>& points, Fn&& fn) {
  const size_t n = rows_of(points, 3, "points");
  Array<double> out({n, size_t(3)});
  const double* p = points.data();
  double* o = out.mutable_data();
  for (size_t i = 0; i < n; ++i) {
    const Vec3 v = fn(Vec3(p[3 * i], p[3 * i + 1], p[3 * i + 2]));
    o[3 * i] = v.x, o[3 * i + 1] = v.y, o[3 * i + 2] = v.z;
  }
  return out;
}
}  // namespace

void bind_base(py::module_& m) {
  py::class_<Camera>(m, "Camera", "A camera projecting world points to pixels exactly as Blender.")
      .def_static(
          "from_blender",
          [](const Array<double>& world_from_camera, bool perspective, double lens_mm,
             double ortho_scale, double sensor_width_mm, double sensor_height_mm,
             const std::string& sensor_fit, double shift_x, double shift_y, double clip_start,
             double clip_end, int resolution_x, int resolution_y, double pixel_aspect_x,
             double pixel_aspect_y) {
            BlenderCameraParams p;
            p.world_from_camera = to_mat4(world_from_camera, "world_from_camera");
            p.perspective = perspective;
            p.lens_mm = lens_mm;
            p.ortho_scale = ortho_scale;
            p.sensor_width_mm = sensor_width_mm;
            p.sensor_height_mm = sensor_height_mm;
            p.sensor_fit = parse_sensor_fit(sensor_fit);
            p.shift_x = shift_x;
            p.shift_y = shift_y;
            p.clip_start = clip_start;
            p.clip_end = clip_end;
            p.resolution_x = resolution_x;
            p.resolution_y = resolution_y;
            p.pixel_aspect_x = pixel_aspect_x;
            p.pixel_aspect_y = pixel_aspect_y;
            return Camera::from_blender(p);
          },
          py::arg("world_from_camera"), py::arg("perspective"), py::arg("lens_mm"),
          py::arg("ortho_scale"), py::arg("sensor_width_mm"), py::arg("sensor_height_mm"),
          py::arg("sensor_fit"), py::arg("shift_x"), py::arg("shift_y"), py::arg("clip_start"),
          py::arg("clip_end"), py::arg("resolution_x"), py::arg("resolution_y"),
          py::arg("pixel_aspect_x") = 1.0, py::arg("pixel_aspect_y") = 1.0,
          "A render camera from a Blender camera's data and the render settings.")
      .def_static(
          "from_matrices",
          [](const Array<double>& view_matrix, const Array<double>& projection_matrix, int width,
             int height) {
            return Camera::from_matrices(to_mat4(view_matrix, "view_matrix"),
                                         to_mat4(projection_matrix, "projection_matrix"), width,
                                         height);
          },
          py::arg("view_matrix"), py::arg("projection_matrix"), py::arg("width"),
          py::arg("height"), "A 3D-viewport camera from RegionView3D's matrices.")
      .def(
          "project",
          [](const Camera& camera, const Array<double>& points) {
            return map_points(points, [&](const Vec3& p) {
              const ScreenPoint s = camera.project(p);
              return Vec3(s.pixel, s.depth);
            });
          },
          py::arg("points"), "(N,3) world points -> (N,3) pixel x, pixel y, depth.")
      .def(
          "world_to_camera_view",
          [](const Camera& camera, const Array<double>& points) {
            return map_points(points, [&](const Vec3& p) { return camera.world_to_camera_view(p); });
          },
          py::arg("points"), "As bpy_extras.object_utils.world_to_camera_view, for (N,3) points.")
      .def(
          "pixels_per_unit",
          [](const Camera& camera, const Array<double>& depths) {
            const size_t n = rows_of(depths, 0, "depths");
            Array<double> out(n);
            for (size_t i = 0; i < n; ++i) out.mutable_data()[i] = camera.pixels_per_unit(depths.data()[i]);
            return out;
          },
          py::arg("depths"), "Screen pixels per scene unit parallel to the image plane.")
      .def(
          "unproject",
          [](const Camera& camera, const Array<double>& pixels, const Array<double>& depths) {
            const size_t n = rows_of(pixels, 2, "pixels");
            if (rows_of(depths, 0, "depths") != n)
              throw py::value_error("pixels and depths differ in length");
            Array<double> out({n, size_t(3)});
            double* o = out.mutable_data();
            for (size_t i = 0; i < n; ++i) {
              const Vec3 w = camera.unproject(Vec2(pixels.at(i, 0), pixels.at(i, 1)), depths.at(i));
              o[3 * i] = w.x, o[3 * i + 1] = w.y, o[3 * i + 2] = w.z;
            }
            return out;
          },
          py::arg("pixels"), py::arg("depths"), "(N,2) pixels and (N,) depths -> (N,3) world points.")
      .def_property_readonly("width", &Camera::width)
      .def_property_readonly("height", &Camera::height)
      .def_property_readonly("perspective", &Camera::perspective)
      .def_property_readonly("clip_start", &Camera::clip_start)
      .def_property_readonly("clip_end", &Camera::clip_end);
}

}  // namespace impasto::bindings
