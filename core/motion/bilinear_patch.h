#pragma once
// Ray / bilinear patch intersection (Ramsey, Potter and Hansen 2004), for the swept edges of a
// time aggregate object (thesis Eq. 5.2).
#include "base/vec.h"

namespace impasto {

// P(r, s) = (1-r)(1-s) p00 + (1-r) s p01 + r (1-s) p10 + r s p11, (r, s) in [0, 1]^2. In a TAO
// p00, p01 are an edge's end points at sample i and p10, p11 the same at sample i + 1, so r is
// the fraction of the time step (Eq. 5.3) and s the position along the edge.
struct BilinearPatch {
  Vec3 p00, p01, p10, p11;
  Vec3 at(double r, double s) const {
    return (1 - r) * (1 - s) * p00 + (1 - r) * s * p01 + r * (1 - s) * p10 + r * s * p11;
  }
};

struct PatchHit {
  double distance;  // ray parameter: the point is origin + distance * direction
  double r, s;      // patch parameters in [0, 1]
};

// A ray with the orthonormal frame the patch test projects onto, computed once per ray.
struct PatchRay {
  // `direction` need not have unit length; a zero direction gives a ray that hits nothing.
  PatchRay(const Vec3& origin, const Vec3& direction);
  Vec3 origin, direction;
  double length2;  // |direction|^2
  Vec3 u1, u2;     // unit vectors orthogonal to the direction and to each other
};

// Every intersection of the ray origin + distance * direction, distance in (t_min, t_max),
// with the patch: up to two (the roots of the quadratic in s). Writes them to hits in order of
// distance and returns their count. `direction` need not have unit length. A degenerate patch
// (an edge that does not move, or whose end points coincide) has no area and no hits.
int intersect_bilinear_patch(const BilinearPatch& patch, const Vec3& origin,
                             const Vec3& direction, double t_min, double t_max,
                             PatchHit hits[2]);
int intersect_bilinear_patch(const BilinearPatch& patch, const PatchRay& ray, double t_min,
                             double t_max, PatchHit hits[2]);

// Up to kPatchLanes rays (those of a ray packet) tested against one patch at once, stored lane
// by lane (a structure of arrays) so that the test runs on all of them in SIMD.
constexpr int kPatchLanes = 16;
struct PatchRayLanes {
  alignas(64) double ox[kPatchLanes], oy[kPatchLanes], oz[kPatchLanes];
  alignas(64) double dx[kPatchLanes], dy[kPatchLanes], dz[kPatchLanes];
  alignas(64) double u1x[kPatchLanes], u1y[kPatchLanes], u1z[kPatchLanes];
  alignas(64) double u2x[kPatchLanes], u2y[kPatchLanes], u2z[kPatchLanes];
  alignas(64) double length2[kPatchLanes], t_min[kPatchLanes], t_max[kPatchLanes];
  void set(int lane, const PatchRay& ray, double t_min, double t_max);
};

// The hits of each lane: count[lane] of them (0 to 2), in order of distance.
struct PatchLaneHits {
  alignas(64) double distance[2][kPatchLanes], r[2][kPatchLanes], s[2][kPatchLanes];
  int count[kPatchLanes];
};

// intersect_bilinear_patch for the lanes [first_lane, end_lane) of `rays`
// (0 <= first_lane < end_lane <= kPatchLanes), bit for bit the same hits as one ray at a time.
// The lanes are tested in whole groups of the CPU's SIMD width, so the lanes of those groups
// outside the range must be set too (to any ray). Sets hits.count of the groups' lanes; returns
// whether any is not 0.
bool intersect_bilinear_patch_lanes(const BilinearPatch& patch, const PatchRayLanes& rays,
                                    int first_lane, int end_lane, PatchLaneHits& hits);

}  // namespace impasto
