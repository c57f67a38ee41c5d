#pragma once
// The stroke model of thesis Eqs. 2.1-2.2, stored as flat arrays (structure of arrays) so that
// Blender's mesh attributes and numpy arrays map onto it without per-stroke objects.
//
//   S   = <P, T, c, rho, sigma, s>   a stroke: points, brush, colour, screen width, spacing,
//                                    stroke number
//   P_i = <p_i, r_i>                 a point: world position and world radius
//
// Point arrays have one entry per point of every stroke, stroke after stroke; stroke k owns
// points [stroke_start[k], stroke_start[k + 1]).
#include "base/vec.h"

#include <cstdint>
#include <string>
#include <vector>

namespace impasto {

struct Strokes {
  // Per point.
  std::vector<Vec3f> position;          // p_i, world space, scene units
  std::vector<float> world_radius;      // r_i: half the painted width, projected to world units
  std::vector<float> pressure;          // pen pressure in [0, 1] (1 for mouse strokes)
  std::vector<Vec2f> reference_screen;  // r-hat_i: screen position at paint time, pixels

  // Per stroke; stroke_start has stroke_count() + 1 entries, the last one = point count.
  std::vector<int32_t> stroke_start;
  std::vector<Vec3f> color;           // c, linear RGB (not premultiplied)
  std::vector<float> width_px;        // rho, painted screen width in pixels
  std::vector<float> spacing;         // sigma, splat spacing as a fraction of splat width
  std::vector<float> flow;            // per-splat alpha factor in [0, 1] (§2.1.3)
  std::vector<int32_t> stroke_number; // s, paint order across the whole painting
  std::vector<uint32_t> seed;         // per-stroke jitter seed (§2.1.4)
  std::vector<int32_t> brush;         // index into the brush list
  std::vector<float> pressure_width;  // how much pressure scales width, in [0, 1]
  std::vector<float> pressure_flow;   // how much pressure scales flow, in [0, 1]
  std::vector<float> jitter_rotation; // rotation jitter amplitude, radians
  std::vector<float> jitter_flow;     // flow jitter amplitude, fraction of flow in [0, 1]
  std::vector<float> jitter_width;    // width jitter amplitude, fraction of width in [0, 1]
  // The opacity of the stroke's layer in [0, 1] (§4.4.1): applied after compositing by the
  // passes of Eq. 4.2, so overlapping strokes of one layer do not show through each other
  // (flow is the per-splat alpha). 0 hides the stroke.
  std::vector<float> opacity;

  int stroke_count() const { return stroke_start.empty() ? 0 : int(stroke_start.size()) - 1; }
  int point_count() const { return int(position.size()); }
  int points_in(int stroke) const { return stroke_start[stroke + 1] - stroke_start[stroke]; }
  bool jittered(int stroke) const {
    return jitter_rotation[stroke] != 0.0f || jitter_flow[stroke] != 0.0f ||
           jitter_width[stroke] != 0.0f;
  }

  // Appends another set of strokes (a second layer) after these.
  void append(const Strokes& other);
};

// Checks array sizes, offsets and values; throws std::invalid_argument with a message that
// names the first offending stroke and point (non-finite positions, negative radii, a stroke
// without points, a brush index outside [0, brush_count), ...).
void validate_strokes(const Strokes& strokes, int brush_count);

}  // namespace impasto
