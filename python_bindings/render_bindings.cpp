// Bindings of core/render: settings and the frame renderer.
#include "arrays.h"
#include "render/frame_renderer.h"

#include <pybind11/stl.h>

#include <cstring>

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
          [](FrameRenderer& renderer, std::optional<py::function> progress,
             double progress_interval_s) {
            std::function<bool(int, int)> report;
            if (progress) {
              // Called on this thread while the tiles render; Python needs the GIL back.
              report = [&progress](int done, int total) {
                py::gil_scoped_acquire acquire;
                return (*progress)(done, total).cast<bool>();
              };
            }
            py::gil_scoped_release release;
            return renderer.render(report, progress_interval_s);
          },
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
}

}  // namespace impasto::bindings
