#pragma once
// Every intersection of a ray with a time aggregate object (thesis §5.3.2): Embree scenes
// holding the N_t sampled meshes (one triangle geometry per sample, sharing the TAO's index
// buffer) and user geometries of the (N_t - 1) * N_E bilinear patches (Eq. 5.2), a scene of
// triangles and one of patches per run of a few consecutive samples so that a query for some
// sample intervals only traverses the scenes of those intervals. Traversal
// never stops at a hit: the triangle filter and the patch callback record the hit in double
// precision and reject it, so Embree visits every primitive along the ray. Where Embree's float
// test and double precision disagree, near edges and vertices, a triangle hit goes to the
// triangle that holds the point in double precision, and a patch hit within a hair of a sample
// time has the edge's triangles at that sample tested too, so that no TVE misses an end.
#include "base/vec.h"
#include "motion/back_faces.h"
#include "motion/time_aggregate_object.h"

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace impasto {

// One ray / TAO intersection. A triangle hit lies on triangle `primitive` of sample `step`
// at time t_step; a patch hit on the patch of edge `primitive` between samples `step` and
// step + 1, at time t = t_i + r (t_{i+1} - t_i) (Eq. 5.3).
struct TaoHit {
  double distance;  // ray parameter (the view depth for the renderer's camera rays)
  double time;      // animation time at which the surface was at this point
  int step;         // sample index (triangle) or interval index (patch)
  int primitive;    // triangle index (triangle) or edge index (patch)
  bool on_patch;
  // For a ray that skips back faces (TaoRay::back_faces): bit 0 set when the hit's first TVE
  // faces away from the ray for its whole interval (BackFacingTves::faces_away), bit 1 the
  // same for its second. A triangle hit's TVEs are those of intervals step - 1 and step, a
  // patch hit's those of its edge's two triangles (edge_triangles order) over interval step.
  // A TVE outside the ray's intervals counts as facing away. 0 for other rays.
  uint8_t back_facing = 0;
  double a, b;      // triangle: barycentric (u, v) of corners 1, 2; patch: (r, s) of Eq. 5.2
  // The same hit: a primitive that Embree visits twice reports it twice. Both roots of a patch
  // can lie at the same distance (a planar patch folded over itself, seen face on) at two times:
  // those are two hits.
  bool operator==(const TaoHit& o) const {
    return on_patch == o.on_patch && step == o.step && primitive == o.primitive &&
           distance == o.distance && time == o.time;
  }
};

// The order intersect_all sorts a ray's hits in: by distance, ties (one point on several
// primitives) by kind, sample, primitive and time.
inline bool ray_order(const TaoHit& x, const TaoHit& y) {
  if (x.distance != y.distance) return x.distance < y.distance;
  if (x.on_patch != y.on_patch) return x.on_patch < y.on_patch;
  if (x.step != y.step) return x.step < y.step;
  if (x.primitive != y.primitive) return x.primitive < y.primitive;
  return x.time < y.time;
}

// A ray of intersect_packet: origin + distance * direction for distance in (t_min, t_max),
// reporting the primitives of the sample intervals [first_interval, last_interval]. With
// back_faces (the TAO's TVEs that face away from the camera of a ray that starts outside the
// TAO), a hit whose TVEs all face away (TaoHit::back_facing) is not reported: the trace
// fragments of those TVEs are hidden (motion/back_faces.h), and build_trace_segments leaves
// them out. Null: every hit is reported.
struct TaoRay {
  Vec3 origin, direction;
  double t_min, t_max;
  int first_interval = 0, last_interval = 1 << 30;
  const BackFacingTves* back_faces = nullptr;
};

class TaoIntersector {
 public:
  static constexpr int kPacketRays = 16;  // rays of one Embree packet (rtcIntersect16)

  // Builds the Embree scene for `tao`, which must outlive the intersector. Throws
  // std::runtime_error when Embree fails.
  explicit TaoIntersector(const TimeAggregateObject& tao);
  ~TaoIntersector();
  TaoIntersector(const TaoIntersector&) = delete;
  TaoIntersector& operator=(const TaoIntersector&) = delete;

  // Appends to `hits` every intersection of origin + distance * direction with the TAO for
  // distance in (t_min, t_max), sorted by distance, each primitive's hit once (Embree may
  // visit a primitive more than once). Thread-safe.
  // Only the primitives of the sample intervals [first_interval, last_interval] (triangles of
  // samples first_interval ... last_interval + 1, patches of those intervals) are reported
  // when a range is given: enough for every TVE of those intervals.
  void intersect_all(const Vec3& origin, const Vec3& direction, double t_min, double t_max,
                     std::vector<TaoHit>& hits, int first_interval = 0,
                     int last_interval = 1 << 30) const;

  // intersect_all for `count` rays at once (1 to kPacketRays), appending the hits of rays[i]
  // to *hits[i]: the same hits, in the same order. The rays go through Embree as one packet,
  // so the rays of neighbouring pixels share the traversal of the BVHs. With sorted = false
  // the hits come in the order Embree finds them, and a primitive Embree visits twice is
  // reported twice (for a caller that groups the hits anyway: build_trace_segments). Throws
  // std::invalid_argument for another count.
  void intersect_packet(const TaoRay* rays, int count, std::vector<TaoHit>* const* hits,
                        bool sorted = true) const;

  const TimeAggregateObject& tao() const { return tao_; }
  // Bytes Embree allocated for this scene (BVH, its own copies), as counted by the device's
  // memory monitor, plus the float vertex buffer shared with Embree.
  size_t embree_bytes() const;

  struct Impl;

 private:
  const TimeAggregateObject& tao_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace impasto
