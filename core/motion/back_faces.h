#pragma once
// Back faces of a closed surface, which the renderer may skip (not in the thesis). A view ray
// that starts outside a closed, outward-oriented mesh enters it before it leaves it: at every
// instant it meets a front face (outward normal towards the viewer) nearer than each back
// face. A trace fragment on a back face is then hidden at its center time by the fragment of
// the front face that the ray meets at that time, and an effect that reads only visible
// fragments never reads it. The TVEs that face away from the camera for their whole interval
// need not be traced for such effects: about half of a closed mesh's hits.
#include "base/vec.h"
#include "motion/time_aggregate_object.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace impasto {

// The orientation of `tao` as a closed surface: every edge is shared by exactly two triangles,
// which run along it in opposite directions, and every connected piece of the mesh (shell)
// has a signed volume of the same sign at every sample: +1 when positive (normals point
// outwards), -1 when negative (the mesh is inside out, as after a mirroring transform or with
// flipped normals: the faces that the ray enters through then face away from it). 0 when the
// mesh is open, non-manifold or inconsistently oriented, or its shells differ in sign. A ray
// from outside a shell meets its entering faces first unless the shell passes through itself
// turned inside out (a region it encloses a negative number of times), which this does not
// detect.
int solid_orientation(const TimeAggregateObject& tao);

// Whether the TVE of `triangle` over sample interval `interval` faces away from every view ray
// of a camera whose centre of projection is `eye` (Camera::center_of_projection: a point, or
// for an orthographic camera a point at infinity) at every instant of the interval, for a mesh
// of solid_orientation `orientation` (+1 or -1; -1 turns every face around).
//
// The rays from a centre E that meet the triangle's plane at an instant all see the same side
// of it: with the corners moving linearly, at s in [0, 1] the normal n(s) = e1(s) x e2(s) is
// quadratic in s and a corner p0(s) linear, and the side is the sign of
// g(s) = n(s) . (w p0(s) - e) for eye = (e, w), a cubic. The TVE faces away when
// orientation * g(s) > 0 throughout, by a relative margin far above rounding (a TVE seen edge
// on at some instant does not face away); the minimum over [0, 1] is found exactly, at the
// ends or where g' vanishes.
bool faces_away_throughout(const TimeAggregateObject& tao, int triangle, int interval,
                           const Vec4& eye, int orientation);

// faces_away_throughout of every TVE of the sample intervals [first_interval, last_interval],
// computed once per frame (in parallel): one byte per TVE.
class BackFacingTves {
 public:
  BackFacingTves(const TimeAggregateObject& tao, const Vec4& eye, int orientation,
                 int first_interval, int last_interval);
  // False for an interval outside [first_interval, last_interval].
  bool faces_away(int triangle, int interval) const {
    if (interval < first_interval_ || interval > last_interval_) return false;
    return away_[size_t(interval - first_interval_) * size_t(triangle_count_) + size_t(triangle)] != 0;
  }

 private:
  int triangle_count_, first_interval_, last_interval_;
  std::vector<uint8_t> away_;
};

}  // namespace impasto
