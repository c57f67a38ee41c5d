# The _impasto module: thin pybind11 bindings, one source per core module, built once for each
# Python in IMPASTO_PYTHONS (each Blender embeds one Python, and an extension module serves one
# minor version). The file names carry the Python's tag (_impasto.cpython-311-x86_64-linux-gnu.so,
# _impasto.cpython-313-...), so that the modules lie side by side in the add-on folder and each
# Python imports its own.
set(impasto_binding_sources
  module.cpp
  base_bindings.cpp
  stroke_bindings.cpp
  render_bindings.cpp
  embedding_bindings.cpp
  animation_bindings.cpp
  canvas_bindings.cpp
  motion_bindings.cpp
)

# Debian's pybind11 headers, for a Python that has no pybind11 package of its own.
# (Not find_package(pybind11): its config looks for one Python of its own.)
find_path(IMPASTO_PYBIND11_INCLUDE pybind11/pybind11.h REQUIRED)

# The interpreter's version, C headers, extension-module suffix and pybind11 headers (its own
# pybind11 package when it has one: Debian 12's pybind11 2.10 predates Python 3.12).
set(impasto_probe_python [=[
import sys, sysconfig
try:
    import pybind11
    pybind11_include = pybind11.get_include()
except ImportError:
    pybind11_include = ""
print(f"{sys.version_info[0]}.{sys.version_info[1]}", sysconfig.get_paths()["include"],
      sysconfig.get_config_var("EXT_SUFFIX"), pybind11_include, sep=";", end="")
]=])

set(IMPASTO_PYTHON_MODULES "")
foreach(interpreter IN LISTS IMPASTO_PYTHONS)
  execute_process(COMMAND ${interpreter} -c "${impasto_probe_python}"
                  OUTPUT_VARIABLE probe RESULT_VARIABLE probe_failed ERROR_VARIABLE probe_error)
  if(probe_failed)
    message(FATAL_ERROR "IMPASTO_PYTHONS: ${interpreter} does not run: ${probe_error}")
  endif()
  list(GET probe 0 version)
  list(GET probe 1 include_dir)
  list(GET probe 2 suffix)
  list(GET probe 3 pybind11_include)
  if(NOT EXISTS ${include_dir}/Python.h)
    message(FATAL_ERROR "IMPASTO_PYTHONS: ${interpreter} (Python ${version}) has no C headers "
                        "in ${include_dir} (Debian: python3-dev)")
  endif()
  if(NOT pybind11_include)
    set(pybind11_include ${IMPASTO_PYBIND11_INCLUDE})
  endif()
  string(REPLACE "." "" digits ${version})
  set(target _impasto_py${digits})
  if(TARGET ${target})
    message(FATAL_ERROR "IMPASTO_PYTHONS names two interpreters of Python ${version}")
  endif()
  add_library(${target} MODULE ${impasto_binding_sources})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${pybind11_include}
                                               ${include_dir})
  target_link_libraries(${target} PRIVATE impasto_core)
  # As pybind11_add_module does: only PyInit__impasto is exported; no libpython on Linux (the
  # interpreter that imports the module provides it).
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME _impasto PREFIX "" SUFFIX "${suffix}"
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/python${version})
  message(STATUS "impasto: _impasto for Python ${version} (${interpreter}), pybind11 headers "
                 "${pybind11_include}")
  list(APPEND IMPASTO_PYTHON_MODULES ${target})
endforeach()
set(IMPASTO_PYTHON_MODULES ${IMPASTO_PYTHON_MODULES} PARENT_SCOPE)
