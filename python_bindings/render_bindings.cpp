// Bindings of core/render: settings and the frame renderer.
#include "arrays.h"
#include "render_progress.h"
#include "render/frame_merge.h"
#include "render/frame_renderer.h"

#include <pybind11/stl.h>

#include <cstring>
#include <optional>

namespace impasto::bindings {

void bind_render(py::module_& m) {
  py::class_<RenderSettings>(m, "RenderSettings", "How a frame is composited.")
      .def(py::init([](const std::string& method, double depth_offset_per_stroke,
                       double paint_order_window, double paint_order_window_growth,
                       double smoothing, size_t fragment_memory_budget,
                       int tile_size, std::array<float, 4> background, bool deep_samples) {
             RenderSettings s;
             s.method = parse_composite_method(method);
             s.depth_offset_per_stroke = depth_offset_per_stroke;
             s.paint_order_window = paint_order_window;
             s.paint_order_window_growth = paint_order_window_growth;
             s.smoothing = smoothing;
             s.fragment_memory_budget = fragment_memory_budget;
             s.tile_size = tile_size;
             s.background = Vec4f(background[0], background[1], background[2], background[3]);
             s.deep_samples = deep_samples;
             return s;
           }),
           py::arg("method") = "DEPTH_OFFSET", py::arg("depth_offset_per_stroke") = 1e-5,
           py::arg("paint_order_window") = RenderSettings{}.paint_order_window,
           py::arg("paint_order_window_growth") = 0.0,
           py::arg("smoothing") = RenderSettings{}.smoothing,
           py::arg("fragment_memory_budget") = RenderSettings{}.fragment_memory_budget,
           py::arg("tile_size") = 64, py::arg("background") = std::array<float, 4>{0, 0, 0, 0},
           py::arg("deep_samples") = false,
           "method: 'DEPTH_OFFSET', 'MIXED_ORDER' or 'DEPTH_ONLY'; paint_order_window: d of "
           "mixed-order compositing (scene units, > 0); paint_order_window_growth: b in [0, 1) "
           "of the window d(z) = d + b z; smoothing: gamma in (0, 1]; "
           "fragment_memory_budget: bytes of tile A-buffers across all threads; deep_samples: "
           "keep each pixel's deep samples for write_deep_exr (mixed order or depth only, "
           "opaque layers).")
      .def_readwrite("depth_offset_per_stroke", &RenderSettings::depth_offset_per_stroke)
      .def_readwrite("paint_order_window", &RenderSettings::paint_order_window)
      .def_readwrite("paint_order_window_growth", &RenderSettings::paint_order_window_growth)
      .def_readwrite("smoothing", &RenderSettings::smoothing)
      .def_readwrite("fragment_memory_budget", &RenderSettings::fragment_memory_budget)
      .def_readwrite("tile_size", &RenderSettings::tile_size);

  py::class_<FrameRenderer>(m, "FrameRenderer", "One frame of a painting, rendered in tiles.")
      .def(py::init([](const Camera& camera, const Strokes& strokes, std::vector<Brush> brushes,
                       std::optional<CanvasTexture> canvas_texture, const RenderSettings& settings,
                       std::optional<std::array<int, 4>> window) {
             PixelRect w;
             if (window) w = {(*window)[0], (*window)[1], (*window)[2], (*window)[3]};
             if (window && w.empty()) throw py::value_error("render window is empty");
             return std::make_unique<FrameRenderer>(camera, strokes, std::move(brushes),
                                                    std::move(canvas_texture), settings, w);
           }),
           py::arg("camera"), py::arg("strokes"), py::arg("brushes"),
           py::arg("canvas_texture") = py::none(), py::arg("settings") = RenderSettings(),
           py::arg("window") = py::none())
      .def("prepare", &FrameRenderer::prepare, py::call_guard<py::gil_scoped_release>(),
           "Stamping, ordering and binning; ValueError on bad strokes.")
      .def_property_readonly("tile_count", &FrameRenderer::tile_count)
      .def(
          "write_deep_exr",
          [](const FrameRenderer& r, const std::string& path) {
            write_deep_exr(r.deep_image(), path);
          },
          py::arg("path"), py::call_guard<py::gil_scoped_release>(),
          "Writes the deep samples (settings.deep_samples) as a deep OpenEXR file; flattened, "
          "they equal combined() without the background. RuntimeError if it cannot be written.")
      .def("render_tiles", &FrameRenderer::render_tiles, py::arg("first"), py::arg("count"),
           py::call_guard<py::gil_scoped_release>())
      .def(
          "render",
          &render_with_python_progress<FrameRenderer>,
          py::arg("progress") = py::none(), py::arg("progress_interval_s") = 0.1,
          "prepare() and every tile. progress(tiles_done, tile_count) -> bool is called on "
          "this thread every progress_interval_s seconds and at the end; False cancels. "
          "Returns False if cancelled.")
      .def(
          "combined",
          [](const FrameRenderer& r) {
            const ImageRGBA& img = r.combined();
            Array<float> out({size_t(img.height()), size_t(img.width()), size_t(4)});
            std::memcpy(out.mutable_data(), img.data(), img.pixel_count() * sizeof(Vec4f));
            return out;
          },
          "(h,w,4) premultiplied RGBA, row 0 at the bottom.")
      .def(
          "depth",
          [](const FrameRenderer& r) {
            const ImageFloat& img = r.depth();
            Array<float> out({size_t(img.height()), size_t(img.width())});
            std::memcpy(out.mutable_data(), img.data(), img.pixel_count() * sizeof(float));
            return out;
          },
          "(h,w) depth of the nearest visible fragment, 1e10 where nothing was painted.")
      .def_property_readonly("splat_count", &FrameRenderer::splat_count)
      .def_property_readonly("stroke_count", &FrameRenderer::stroke_count);
  // The painting and the motion effects of one frame, merged per pixel (core/render/frame_merge.h).
  py::class_<MergedFrameRenderer>(m, "MergedFrameRenderer",
                                  "Strokes and motion-effect fragments merged per pixel, front to back.")
      .def(py::init([](MotionRenderer& motion, const FrameRenderer* strokes, bool deep_samples,
                       int rays_per_pixel, int tile_size, std::array<float, 4> background) {
             DeepImage painting;
             if (strokes) {
               py::gil_scoped_release release;
               painting = deep_samples ? strokes->deep_image()
                                       : flat_deep_image(strokes->combined(), strokes->depth());
             }
             FrameMergeSettings s;
             s.rays_per_pixel = rays_per_pixel;
             s.tile_size = tile_size;
             s.background = Vec4f(background[0], background[1], background[2], background[3]);
             return std::make_unique<MergedFrameRenderer>(motion, std::move(painting), s);
           }),
           py::arg("motion"), py::arg("strokes") = nullptr, py::arg("deep_samples") = false,
           py::arg("rays_per_pixel") = 1, py::arg("tile_size") = 32,
           py::arg("background") = std::array<float, 4>{0, 0, 0, 0}, py::keep_alive<1, 2>(),
           "motion: MotionRenderer of the same window (kept alive); strokes: a rendered "
           "FrameRenderer (background 0) or None; deep_samples: it kept deep samples (merge every "
           "fragment) rather than merging its flat image as one layer at its depth; "
           "rays_per_pixel: 1, 4, 9, ... stratified motion rays per pixel.")
      .def_property_readonly("tile_count", &MergedFrameRenderer::tile_count)
      .def(
          "add_fragments",
          [](MergedFrameRenderer& r, const Array<int32_t>& pixel_x, const Array<int32_t>& pixel_y,
             const Array<float>& color, const Array<float>& coverage, const Array<double>& depth) {
            const size_t n = rows_of(pixel_x, 0, "pixel_x");
            if (rows_of(pixel_y, 0, "pixel_y") != n || rows_of(color, 3, "color") != n ||
                rows_of(coverage, 0, "coverage") != n || rows_of(depth, 0, "depth") != n)
              throw py::value_error("pixel_x, pixel_y, color, coverage and depth must have the "
                                    "same length");
            for (size_t k = 0; k < n; ++k) {
              const float* c = color.data() + 3 * k;
              r.add_coverage_fragment(pixel_x.data()[k], pixel_y.data()[k],
                                      {Vec3f(c[0], c[1], c[2]), coverage.data()[k], depth.data()[k]});
            }
          },
          py::arg("pixel_x"), py::arg("pixel_y"), py::arg("color"), py::arg("coverage"),
          py::arg("depth"),
          "Fragments from outside the motion renderer (Python effects): full-frame pixel (n,), "
          "(n,) int32 each, lit colour (n, 3), coverage (n,), view depth (n,); merged on every "
          "sub-pixel ray of their pixel. ValueError for a pixel outside the window or non-finite "
          "values.")
      .def(
          "render",
          &render_with_python_progress<MergedFrameRenderer>,
          py::arg("progress") = py::none(), py::arg("progress_interval_s") = 0.1,
          "Every tile; progress(tiles_done, tile_count) -> bool on this thread, False cancels. "
          "Returns False if cancelled.")
      .def(
          "combined",
          [](const MergedFrameRenderer& r) {
            const ImageRGBA& img = r.combined();
            Array<float> out({size_t(img.height()), size_t(img.width()), size_t(4)});
            std::memcpy(out.mutable_data(), img.data(), img.pixel_count() * sizeof(Vec4f));
            return out;
          },
          "(h,w,4) premultiplied RGBA over the background, row 0 at the bottom.")
      .def(
          "depth",
          [](const MergedFrameRenderer& r) {
            const ImageFloat& img = r.depth();
            Array<float> out({size_t(img.height()), size_t(img.width())});
            std::memcpy(out.mutable_data(), img.data(), img.pixel_count() * sizeof(float));
            return out;
          },
          "(h,w) depth of the nearest fragment (stroke or motion) that adds alpha, 1e10 elsewhere.");

  m.def(
      "trace_fragment_arrays",
      [](const MotionRenderer& motion, int x0, int y0, int width, int height) {
        RectTraceFragments traced;
        {
          py::gil_scoped_release release;
          traced = rect_trace_fragments(motion, PixelRect{x0, y0, width, height});
        }
        const size_t count = traced.fragments.size();
        const py::ssize_t n = py::ssize_t(count);
        py::dict out;
        Array<int32_t> px({n}), py_({n}), object({n}), component({n}), triangle({n});
        Array<bool> visible({n});
        for (size_t k = 0; k < count; ++k) {
          const TraceFragment& f = traced.fragments[k];
          px.mutable_data()[k] = traced.pixel_x[k];
          py_.mutable_data()[k] = traced.pixel_y[k];
          object.mutable_data()[k] = f.object;
          component.mutable_data()[k] = f.component;
          triangle.mutable_data()[k] = f.triangle;
          visible.mutable_data()[k] = f.visible;
        }
        out["pixel_x"] = px;
        out["pixel_y"] = py_;
        out["object"] = object;
        out["component"] = component;
        out["triangle"] = triangle;
        out["visible"] = visible;
        const std::pair<const char*, TracePoint TraceFragment::*> points[] = {
            {"left", &TraceFragment::left}, {"right", &TraceFragment::right},
            {"center", &TraceFragment::center}};
        for (const auto& [name, member] : points) {
          Array<double> time({n}), depth({n}), position({n, py::ssize_t(3)}), normal({n, py::ssize_t(3)}),
              uv({n, py::ssize_t(2)}), velocity({n, py::ssize_t(3)}), reference({n, py::ssize_t(3)});
          for (size_t k = 0; k < count; ++k) {
            const TracePoint& p = traced.fragments[k].*member;
            time.mutable_data()[k] = p.time;
            depth.mutable_data()[k] = p.depth;
            for (int c = 0; c < 3; ++c) {
              position.mutable_data()[3 * k + size_t(c)] = p.position[c];
              normal.mutable_data()[3 * k + size_t(c)] = p.normal[c];
              velocity.mutable_data()[3 * k + size_t(c)] = p.motion[c];
              reference.mutable_data()[3 * k + size_t(c)] = p.reference[c];
            }
            uv.mutable_data()[2 * k] = p.uv.x;
            uv.mutable_data()[2 * k + 1] = p.uv.y;
          }
          const std::string prefix = std::string(name) + "_";
          out[py::str(prefix + "time")] = time;
          out[py::str(prefix + "depth")] = depth;
          out[py::str(prefix + "position")] = position;
          out[py::str(prefix + "normal")] = normal;
          out[py::str(prefix + "uv")] = uv;
          out[py::str(prefix + "motion")] = velocity;
          out[py::str(prefix + "reference")] = reference;
        }
        return out;
      },
      py::arg("motion"), py::arg("x0"), py::arg("y0"), py::arg("width"), py::arg("height"),
      "The trace fragments of the rays through the pixel centres of the rectangle (full-frame "
      "pixels), for effects written in Python: a dict of (n,) / (n, k) arrays pixel_x, pixel_y, "
      "object, component, triangle, visible and, for each of left / right / center, _time, "
      "_depth, _position, _normal, _uv, _motion, _reference. motion.prepare() first.");
}

}  // namespace impasto::bindings
