#include "animation/shaping_tools.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace impasto {

double shaping_falloff(double r) {
  if (r >= 1.0) return 0.0;
  if (r <= 0.0) return 1.0;
  return (2.0 * r - 3.0) * r * r + 1.0;
}

namespace {

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

Vec3 normalized_or_zero(const Vec3& v) {
  const double length = glm::length(v);
  return length > 0.0 ? v / length : Vec3(0.0);
}

void check_tool(const std::vector<Vec3f>& points, double radius, double distance) {
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("shaping tool: radius must be finite and > 0");
  if (!std::isfinite(distance)) throw std::invalid_argument("shaping tool: distance is not finite");
  for (size_t k = 0; k < points.size(); ++k)
    if (!finite(Vec3(points[k])))
      throw std::invalid_argument("shaping tool: point " + std::to_string(k) + " is not finite");
}

// Moves every point within radius of the path by distance · C · direction_of(k, closest).
template <typename Direction>
std::vector<Vec3f> displace(const std::vector<Vec3f>& points, const ToolPath& path, double radius,
                            double distance, Direction&& direction_of) {
  std::vector<Vec3f> out(points);
  const Vec3 lower = path.lower() - Vec3(radius), upper = path.upper() + Vec3(radius);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k != r.end(); ++k) {
      const Vec3 p(points[k]);
      if (glm::any(glm::lessThan(p, lower)) || glm::any(glm::greaterThan(p, upper))) continue;
      const ToolPathPoint c = path.closest(p, radius);
      const double falloff = shaping_falloff(c.distance / radius);
      if (falloff == 0.0) continue;
      out[k] = Vec3f(p + distance * falloff * direction_of(k, c));
    }
  });
  return out;
}

}  // namespace

ToolPath::ToolPath(const std::vector<Vec3>& points) {
  if (points.empty()) throw std::invalid_argument("shaping tool: the tool path has no points");
  for (size_t k = 0; k < points.size(); ++k) {
    if (!finite(points[k]))
      throw std::invalid_argument("shaping tool: tool path point " + std::to_string(k) + " is not finite");
    if (points_.empty() || points[k] != points_.back()) points_.push_back(points[k]);
  }
  lower_ = upper_ = points_[0];
  for (const Vec3& p : points_) lower_ = glm::min(lower_, p), upper_ = glm::max(upper_, p);
  corner_direction_.assign(points_.size(), Vec3(0.0));
  for (size_t s = 0; s + 1 < points_.size(); ++s) {
    const Vec3 d = glm::normalize(points_[s + 1] - points_[s]);
    corner_direction_[s] += d;
    corner_direction_[s + 1] += d;
  }
  for (Vec3& d : corner_direction_) d = normalized_or_zero(d);
}

ToolPathPoint ToolPath::closest(const Vec3& p, double radius) const {
  ToolPathPoint out;
  if (points_.size() == 1) {
    out.distance = glm::length(p - points_[0]);
    return out;
  }
  double best_distance = std::numeric_limits<double>::infinity();
  Vec3 nearest_direction(0.0), weighted(0.0);
  for (size_t s = 0; s + 1 < points_.size(); ++s) {
    const Vec3 d = points_[s + 1] - points_[s];
    const double u = std::clamp(glm::dot(p - points_[s], d) / glm::dot(d, d), 0.0, 1.0);
    const double distance = glm::length(p - (points_[s] + u * d));
    Vec3 direction = (1.0 - u) * corner_direction_[s] + u * corner_direction_[s + 1];
    direction = glm::length(direction) < 1e-9 ? glm::normalize(d) : glm::normalize(direction);
    weighted += shaping_falloff(distance / radius) * direction;
    if (distance < best_distance) best_distance = distance, nearest_direction = direction;
  }
  out.distance = best_distance;
  out.direction = glm::length(weighted) > 1e-9 ? glm::normalize(weighted) : nearest_direction;
  return out;
}

std::vector<Vec3f> smudge_points(const std::vector<Vec3f>& points, const ToolPath& path,
                                 double radius, double distance) {
  check_tool(points, radius, distance);
  if (!path.has_direction())
    throw std::invalid_argument("smudge: the tool path needs two distinct points for a direction");
  return displace(points, path, radius, distance,
                  [](size_t, const ToolPathPoint& c) { return c.direction; });
}

std::vector<Vec3f> expand_points(const std::vector<Vec3f>& points, const std::vector<Vec3f>& normals,
                                 const ToolPath& path, double radius, double distance) {
  check_tool(points, radius, distance);
  if (normals.size() != points.size())
    throw std::invalid_argument("expand: " + std::to_string(normals.size()) + " normals for " +
                                std::to_string(points.size()) + " points");
  std::vector<char> zero_normal(points.size(), 0);
  std::vector<Vec3f> out = displace(points, path, radius, distance, [&](size_t k, const ToolPathPoint&) {
    const Vec3 n(normals[k]);
    const double length = glm::length(n);
    if (!(length > 0.0) || !std::isfinite(length)) {
      zero_normal[k] = 1;
      return Vec3(0.0);
    }
    return n / length;
  });
  for (size_t k = 0; k < zero_normal.size(); ++k)
    if (zero_normal[k])
      throw std::invalid_argument("expand: point " + std::to_string(k) + " has a zero or non-finite normal");
  return out;
}

}  // namespace impasto
