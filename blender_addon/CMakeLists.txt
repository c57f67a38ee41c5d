# The add-on as Blender loads it: build/blender_scripts/addons/impasto/ holds the Python
# package, the GLSL shaders and the _impasto module for each Python. Point BLENDER_USER_SCRIPTS at
# build/blender_scripts and start Blender with --addons impasto.
set(IMPASTO_SCRIPTS_DIR ${CMAKE_BINARY_DIR}/blender_scripts)
set(IMPASTO_ADDON_DIR ${IMPASTO_SCRIPTS_DIR}/addons/impasto)

file(GLOB_RECURSE IMPASTO_ADDON_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/impasto/*.py)
file(GLOB IMPASTO_SHADER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/shaders/*.glsl)

set(impasto_module_files "")
foreach(module IN LISTS IMPASTO_PYTHON_MODULES)
  list(APPEND impasto_module_files $<TARGET_FILE:${module}>)
endforeach()

add_custom_target(addon ALL
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${IMPASTO_ADDON_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/impasto ${IMPASTO_ADDON_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_SOURCE_DIR}/shaders ${IMPASTO_ADDON_DIR}/shaders
  COMMAND ${CMAKE_COMMAND} -E copy ${impasto_module_files} ${IMPASTO_ADDON_DIR}/
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${IMPASTO_ADDON_DIR}/__pycache__
  DEPENDS ${IMPASTO_PYTHON_MODULES} ${IMPASTO_ADDON_SOURCES} ${IMPASTO_SHADER_SOURCES}
  COMMENT "Assembling the add-on in ${IMPASTO_ADDON_DIR}")

# A zip that Preferences > Add-ons > Install accepts: one top-level folder named impasto.
set(IMPASTO_ZIP ${CMAKE_BINARY_DIR}/impasto-${PROJECT_VERSION}.zip)
add_custom_target(addon_zip
  COMMAND ${CMAKE_COMMAND} -E rm -f ${IMPASTO_ZIP}
  COMMAND ${CMAKE_COMMAND} -E tar cf ${IMPASTO_ZIP} --format=zip impasto
  WORKING_DIRECTORY ${IMPASTO_SCRIPTS_DIR}/addons
  DEPENDS addon
  COMMENT "Packing ${IMPASTO_ZIP}")
