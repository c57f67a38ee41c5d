# The _impasto module: thin pybind11 bindings, one source per core module.
pybind11_add_module(_impasto
  module.cpp
  base_bindings.cpp
  stroke_bindings.cpp
  render_bindings.cpp
  embedding_bindings.cpp
  animation_bindings.cpp
  canvas_bindings.cpp
  motion_bindings.cpp
)
target_link_libraries(_impasto PRIVATE impasto_core)
target_include_directories(_impasto PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
