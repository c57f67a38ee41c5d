#pragma once
// Vector types used throughout the core: GLM, double precision for geometry that must match
// Blender's projection to 1e-4 pixel, single precision for per-splat and per-pixel data.
#include <glm/glm.hpp>

namespace impasto {

using Vec2 = glm::dvec2;
using Vec3 = glm::dvec3;
using Vec4 = glm::dvec4;
using Mat4 = glm::dmat4;  // column-major, as GLM and OpenGL

using Vec2f = glm::vec2;
using Vec3f = glm::vec3;
using Vec4f = glm::vec4;

}  // namespace impasto
