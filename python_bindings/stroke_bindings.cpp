// Bindings of core/stroke: strokes, brushes, canvas texture, stamping.
#include "arrays.h"
#include "base/camera.h"
#include "composite/depth_offset.h"
#include "stroke/brush.h"
#include "stroke/canvas_texture.h"
#include "stroke/stamping.h"
#include "stroke/strokes.h"

#include <pybind11/stl.h>

#include <optional>

namespace impasto::bindings {

namespace {

ImageFloat alpha_image(const Array<float>& alpha) {
  if (alpha.ndim() != 2) throw py::value_error("alpha must be a 2-D (height, width) array");
  ImageFloat image(int(alpha.shape(1)), int(alpha.shape(0)));
  std::copy(alpha.data(), alpha.data() + alpha.size(), image.data());
  return image;
}

template <typename T>
std::vector<T> scalars(const Array<T>& a, const char* name) {
  rows_of(a, 0, name);
  return std::vector<T>(a.data(), a.data() + a.size());
}

Strokes make_strokes(const Array<float>& position, const Array<float>& world_radius,
                     const Array<float>& pressure, const Array<float>& reference_screen,
                     const Array<int32_t>& stroke_start, const Array<float>& color,
                     const Array<float>& width_px, const Array<float>& spacing,
                     const Array<float>& flow, const Array<int32_t>& stroke_number,
                     const Array<uint32_t>& seed, const Array<int32_t>& brush,
                     const Array<float>& pressure_width, const Array<float>& pressure_flow,
                     const Array<float>& jitter_rotation, const Array<float>& jitter_flow,
                     const Array<float>& jitter_width, std::optional<Array<float>> opacity) {
  Strokes s;
  s.position = to_vector<Vec3f, 3>(position, "position");
  s.world_radius = scalars(world_radius, "world_radius");
  s.pressure = scalars(pressure, "pressure");
  s.reference_screen = to_vector<Vec2f, 2>(reference_screen, "reference_screen");
  s.stroke_start = scalars(stroke_start, "stroke_start");
  s.color = to_vector<Vec3f, 3>(color, "color");
  s.width_px = scalars(width_px, "width_px");
  s.spacing = scalars(spacing, "spacing");
  s.flow = scalars(flow, "flow");
  s.stroke_number = scalars(stroke_number, "stroke_number");
  s.seed = scalars(seed, "seed");
  s.brush = scalars(brush, "brush");
  s.pressure_width = scalars(pressure_width, "pressure_width");
  s.pressure_flow = scalars(pressure_flow, "pressure_flow");
  s.jitter_rotation = scalars(jitter_rotation, "jitter_rotation");
  s.jitter_flow = scalars(jitter_flow, "jitter_flow");
  s.jitter_width = scalars(jitter_width, "jitter_width");
  s.opacity = opacity ? scalars(*opacity, "opacity") : std::vector<float>(s.color.size(), 1.0f);
  return s;
}

}  // namespace

void bind_stroke(py::module_& m) {
  py::class_<Strokes>(m, "Strokes", "Strokes as flat arrays (thesis Eqs. 2.1-2.2).")
      .def(py::init(&make_strokes), py::kw_only(), py::arg("position"), py::arg("world_radius"),
           py::arg("pressure"), py::arg("reference_screen"), py::arg("stroke_start"),
           py::arg("color"), py::arg("width_px"), py::arg("spacing"), py::arg("flow"),
           py::arg("stroke_number"), py::arg("seed"), py::arg("brush"),
           py::arg("pressure_width"), py::arg("pressure_flow"), py::arg("jitter_rotation"),
           py::arg("jitter_flow"), py::arg("jitter_width"), py::arg("opacity") = py::none(),
           "Per-point and per-stroke arrays; `opacity` (per stroke, the opacity of its layer, "
           "Eq. 4.2) defaults to 1.")
      .def(py::init<>(), "No strokes.")
      .def_property_readonly("stroke_count", &Strokes::stroke_count)
      .def_property_readonly("point_count", &Strokes::point_count)
      .def_property_readonly(
          "opacity",
          [](const Strokes& s) { return Array<float>(py::ssize_t(s.opacity.size()), s.opacity.data()); },
          "Per stroke: the opacity of its layer (a copy).")
      .def("append", &Strokes::append, py::arg("other"), "Appends the strokes of another set.")
      .def(
          "validate",
          [](const Strokes& s, int brush_count) { validate_strokes(s, brush_count); },
          py::arg("brush_count"), "Raises ValueError naming the first bad stroke or point.");

  py::class_<Brush>(m, "Brush", "A brush stamp texture, used as alpha.")
      .def_static("soft_round", &Brush::soft_round, py::arg("size") = 64)
      .def_static("from_file", &Brush::from_file, py::arg("path"),
                  py::call_guard<py::gil_scoped_release>())
      .def_static(
          "from_alpha", [](const Array<float>& alpha) { return Brush::from_alpha(alpha_image(alpha)); },
          py::arg("alpha"), "(H,W) alpha in [0,1], row 0 at the bottom.")
      .def_property_readonly("width", &Brush::width)
      .def_property_readonly("height", &Brush::height)
      .def_property_readonly(
          "alpha",
          [](const Brush& brush) {
            const ImageFloat& level = brush.level(0);
            Array<float> out({size_t(level.height()), size_t(level.width())});
            std::copy(level.data(), level.data() + level.pixel_count(), out.mutable_data());
            return out;
          },
          "(H,W) alpha of the full-size level, row 0 at the bottom.");

  py::class_<CanvasTexture>(m, "CanvasTexture", "A repeating alpha texture in paint-time screen space.")
      .def_static("from_file", &CanvasTexture::from_file, py::arg("path"), py::arg("tile_px"),
                  py::call_guard<py::gil_scoped_release>())
      .def_static(
          "from_alpha",
          [](const Array<float>& alpha, double tile_px) {
            return CanvasTexture::from_alpha(alpha_image(alpha), tile_px);
          },
          py::arg("alpha"), py::arg("tile_px"));

  m.def(
      "world_radius_for_width",
      [](const Camera& camera, const Array<double>& points, double width_px) {
        const size_t n = rows_of(points, 3, "points");
        Array<double> out(n);
        for (size_t i = 0; i < n; ++i) {
          const ScreenPoint s = camera.project(Vec3(points.at(i, 0), points.at(i, 1), points.at(i, 2)));
          if (!(s.depth > 0.0) && camera.perspective())
            throw py::value_error("point " + std::to_string(i) + " lies behind the camera");
          out.mutable_data()[i] = 0.5 * width_px / camera.pixels_per_unit(s.depth);
        }
        return out;
      },
      py::arg("camera"), py::arg("points"), py::arg("width_px"),
      "World radius r_i at each (N,3) point of a screen width in pixels (§2.1.2).");

  m.def(
      "stamp",
      [](const Camera& camera, const Strokes& strokes, const std::vector<Brush>& brushes,
         double depth_offset_per_stroke) {
        SplatList splats;
        FrameVector<uint32_t> order;
        {
          py::gil_scoped_release release;
          validate_strokes(strokes, int(brushes.size()));
          splats = stamp_strokes(strokes, camera, StampingSettings{}).splats;
          order = depth_offset_order(splats, depth_offset_per_stroke);
        }
        const size_t k = order.size();
        Array<float> center({k, size_t(2)}), color({k, size_t(3)});
        Array<float> radius(k), depth(k), rotation(k), alpha(k);
        Array<int32_t> stroke(k), brush(k);
        for (size_t i = 0; i < k; ++i) {
          const Splat& s = splats[order[i]];
          center.mutable_at(i, 0) = s.center.x, center.mutable_at(i, 1) = s.center.y;
          color.mutable_at(i, 0) = s.color.x, color.mutable_at(i, 1) = s.color.y,
          color.mutable_at(i, 2) = s.color.z;
          radius.mutable_at(i) = s.radius, depth.mutable_at(i) = s.depth;
          rotation.mutable_at(i) = splat_rotation(s), alpha.mutable_at(i) = s.alpha;
          stroke.mutable_at(i) = s.stroke, brush.mutable_at(i) = s.brush;
        }
        py::dict out;
        out["center"] = center, out["radius"] = radius, out["depth"] = depth;
        out["rotation"] = rotation, out["alpha"] = alpha, out["color"] = color;
        out["stroke"] = stroke, out["brush"] = brush;
        return out;
      },
      py::arg("camera"), py::arg("strokes"), py::arg("brushes"),
      py::arg("depth_offset_per_stroke") = 1e-5,
      "Stamps strokes for a view: dict of splat arrays, nearest first (depth-offset order).");
}

}  // namespace impasto::bindings
