cmake_minimum_required(VERSION 3.18)
project(impasto VERSION 0.1.0 LANGUAGES CXX)

# impasto: painterly 3D animation for Blender.
#   impasto_core     C++17 library, knows nothing of Blender (core/)
#   _impasto_pyXY    the pybind11 module _impasto for each Python in IMPASTO_PYTHONS
#   impasto_tests    one GoogleTest executable, run by ctest (tests/core/)
#   impasto_bench_*  benchmarks (tests/bench/), run by scripts/bench NAME
#   addon            the add-on folder Blender loads: build/blender_scripts/addons/impasto
#   addon_zip        build/impasto-<version>.zip for Preferences > Add-ons > Install

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(IMPASTO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(IMPASTO_PYTHON "Build the pybind11 module and the add-on" ON)
option(IMPASTO_BENCH "Build the benchmarks" ON)
# The CPU the motion renderer is built for (GCC's -march, core/CMakeLists.txt): "native" is the
# building machine, whose SIMD width its 8-lane patch test needs to be fast (one AVX-512
# register); name a common subset (e.g. x86-64-v3) when one build serves several machines.
set(IMPASTO_CPU "native" CACHE STRING "GCC -march value for the motion renderer's code")

if(IMPASTO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# No fused multiply-adds the source does not ask for: a * b - c * d stays exactly zero when the
# products are equal, which geometric tests rely on, whatever the CPU.
add_compile_options(-ffp-contract=off)

find_package(TBB REQUIRED)
# Debian's OpenImageIOConfig.cmake names /usr/include/opencv4 (from libopencv-dev, which
# impasto does not need) as an include directory; use the library directly instead.
find_path(OIIO_INCLUDE_DIR OpenImageIO/imageio.h REQUIRED)
find_library(OIIO_LIBRARY OpenImageIO REQUIRED)
find_library(OIIO_UTIL_LIBRARY OpenImageIO_Util REQUIRED)
add_library(impasto_oiio INTERFACE)
target_include_directories(impasto_oiio INTERFACE ${OIIO_INCLUDE_DIR})
target_link_libraries(impasto_oiio INTERFACE ${OIIO_LIBRARY} ${OIIO_UTIL_LIBRARY})
find_package(glm REQUIRED)
# canvas/ and motion/ only. Embree 4 (Debian 13) or 3 (Debian 12): core/base/embree.h hides
# the difference.
find_package(embree 4 QUIET)
if(NOT embree_FOUND)
  find_package(embree 3 REQUIRED)
endif()
message(STATUS "Embree ${embree_VERSION}")
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(core)

enable_testing()
find_package(GTest REQUIRED)
add_subdirectory(tests/core)

if(IMPASTO_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/bench)
endif()

if(IMPASTO_PYTHON)
  # Debian's Blender embeds Debian's /usr/bin/python3; PyPI's bpy runs in the Python its wheel
  # is built for (scripts/common.sh lists them: bpy 4.5 on 3.11, 5.x on 3.13).
  set(IMPASTO_PYTHONS /usr/bin/python3 CACHE STRING
      "Python interpreters to build the _impasto module for (a ;-list, one per minor version)")
  add_subdirectory(python_bindings)
  add_subdirectory(blender_addon)
endif()
