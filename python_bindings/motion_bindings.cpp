// Bindings of core/motion: time aggregate objects, sample times, effects, shaders and the
// motion renderer. Documented once in the core headers; docstrings here say shapes and units.
#include "arrays.h"
#include "render_progress.h"
#include "motion/adaptive_sampling.h"
#include "motion/motion_renderer.h"

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <cstring>
#include <optional>

namespace impasto::bindings {

namespace {

Vec3 vec3(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }

std::shared_ptr<TimeAggregateObject> make_tao(const Array<double>& times,
                                              const Array<double>& positions,
                                              const Array<int32_t>& triangles,
                                              std::optional<Array<double>> uvs,
                                              std::optional<Array<double>> reference_positions) {
  rows_of(times, 0, "times");
  if (positions.ndim() != 3 || positions.shape(2) != 3)
    throw py::value_error("positions must have shape (samples, vertices, 3)");
  const size_t samples = size_t(positions.shape(0)), vertices = size_t(positions.shape(1));
  std::vector<std::vector<Vec3>> sampled(samples, std::vector<Vec3>(vertices));
  const double* p = positions.data();
  for (size_t i = 0; i < samples; ++i)
    for (size_t j = 0; j < vertices; ++j, p += 3) sampled[i][j] = Vec3(p[0], p[1], p[2]);
  const size_t faces = rows_of(triangles, 3, "triangles");
  std::vector<std::array<int, 3>> tris(faces);
  std::memcpy(tris.data(), triangles.data(), faces * sizeof(tris[0]));
  std::vector<Vec2> uv;
  if (uvs) uv = to_vector<Vec2, 2>(*uvs, "uvs");
  std::vector<Vec3> reference;
  if (reference_positions) reference = to_vector<Vec3, 3>(*reference_positions, "reference_positions");
  py::gil_scoped_release release;
  return std::make_shared<TimeAggregateObject>(
      std::vector<double>(times.data(), times.data() + times.size()), sampled, std::move(tris),
      std::move(uv), std::move(reference));
}

Array<float> image_array(const ImageRGBA& img) {
  Array<float> out({size_t(img.height()), size_t(img.width()), size_t(4)});
  std::memcpy(out.mutable_data(), img.data(), img.pixel_count() * sizeof(Vec4f));
  return out;
}

}  // namespace

void bind_motion(py::module_& m) {
  py::class_<TimeAggregateObject, std::shared_ptr<TimeAggregateObject>>(
      m, "TimeAggregateObject",
      "N_t samples of a mesh with static topology (thesis 5.3.1) and its swept edges.")
      .def(py::init(&make_tao), py::arg("times"), py::arg("positions"), py::arg("triangles"),
           py::arg("uvs") = py::none(), py::arg("reference_positions") = py::none(),
           "times: (N_t,) strictly increasing; positions: (N_t, V, 3) world units; triangles: "
           "(F, 3) int32; uvs: (V, 2) or None; reference_positions: (V, 3) rest pose or None "
           "(= positions[0]). ValueError names a bad sample, time or index.")
      .def_property_readonly("sample_count", &TimeAggregateObject::sample_count)
      .def_property_readonly("vertex_count", &TimeAggregateObject::vertex_count)
      .def_property_readonly("triangle_count", &TimeAggregateObject::triangle_count)
      .def_property_readonly("edge_count", &TimeAggregateObject::edge_count)
      .def_property_readonly("times", &TimeAggregateObject::times)
      .def_property_readonly("memory_bytes", &TimeAggregateObject::memory_bytes);

  m.def("uniform_sample_times", &uniform_sample_times, py::arg("time_begin"), py::arg("time_end"),
        py::arg("count"), "count evenly spaced times over [time_begin, time_end].");
  m.def(
      "adaptive_sample_times",
      [](const std::function<Array<double>(double)>& positions_at, double time_begin,
         double time_end, int initial_count, double coarsen_threshold_rad,
         double refine_threshold_rad, int max_samples, std::vector<int> vertex_subset) {
        AdaptiveSamplingSettings s;
        s.initial_count = initial_count;
        s.coarsen_threshold_rad = coarsen_threshold_rad;
        s.refine_threshold_rad = refine_threshold_rad;
        s.max_samples = max_samples;
        s.vertex_subset = std::move(vertex_subset);
        return adaptive_sample_times(
            [&](double t) { return to_vector<Vec3, 3>(positions_at(t), "positions_at(t)"); },
            time_begin, time_end, s);
      },
      py::arg("positions_at"), py::arg("time_begin"), py::arg("time_end"),
      py::arg("initial_count") = 16, py::arg("coarsen_threshold_rad") = 0.01,
      py::arg("refine_threshold_rad") = 0.1, py::arg("max_samples") = 200,
      py::arg("vertex_subset") = std::vector<int>{},
      "Sample times by Eq. 5.1; positions_at(t) -> (V, 3) vertex positions at time t.");

  py::class_<MotionEffect>(m, "MotionEffect", "One effect of an object's stack (Algorithms 3-7).")
      .def(py::init([](const std::string& kind, std::optional<double> time_begin,
                       std::optional<double> time_end, double time, double time_shift,
                       bool include_occluded, float opacity, std::vector<double> weights,
                       std::vector<int> seed_vertices, double line_width, double line_length,
                       double strobe_spacing, double strobe_length, double strobe_fade_time,
                       double angle_falloff) {
             MotionEffect e;
             e.kind = parse_motion_effect_kind(kind);
             if (time_begin) e.time_begin = *time_begin;
             if (time_end) e.time_end = *time_end;
             e.time = time;
             e.time_shift = time_shift;
             e.include_occluded = include_occluded;
             e.opacity = opacity;
             e.weights = std::move(weights);
             e.seed_vertices = std::move(seed_vertices);
             e.line_width = line_width;
             e.line_length = line_length;
             e.strobe_spacing = strobe_spacing;
             e.strobe_length = strobe_length;
             e.strobe_fade_time = strobe_fade_time;
             e.angle_falloff = angle_falloff;
             return e;
           }),
           py::arg("kind") = "INSTANT_RENDER", py::arg("time_begin") = py::none(),
           py::arg("time_end") = py::none(), py::arg("time") = 0.0, py::arg("time_shift") = 0.0,
           py::arg("include_occluded") = false, py::arg("opacity") = 1.0f,
           py::arg("weights") = std::vector<double>{}, py::arg("seed_vertices") = std::vector<int>{},
           py::arg("line_width") = 0.05, py::arg("line_length") = 1.0,
           py::arg("strobe_spacing") = 0.1, py::arg("strobe_length") = 0.0,
           py::arg("strobe_fade_time") = 0.0, py::arg("angle_falloff") = 0.0,
           "kind: 'INSTANT_RENDER', 'MOTION_BLUR', 'SPEED_LINES' or 'STROBOSCOPIC'; time range "
           "None = unbounded; time: the instant (instant render) or current time; weights: w(t) "
           "sampled evenly over [time_begin, time_end] (blur); seed_vertices, line_width "
           "(reference units), line_length (time) for speed lines; strobe_* for stroboscopic "
           "images; time_shift: Algorithm 6 magnitude (negative: fast parts lag).");

  py::class_<SurfaceShader>(m, "SurfaceShader", "SHADE: base colour or texture, Lambert + ambient.")
      .def(py::init([](std::array<double, 3> base_color, std::array<double, 3> ambient,
                       std::vector<std::tuple<bool, std::array<double, 3>, std::array<double, 3>>> lights,
                       std::optional<Array<float>> texture) {
             SurfaceShader s;
             s.base_color = vec3(base_color);
             s.ambient = vec3(ambient);
             for (const auto& [directional, vector, color] : lights)
               s.lights.push_back({directional, vec3(vector), vec3(color)});
             if (texture) {
               if (texture->ndim() != 3 || texture->shape(2) != 4)
                 throw py::value_error("texture must have shape (height, width, 4)");
               auto image = std::make_shared<ImageRGBA>(int(texture->shape(1)), int(texture->shape(0)));
               std::memcpy(image->data(), texture->data(), image->pixel_count() * sizeof(Vec4f));
               s.texture = image;
             }
             return s;
           }),
           py::arg("base_color") = std::array<double, 3>{0.8, 0.8, 0.8},
           py::arg("ambient") = std::array<double, 3>{0.1, 0.1, 0.1},
           py::arg("lights") = std::vector<std::tuple<bool, std::array<double, 3>, std::array<double, 3>>>{},
           py::arg("texture") = py::none(),
           "lights: list of (directional, direction-to-light or position, rgb); texture: "
           "(h, w, 4) float32 linear RGBA, row 0 at v = 0, sampled at the mesh uvs.");

  py::class_<MotionObject>(m, "MotionObject", "A TAO with its shader and effect stack.")
      .def(py::init([](std::shared_ptr<TimeAggregateObject> tao, const SurfaceShader& shader,
                       std::vector<MotionEffect> effects) {
             return MotionObject{std::move(tao), shader, std::move(effects)};
           }),
           py::arg("tao"), py::arg("shader") = SurfaceShader(),
           py::arg("effects") = std::vector<MotionEffect>{MotionEffect{}});

  py::class_<MotionRenderSettings>(m, "MotionRenderSettings", "How a motion frame is rendered.")
      .def(py::init([](double trace_time_step, int rays_per_pixel, int tile_size,
                       std::array<float, 4> background, bool skip_hidden_back_faces) {
             MotionRenderSettings s;
             s.trace_time_step = trace_time_step;
             s.rays_per_pixel = rays_per_pixel;
             s.tile_size = tile_size;
             s.background = Vec4f(background[0], background[1], background[2], background[3]);
             s.skip_hidden_back_faces = skip_hidden_back_faces;
             return s;
           }),
           py::arg("trace_time_step") = 0.0, py::arg("rays_per_pixel") = 1,
           py::arg("tile_size") = 32, py::arg("background") = std::array<float, 4>{0, 0, 0, 0},
           py::arg("skip_hidden_back_faces") = true,
           "trace_time_step: dt of 5.3.4 (0 = smallest mean sample spacing of the TAOs); "
           "rays_per_pixel: 1, 4, 9, ... stratified sub-pixel rays; skip_hidden_back_faces: "
           "leave out the back faces of closed meshes whose effects read only visible fragments.")
      .def_readonly("skip_hidden_back_faces", &MotionRenderSettings::skip_hidden_back_faces);

  py::class_<MotionRenderer>(m, "MotionRenderer", "One frame of stylized motion, in tiles.")
      .def(py::init([](const Camera& camera, std::vector<MotionObject> objects,
                       const MotionRenderSettings& settings,
                       std::optional<std::array<int, 4>> window) {
             PixelRect w;
             if (window) w = {(*window)[0], (*window)[1], (*window)[2], (*window)[3]};
             if (window && w.empty()) throw py::value_error("render window is empty");
             return std::make_unique<MotionRenderer>(camera, std::move(objects), settings, w);
           }),
           py::arg("camera"), py::arg("objects"), py::arg("settings") = MotionRenderSettings(),
           py::arg("window") = py::none())
      .def("prepare", &MotionRenderer::prepare, py::call_guard<py::gil_scoped_release>(),
           "Builds the Embree scenes of the TAOs.")
      .def_property_readonly("tile_count", &MotionRenderer::tile_count)
      .def_property_readonly("trace_time_step", &MotionRenderer::trace_time_step)
      .def_property_readonly("memory_bytes", &MotionRenderer::memory_bytes)
      .def(
          "render",
          &render_with_python_progress<MotionRenderer>,
          py::arg("progress") = py::none(), py::arg("progress_interval_s") = 0.1,
          "Every tile; progress(tiles_done, tile_count) -> bool on this thread, False cancels. "
          "Returns False if cancelled.")
      .def(
          "coverage_fragments",
          [](const MotionRenderer& r, double x, double y) {
            std::vector<CoverageFragment> f;
            {
              py::gil_scoped_release release;
              f = r.coverage_fragments(Vec2(x, y));
            }
            Array<double> out({f.size(), size_t(5)});
            double* o = out.mutable_data();
            for (const CoverageFragment& c : f)
              *o++ = c.color.r, *o++ = c.color.g, *o++ = c.color.b, *o++ = c.coverage, *o++ = c.depth;
            return out;
          },
          py::arg("x"), py::arg("y"),
          "(n, 5) rows (r, g, b, coverage, depth) emitted along the ray through full-frame pixel "
          "coordinate (x, y), before compositing; prepare() first.")
      .def("combined", [](const MotionRenderer& r) { return image_array(r.combined()); },
           "(h, w, 4) premultiplied RGBA, row 0 at the bottom; alpha = accumulated coverage.")
      .def(
          "depth",
          [](const MotionRenderer& r) {
            const ImageFloat& img = r.depth();
            Array<float> out({size_t(img.height()), size_t(img.width())});
            std::memcpy(out.mutable_data(), img.data(), img.pixel_count() * sizeof(float));
            return out;
          },
          "(h, w) view depth of the nearest covering fragment, 1e10 where nothing is.");
}

}  // namespace impasto::bindings
