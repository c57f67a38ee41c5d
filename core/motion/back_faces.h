#pragma once
// Back faces of a closed surface, which the renderer may skip (not in the thesis). A view ray
// that starts outside a closed, outward-oriented mesh enters it before it leaves it: at every
// instant it meets a front face (outward normal towards the viewer) nearer than each back
// face. A trace fragment on a back face is then hidden at its center time by the fragment of
// the front face that the ray meets at that time, and an effect that reads only visible
// fragments never reads it. The TVEs that face away from a ray for their whole interval need
// not be traced for such effects: about half of a closed mesh's hits.
#include "base/vec.h"
#include "motion/time_aggregate_object.h"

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

// Whether the TVE of `triangle` over sample interval `interval` faces away from rays of
// direction `direction` for the whole interval (for an inside-out mesh, pass -direction):
// with the corners moving linearly, its normal n(s) = e1(s) x e2(s) at s in [0, 1] has
// n(s) . direction > 0 throughout, by a relative margin far above rounding (a TVE seen edge on
// at some instant is not back facing).
bool back_facing_throughout(const TimeAggregateObject& tao, int triangle, int interval,
                            const Vec3& direction);

}  // namespace impasto
