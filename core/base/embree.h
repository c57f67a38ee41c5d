#pragma once
// Embree 3 (Debian 12) or Embree 4 (Debian 13), whichever CMake found (IMPASTO_EMBREE_MAJOR):
// the one place that knows the difference. Of what impasto uses, only ray queries changed.
// Embree 3 passes an RTCIntersectContext to every rtcIntersect call and to the callbacks;
// Embree 4 passes RTCIntersectArguments, which point to an RTCRayQueryContext, and only that
// context reaches the callbacks. Devices, scenes, geometries, intersection filters,
// user-geometry callbacks, point queries and the BVH builder are the same in both.
#if IMPASTO_EMBREE_MAJOR >= 4
#include <embree4/rtcore.h>
#else
#include <embree3/rtcore.h>
#endif

namespace impasto::embree {

// What Embree hands the callbacks of a ray query as args->context. A caller that needs its
// own data there puts a QueryContext first in a struct of its own and casts back.
#if IMPASTO_EMBREE_MAJOR >= 4
using QueryContext = RTCRayQueryContext;
#else
using QueryContext = RTCIntersectContext;
#endif

// rtcIntersect1 and rtcIntersect16 for queries whose callbacks receive `context`, which must
// outlive the query. `coherent`: the rays start close together and point alike (neighbouring
// pixels), which lets Embree traverse them as a packet.
class IntersectQuery {
 public:
  IntersectQuery(QueryContext& context, bool coherent) {
#if IMPASTO_EMBREE_MAJOR >= 4
    rtcInitRayQueryContext(&context);
    rtcInitIntersectArguments(&arguments_);
    arguments_.context = &context;
    arguments_.flags = coherent ? RTC_RAY_QUERY_FLAG_COHERENT : RTC_RAY_QUERY_FLAG_INCOHERENT;
#else
    rtcInitIntersectContext(&context);
    context.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT
                             : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    context_ = &context;
#endif
  }

  void intersect1(RTCScene scene, RTCRayHit& ray) {
#if IMPASTO_EMBREE_MAJOR >= 4
    rtcIntersect1(scene, &ray, &arguments_);
#else
    rtcIntersect1(scene, context_, &ray);
#endif
  }

  // `valid`: -1 for the rays to trace, 0 for the others (see tao_intersector.cpp for how far
  // Embree honours it).
  void intersect16(const int* valid, RTCScene scene, RTCRayHit16& rays) {
#if IMPASTO_EMBREE_MAJOR >= 4
    rtcIntersect16(valid, scene, &rays, &arguments_);
#else
    rtcIntersect16(valid, scene, context_, &rays);
#endif
  }

 private:
#if IMPASTO_EMBREE_MAJOR >= 4
  RTCIntersectArguments arguments_;
#else
  QueryContext* context_;
#endif
};

}  // namespace impasto::embree
