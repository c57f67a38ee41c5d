#pragma once
// The `render(progress=None, progress_interval_s=0.1)` method shared by the renderers' bindings.
#include <pybind11/pybind11.h>

#include <functional>
#include <optional>

namespace impasto::bindings {

namespace py = pybind11;

// Runs renderer.render(report, progress_interval_s) with the GIL released, so TBB's threads
// and other Python threads run; report calls the Python `progress(tiles_done, tile_count)`
// on this thread with the GIL taken back. Returns renderer.render's result (False: cancelled).
template <typename Renderer>
bool render_with_python_progress(Renderer& renderer, const std::optional<py::function>& progress,
                                 double progress_interval_s) {
  std::function<bool(int, int)> report;
  if (progress) {
    report = [&progress](int done, int total) {
      py::gil_scoped_acquire acquire;
      return (*progress)(done, total).template cast<bool>();
    };
  }
  py::gil_scoped_release release;
  return renderer.render(report, progress_interval_s);
}

}  // namespace impasto::bindings
