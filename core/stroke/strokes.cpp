#include "stroke/strokes.h"

#include <cmath>
#include <stdexcept>

namespace impasto {

namespace {
template <typename T>
void append_vector(std::vector<T>& to, const std::vector<T>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument(message); }

std::string at_stroke(int stroke) { return "stroke " + std::to_string(stroke); }
}  // namespace

void Strokes::append(const Strokes& other) {
  const int32_t offset = int32_t(position.size());
  if (stroke_start.empty()) stroke_start.push_back(0);
  for (size_t k = 1; k < other.stroke_start.size(); ++k)
    stroke_start.push_back(other.stroke_start[k] + offset);
  append_vector(position, other.position);
  append_vector(world_radius, other.world_radius);
  append_vector(pressure, other.pressure);
  append_vector(reference_screen, other.reference_screen);
  append_vector(color, other.color);
  append_vector(width_px, other.width_px);
  append_vector(spacing, other.spacing);
  append_vector(flow, other.flow);
  append_vector(stroke_number, other.stroke_number);
  append_vector(seed, other.seed);
  append_vector(brush, other.brush);
  append_vector(pressure_width, other.pressure_width);
  append_vector(pressure_flow, other.pressure_flow);
  append_vector(jitter_rotation, other.jitter_rotation);
  append_vector(jitter_flow, other.jitter_flow);
  append_vector(jitter_width, other.jitter_width);
  append_vector(opacity, other.opacity);
}

void validate_strokes(const Strokes& s, int brush_count) {
  const size_t points = s.position.size();
  if (s.world_radius.size() != points || s.pressure.size() != points ||
      s.reference_screen.size() != points)
    fail("per-point arrays (position, world_radius, pressure, reference_screen) differ in length");
  if (s.stroke_start.empty()) {
    if (points != 0) fail("points given without stroke_start offsets");
    return;
  }
  const size_t strokes = s.stroke_start.size() - 1;
  for (const size_t n : {s.color.size(), s.width_px.size(), s.spacing.size(), s.flow.size(),
                         s.stroke_number.size(), s.seed.size(), s.brush.size(),
                         s.pressure_width.size(), s.pressure_flow.size(),
                         s.jitter_rotation.size(), s.jitter_flow.size(), s.jitter_width.size(),
                         s.opacity.size()})
    if (n != strokes)
      fail("per-stroke arrays must have one entry per stroke (" + std::to_string(strokes) + ")");
  if (s.stroke_start.front() != 0 || size_t(s.stroke_start.back()) != points)
    fail("stroke_start must begin at 0 and end at the point count");
  for (size_t k = 0; k < strokes; ++k) {
    const int stroke = int(k);
    if (s.stroke_start[k + 1] <= s.stroke_start[k]) fail(at_stroke(stroke) + " has no points");
    if (!std::isfinite(s.width_px[k]) || s.width_px[k] <= 0.0f)
      fail(at_stroke(stroke) + " has a width that is not a positive number");
    if (!std::isfinite(s.spacing[k]) || s.spacing[k] < 0.01f)
      fail(at_stroke(stroke) + " has a spacing below 0.01 of the splat width");
    if (!std::isfinite(s.flow[k]) || s.flow[k] < 0.0f || s.flow[k] > 1.0f)
      fail(at_stroke(stroke) + " has a flow outside [0, 1]");
    if (!std::isfinite(s.color[k].x + s.color[k].y + s.color[k].z))
      fail(at_stroke(stroke) + " has a non-finite colour");
    if (s.brush[k] < 0 || s.brush[k] >= brush_count)
      fail(at_stroke(stroke) + " uses brush " + std::to_string(s.brush[k]) + " but only " +
           std::to_string(brush_count) + " brushes are loaded");
    for (const float a : {s.pressure_width[k], s.pressure_flow[k], s.jitter_flow[k],
                          s.jitter_width[k]})
      if (!std::isfinite(a) || a < 0.0f || a > 1.0f)
        fail(at_stroke(stroke) + " has a pressure or jitter amount outside [0, 1]");
    if (!(s.opacity[k] >= 0.0f && s.opacity[k] <= 1.0f))
      fail(at_stroke(stroke) + " has a layer opacity outside [0, 1]");
    if (!std::isfinite(s.jitter_rotation[k]))
      fail(at_stroke(stroke) + " has a non-finite rotation jitter");
    for (int i = s.stroke_start[k]; i < s.stroke_start[k + 1]; ++i) {
      const Vec3f& p = s.position[i];
      const auto where = [&] {
        return at_stroke(stroke) + " point " + std::to_string(i - s.stroke_start[k]);
      };
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        fail(where() + " has a non-finite position");
      if (!std::isfinite(s.world_radius[i]) || s.world_radius[i] < 0.0f)
        fail(where() + " has a negative or non-finite world radius");
      if (!std::isfinite(s.pressure[i]) || s.pressure[i] < 0.0f || s.pressure[i] > 1.0f)
        fail(where() + " has a pressure outside [0, 1]");
      if (!std::isfinite(s.reference_screen[i].x) || !std::isfinite(s.reference_screen[i].y))
        fail(where() + " has a non-finite reference screen position");
    }
  }
}

}  // namespace impasto
