// Bindings of core/embedding: analytic fields and the level set, hair and feather tools.
// CanvasField itself is bound by canvas_bindings.cpp (with std::shared_ptr holders, as every
// field subclass here), which therefore runs first.
#include "arrays.h"
#include "base/camera.h"
#include "embedding/analytic_fields.h"
#include "embedding/embedding_tools.h"

#include <pybind11/stl.h>

#include <optional>

namespace impasto::bindings {

namespace {

Vec3 vec3(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }

PaintedStroke painted_stroke(const Array<double>& pixels, const std::optional<Array<double>>& pressure,
                             double width_px) {
  const size_t n = rows_of(pixels, 2, "pixels");
  PaintedStroke s;
  s.width_px = width_px;
  for (size_t i = 0; i < n; ++i) s.pixel.emplace_back(pixels.at(i, 0), pixels.at(i, 1));
  if (pressure) {
    if (rows_of(*pressure, 0, "pressure") != n)
      throw py::value_error("pressure must have one value per pixel");
    s.pressure.assign(pressure->data(), pressure->data() + n);
  }
  return s;
}

py::dict result_dict(const EmbeddingResult& result) {
  py::list strokes;
  for (const EmbeddedStroke& s : result.strokes) {
    const size_t n = s.position.size();
    Array<double> position({n, size_t(3)}), reference({n, size_t(2)});
    Array<double> radius(n), pressure(n), t(n);
    for (size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) position.mutable_at(i, c) = s.position[i][c];
      for (int c = 0; c < 2; ++c) reference.mutable_at(i, c) = s.reference_screen[i][c];
      radius.mutable_at(i) = s.world_radius[i];
      pressure.mutable_at(i) = s.pressure[i];
      t.mutable_at(i) = s.ray_parameter[i];
    }
    py::dict stroke;
    stroke["position"] = position, stroke["world_radius"] = radius, stroke["pressure"] = pressure;
    stroke["reference_screen"] = reference, stroke["ray_parameter"] = t;
    strokes.append(stroke);
  }
  py::dict out;
  out["strokes"] = strokes;
  out["field_queries"] = result.stats.field_queries;
  out["solver_iterations"] = result.stats.solver_iterations;
  return out;
}

LevelOffsetMode parse_offset_mode(const std::string& name) {
  if (name == "NONE") return LevelOffsetMode::None;
  if (name == "PER_STROKE") return LevelOffsetMode::PerStroke;
  if (name == "PER_POINT") return LevelOffsetMode::PerPoint;
  throw py::value_error("unknown level offset mode '" + name +
                        "' (expected NONE, PER_STROKE or PER_POINT)");
}

constexpr const char* kResultDoc =
    "Returns {'strokes': [dict per output stroke], 'field_queries': int, 'solver_iterations': int};"
    " each stroke has position (n,3), world_radius (n,), pressure (n,), reference_screen (n,2)"
    " pixels and ray_parameter (n,). Inner silhouettes cut a level-set stroke into several.";

}  // namespace

void bind_embedding(py::module_& m) {
  py::class_<SphereField, CanvasField, std::shared_ptr<SphereField>>(
      m, "SphereField", "f(x) = |x - center| - radius.")
      .def(py::init([](const std::array<double, 3>& center, double radius) {
             return std::make_shared<SphereField>(vec3(center), radius);
           }),
           py::arg("center"), py::arg("radius"));
  py::class_<TorusField, CanvasField, std::shared_ptr<TorusField>>(
      m, "TorusField", "A torus around the z axis through center.")
      .def(py::init([](const std::array<double, 3>& center, double major_radius, double minor_radius) {
             return std::make_shared<TorusField>(vec3(center), major_radius, minor_radius);
           }),
           py::arg("center"), py::arg("major_radius"), py::arg("minor_radius"));

  m.def(
      "embed_level_set",
      [](const CanvasField& field, const Camera& camera, const Array<double>& pixels,
         const std::optional<Array<double>>& pressure, double width_px, double level,
         const std::string& offset_mode, double offset_amplitude, uint64_t seed, bool refine) {
        const PaintedStroke stroke = painted_stroke(pixels, pressure, width_px);
        LevelSetTool tool;
        tool.level = level;
        tool.offset_mode = parse_offset_mode(offset_mode);
        tool.offset_amplitude = offset_amplitude;
        tool.seed = seed;
        tool.refine = refine;
        EmbeddingResult result;
        {
          py::gil_scoped_release release;
          result = embed_level_set(field, camera, stroke, tool);
        }
        return result_dict(result);
      },
      py::arg("field"), py::arg("camera"), py::arg("pixels"), py::arg("pressure") = py::none(),
      py::kw_only(), py::arg("width_px"), py::arg("level") = 0.0,
      py::arg("offset_mode") = "NONE", py::arg("offset_amplitude") = 0.0, py::arg("seed") = 0,
      py::arg("refine") = true,
      (std::string("Level set tool (§3.3.3): (N,2) pixels painted in `camera` onto level `level` "
                   "of `field`. ") + kResultDoc).c_str());

  const auto cross_level = [](bool feather) {
    return [feather](const CanvasField& field, const Camera& camera, const Array<double>& pixels,
                     const std::optional<Array<double>>& pressure, double width_px,
                     double level_start, double level_end, bool pin_reached_ends) {
      const PaintedStroke stroke = painted_stroke(pixels, pressure, width_px);
      CrossLevelTool tool;
      tool.level_start = level_start;
      tool.level_end = level_end;
      tool.pin_reached_ends = pin_reached_ends;
      EmbeddingResult result;
      {
        py::gil_scoped_release release;
        result = feather ? embed_feather(field, camera, stroke, tool) : embed_hair(field, camera, stroke, tool);
      }
      return result_dict(result);
    };
  };
  for (const bool feather : {false, true})
    m.def(feather ? "embed_feather" : "embed_hair", cross_level(feather), py::arg("field"),
          py::arg("camera"), py::arg("pixels"), py::arg("pressure") = py::none(), py::kw_only(),
          py::arg("width_px"), py::arg("level_start") = 0.0, py::arg("level_end") = 0.1,
          py::arg("pin_reached_ends") = true,
          (std::string(feather ? "Feather tool (§3.3.3): first point on level_start, leaving it "
                                 "tangentially; last on level_end. "
                               : "Hair tool (§3.3.3): first point on level_start, leaving it "
                                 "along the normal; last on level_end. ") + kResultDoc).c_str());
}

}  // namespace impasto::bindings
