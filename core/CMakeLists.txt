# The core library: one concept per header/source pair, grouped by module (see shared/DESIGN.md).
# The motion renderer, the hot loop of stylized motion frames, is built for the CPU of
# IMPASTO_CPU (below).
set(impasto_motion_sources
  motion/time_aggregate_object.cpp
  motion/adaptive_sampling.cpp
  motion/bilinear_patch.cpp
  motion/back_faces.cpp
  motion/tao_intersector.cpp
  motion/traces.cpp
  motion/motion_shading.cpp
  motion/motion_effects.cpp
  motion/coverage_composite.cpp
  motion/motion_renderer.cpp
  render/frame_merge.cpp
)
add_library(impasto_core
  base/camera.cpp
  base/frame_memory.cpp
  base/image.cpp
  base/tiles.cpp
  stroke/strokes.cpp
  stroke/brush.cpp
  stroke/canvas_texture.cpp
  stroke/stamping.cpp
  composite/splat_rasterizer.cpp
  composite/depth_offset.cpp
  composite/mixed_order.cpp
  composite/a_buffer.cpp
  composite/layer_opacity.cpp
  composite/deep_image.cpp
  composite/depth_slices.cpp
  canvas/canvas_field.cpp
  render/frame_renderer.cpp
  embedding/view_ray.cpp
  embedding/analytic_fields.cpp
  embedding/embedding_objective.cpp
  embedding/embedding_initialization.cpp
  embedding/stroke_refinement.cpp
  embedding/embedding_tools.cpp
  animation/configuration_interpolation.cpp
  animation/temporal_keys.cpp
  animation/closest_triangle.cpp
  animation/skinning.cpp
  animation/keyed_points.cpp
  animation/shaping_tools.cpp
  canvas/proxy_mesh.cpp
  canvas/proxy_distance.cpp
  canvas/sculpted_canvas.cpp
  embedding/ray_field_model.cpp
  ${impasto_motion_sources}
)
target_include_directories(impasto_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(impasto_core PUBLIC glm::glm Eigen3::Eigen TBB::tbb TBB::tbbmalloc
                                   PRIVATE impasto_oiio embree)
target_compile_options(impasto_core PRIVATE $<$<CONFIG:Release>:-O3>)
target_compile_definitions(impasto_core PRIVATE IMPASTO_EMBREE_MAJOR=${embree_VERSION_MAJOR})
# No core code reads errno after a math call: without it, sqrt and friends can run in SIMD.
target_compile_options(impasto_core PRIVATE -fno-math-errno)
# The motion sources for the CPU of IMPASTO_CPU (the rest of the core does not gain from it, and
# Eigen's AVX-512 code makes GCC 12 warn).
set_source_files_properties(${impasto_motion_sources} PROPERTIES COMPILE_OPTIONS
                            -march=${IMPASTO_CPU})
# The patch test's SIMD lanes (GCC vector extensions) may be wider than the CPU's registers:
# GCC warns that they would be passed differently then, but they never cross a function call.
set_property(SOURCE motion/bilinear_patch.cpp APPEND PROPERTY COMPILE_OPTIONS -Wno-psabi)
