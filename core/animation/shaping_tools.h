#pragma once
// The stroke shaping tools of thesis §4.4.2, which make the positions of a position key:
// smudging moves stroke points along the direction of a tool stroke embedded in space,
// expansion along the implicit canvas's normal. Only points within `radius` of the tool
// stroke's path move, by `distance` scaled by the falloff C(r) = 2r³ − 3r² + 1 of r = (distance
// to the path) / radius, which is 1 on the path and falls to 0 with zero slope at the radius.
#include "base/vec.h"

#include <vector>

namespace impasto {

// C(r) = 2r³ − 3r² + 1 for 0 ≤ r < 1, 0 for r ≥ 1 (and 1 for r < 0).
double shaping_falloff(double r);

// A point's relation to a tool path (polyline): its distance to the path and the path's unit
// direction as seen from it.
struct ToolPathPoint {
  double distance = 0.0;
  Vec3 direction{0.0};
};

class ToolPath {
 public:
  // points: the embedded tool stroke, in order (scene units); consecutive duplicates are
  // dropped. Throws std::invalid_argument on no points or a non-finite point.
  explicit ToolPath(const std::vector<Vec3>& points);
  // Whether the path has a direction (two distinct points at least; smudging needs one).
  bool has_direction() const { return points_.size() >= 2; }
  // Distance from p to the path, and the path's direction for p: along each segment the
  // direction blends between the corners' mean directions, so it turns continuously along the
  // path; the segments within `radius` of p then contribute their direction at p's closest point
  // weighted by C(d_s / radius). (Taking only the nearest segment's direction would jump on the
  // inner side of a corner, where two segments are equally near; the weighted sum is continuous
  // in p except where the directions cancel, on a path that doubles back.)
  ToolPathPoint closest(const Vec3& p, double radius) const;
  // Axis-aligned bounds of the path.
  Vec3 lower() const { return lower_; }
  Vec3 upper() const { return upper_; }

 private:
  std::vector<Vec3> points_;
  std::vector<Vec3> corner_direction_;  // mean of the adjacent segments' unit directions
  Vec3 lower_{0.0}, upper_{0.0};
};

// Smudge: p' = p + distance · C(d(p)/radius) · t(p), t = the path's direction at p's closest
// point. points: N stroke points (the layer's positions for the key); radius > 0 and distance
// in scene units. Returns the N new positions. Multithreaded. Throws std::invalid_argument on
// radius ≤ 0, a non-finite distance or point, or a path without direction.
std::vector<Vec3f> smudge_points(const std::vector<Vec3f>& points, const ToolPath& path,
                                 double radius, double distance);

// Expansion: p' = p + distance · C(d(p)/radius) · n(p)/|n(p)|, normals: N canvas normals
// (∇f at each point, any length). Same errors as smudge_points (a one-point path is fine), and
// std::invalid_argument when the normals' count differs or a moved point's normal is zero.
std::vector<Vec3f> expand_points(const std::vector<Vec3f>& points, const std::vector<Vec3f>& normals,
                                 const ToolPath& path, double radius, double distance);

}  // namespace impasto
