// _impasto: the core library for Python (and Blender). See docs/python_module.md.
#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace impasto::bindings {
void bind_base(py::module_& m);
void bind_stroke(py::module_& m);
void bind_render(py::module_& m);
void bind_canvas(py::module_& m);     // binds CanvasField, so before bind_embedding
void bind_embedding(py::module_& m);
void bind_animation(py::module_& m);
void bind_motion(py::module_& m);
}  // namespace impasto::bindings

PYBIND11_MODULE(_impasto, m) {
  m.doc() = "impasto core: cameras, strokes, brush stamping and compositing";
  m.attr("PYTHON_VERSION") = py::str(PY_VERSION);
  impasto::bindings::bind_base(m);
  impasto::bindings::bind_stroke(m);
  impasto::bindings::bind_render(m);
  impasto::bindings::bind_canvas(m);
  impasto::bindings::bind_embedding(m);
  impasto::bindings::bind_animation(m);
  impasto::bindings::bind_motion(m);
}
