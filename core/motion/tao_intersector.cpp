#include "motion/tao_intersector.h"

#include "motion/bilinear_patch.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace impasto {

// The TAO is cut along time into chunks of kChunkSamples samples, two Embree scenes each:
// chunk c holds the triangles of samples [first_sample, first_sample + kChunkSamples) and the
// patches of the intervals that start there. A query restricted to some intervals (an instant
// render, a blur's shutter) then traverses only the chunks it needs, not the whole motion.
constexpr int kChunkSamples = 8;

struct PatchChunk {
  const TimeAggregateObject* tao;
  int first_interval;
};

struct TaoIntersector::Impl {
  RTCDevice device = nullptr;
  // Chunk c starts at sample c * kChunkSamples: its sampled triangles, and its patches.
  std::vector<RTCScene> triangle_chunks, patch_chunk_scenes;
  std::vector<PatchChunk> patch_chunks;  // the patch geometries' user data, one per chunk
  std::vector<float> vertices;  // N_t * N_V float3, plus padding Embree may read past the end
  std::atomic<long long> embree_bytes{0};
};

namespace {

// The context of one intersect_all call: Embree's context first, so the callbacks can cast.
struct CollectContext {
  RTCIntersectContext context;
  const TimeAggregateObject* tao;
  Vec3 origin, direction;
  PatchRay patch_ray;
  double t_min, t_max;
  int first_interval, last_interval;
  int chunk_first_sample;  // sample of the chunk scene being traversed (its geometry ID 0)
  std::vector<TaoHit>* hits;
};

bool count_embree_bytes(void* user, ssize_t bytes, bool /*post*/) {
  static_cast<std::atomic<long long>*>(user)->fetch_add(bytes, std::memory_order_relaxed);
  return true;
}

// Triangle hits reported by Embree (its float test is watertight) are recomputed in double
// against the same triangle, recorded, and rejected so that traversal goes on.
void triangle_filter(const RTCFilterFunctionNArguments* args) {
  if (args->valid[0] == 0) return;
  args->valid[0] = 0;  // never accept: every primitive along the ray must be visited
  const auto* c = reinterpret_cast<const CollectContext*>(args->context);
  const TimeAggregateObject& tao = *c->tao;
  const int sample = c->chunk_first_sample + int(RTCHitN_geomID(args->hit, args->N, 0));
  if (sample < c->first_interval || sample > c->last_interval + 1) return;
  const int triangle = int(RTCHitN_primID(args->hit, args->N, 0));
  const auto& t = tao.triangles()[size_t(triangle)];
  const Vec3& p0 = tao.position(sample, t[0]);
  const Vec3 e1 = tao.position(sample, t[1]) - p0, e2 = tao.position(sample, t[2]) - p0;
  // Möller–Trumbore in double precision.
  const Vec3 pv = glm::cross(c->direction, e2);
  const double det = glm::dot(e1, pv);
  double u = RTCHitN_u(args->hit, args->N, 0), v = RTCHitN_v(args->hit, args->N, 0);
  double distance = RTCRayN_tfar(args->ray, args->N, 0);
  if (det != 0.0) {
    const Vec3 tv = c->origin - p0;
    const Vec3 qv = glm::cross(tv, e1);
    u = glm::dot(tv, pv) / det;
    v = glm::dot(c->direction, qv) / det;
    distance = glm::dot(e2, qv) / det;
    // Embree decided that the ray hits; near an edge, double precision may land a hair
    // outside. Keep the point on the triangle.
    u = std::clamp(u, 0.0, 1.0);
    v = std::clamp(v, 0.0, 1.0);
    if (u + v > 1.0) {
      const double excess = 0.5 * (u + v - 1.0);
      u -= excess;
      v -= excess;
    }
  }
  if (!(distance > c->t_min && distance < c->t_max)) return;
  c->hits->push_back({distance, tao.times()[size_t(sample)], sample, triangle, false, u, v});
}

BilinearPatch edge_patch(const TimeAggregateObject& tao, int interval, int edge) {
  const auto& e = tao.edges()[size_t(edge)];
  return {tao.position(interval, e[0]), tao.position(interval, e[1]),
          tao.position(interval + 1, e[0]), tao.position(interval + 1, e[1])};
}

void patch_bounds(const RTCBoundsFunctionArguments* args) {
  const auto& chunk = *static_cast<const PatchChunk*>(args->geometryUserPtr);
  const TimeAggregateObject& tao = *chunk.tao;
  const int edges = tao.edge_count();
  const BilinearPatch p = edge_patch(tao, chunk.first_interval + int(args->primID) / edges,
                                     int(args->primID) % edges);
  Vec3 lo = glm::min(glm::min(p.p00, p.p01), glm::min(p.p10, p.p11));
  Vec3 hi = glm::max(glm::max(p.p00, p.p01), glm::max(p.p10, p.p11));
  // The patch is tested in double precision; pad the float box so that it stays conservative.
  const Vec3 pad = 1e-6 * (Vec3(1.0) + glm::max(glm::abs(lo), glm::abs(hi)));
  lo -= pad;
  hi += pad;
  *args->bounds_o = {float(lo.x), float(lo.y), float(lo.z), 0.0f,
                     float(hi.x), float(hi.y), float(hi.z), 0.0f};
}

// Both roots of the ray / patch equation are recorded; the ray itself is left untouched so
// that traversal goes on.
void patch_intersect(const RTCIntersectFunctionNArguments* args) {
  if (args->valid[0] == 0) return;
  const auto* c = reinterpret_cast<const CollectContext*>(args->context);
  const TimeAggregateObject& tao = *c->tao;
  const int edges = tao.edge_count();
  // Primitive ID = (interval - the chunk's first interval) * N_E + edge.
  const int local_interval = int(args->primID) / edges;
  const int edge = int(args->primID) - local_interval * edges;
  const int interval =
      static_cast<const PatchChunk*>(args->geometryUserPtr)->first_interval + local_interval;
  if (interval < c->first_interval || interval > c->last_interval) return;
  PatchHit found[2];
  const int n = intersect_bilinear_patch(edge_patch(tao, interval, edge), c->patch_ray,
                                         c->t_min, c->t_max, found);
  const double t0 = tao.times()[size_t(interval)], t1 = tao.times()[size_t(interval) + 1];
  for (int k = 0; k < n; ++k)
    c->hits->push_back({found[k].distance, t0 + found[k].r * (t1 - t0),  // Eq. 5.3
                        interval, edge, true, found[k].r, found[k].s});
}

void patch_occluded(const RTCOccludedFunctionNArguments*) {}

}  // namespace

TaoIntersector::TaoIntersector(const TimeAggregateObject& tao)
    : tao_(tao), impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.device = rtcNewDevice(nullptr);
  if (!m.device) throw std::runtime_error("Embree device creation failed");
  rtcSetDeviceMemoryMonitorFunction(m.device, count_embree_bytes, &m.embree_bytes);
  const size_t n_v = size_t(tao.vertex_count());
  m.vertices.resize(size_t(tao.sample_count()) * n_v * 3 + 4);
  for (int i = 0; i < tao.sample_count(); ++i)
    for (size_t j = 0; j < n_v; ++j) {
      const Vec3& p = tao.position(i, int(j));
      float* out = &m.vertices[(size_t(i) * n_v + j) * 3];
      out[0] = float(p.x), out[1] = float(p.y), out[2] = float(p.z);
    }
  const int chunk_count = (tao.sample_count() + kChunkSamples - 1) / kChunkSamples;
  m.patch_chunks.reserve(size_t(chunk_count));  // stable addresses: Embree keeps pointers
  for (int chunk = 0; chunk < chunk_count; ++chunk) {
    const int first = chunk * kChunkSamples;
    const int end = std::min(first + kChunkSamples, tao.sample_count());
    // Triangles and patches in separate scenes, so that each gets its own build quality:
    // Embree's SAH build (medium quality) gives the triangles a BVH in less memory than the
    // Morton build (low), with the same hits, but the patches (user geometry) one half again
    // as large.
    RTCScene scene = rtcNewScene(m.device);
    m.triangle_chunks.push_back(scene);
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_COMPACT | RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
    RTCScene patch_scene = rtcNewScene(m.device);
    m.patch_chunk_scenes.push_back(patch_scene);
    rtcSetSceneFlags(patch_scene, RTC_SCENE_FLAG_COMPACT | RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(patch_scene, RTC_BUILD_QUALITY_LOW);
    // One triangle geometry per sample: geometry ID = sample - first.
    for (int i = first; i < end; ++i) {
      RTCGeometry g = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
      rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                 m.vertices.data(), size_t(i) * n_v * 3 * sizeof(float),
                                 3 * sizeof(float), n_v);
      rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                 tao.triangles().data(), 0, 3 * sizeof(int),
                                 size_t(tao.triangle_count()));
      rtcSetGeometryIntersectFilterFunction(g, triangle_filter);
      rtcCommitGeometry(g);
      const unsigned id = rtcAttachGeometry(scene, g);
      rtcReleaseGeometry(g);
      if (id != unsigned(i - first))
        throw std::runtime_error("Embree geometry IDs are not sequential");
    }
    // The swept edges of the intervals starting in this chunk: primitive ID =
    // (interval - first) * N_E + edge.
    const int intervals = std::min(end, tao.sample_count() - 1) - first;
    rtcCommitScene(scene);
    if (intervals <= 0) {
      rtcCommitScene(patch_scene);
      continue;
    }
    m.patch_chunks.push_back({&tao, first});
    PatchChunk* user = &m.patch_chunks.back();
    RTCGeometry patches = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(patches, unsigned(intervals) * unsigned(tao.edge_count()));
    rtcSetGeometryUserData(patches, user);
    rtcSetGeometryBoundsFunction(patches, patch_bounds, user);
    rtcSetGeometryIntersectFunction(patches, patch_intersect);
    rtcSetGeometryOccludedFunction(patches, patch_occluded);
    rtcCommitGeometry(patches);
    rtcAttachGeometry(patch_scene, patches);
    rtcReleaseGeometry(patches);
    rtcCommitScene(patch_scene);
  }
  const RTCError error = rtcGetDeviceError(m.device);
  if (error != RTC_ERROR_NONE)
    throw std::runtime_error("Embree failed to build the TAO scene (error " +
                             std::to_string(int(error)) + ")");
}

TaoIntersector::~TaoIntersector() {
  for (RTCScene scene : impl_->triangle_chunks) rtcReleaseScene(scene);
  for (RTCScene scene : impl_->patch_chunk_scenes) rtcReleaseScene(scene);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

size_t TaoIntersector::embree_bytes() const {
  return size_t(std::max<long long>(0, impl_->embree_bytes.load())) +
         impl_->vertices.capacity() * sizeof(float);
}

void TaoIntersector::intersect_all(const Vec3& origin, const Vec3& direction, double t_min,
                                   double t_max, std::vector<TaoHit>& hits, int first_interval,
                                   int last_interval) const {
  const size_t first = hits.size();
  CollectContext c{{}, &tao_, origin, direction, PatchRay(origin, direction), t_min, t_max,
                   first_interval, last_interval, 0, &hits};
  rtcInitIntersectContext(&c.context);
  RTCRayHit rayhit;
  rayhit.ray.org_x = float(origin.x), rayhit.ray.org_y = float(origin.y),
  rayhit.ray.org_z = float(origin.z);
  rayhit.ray.dir_x = float(direction.x), rayhit.ray.dir_y = float(direction.y),
  rayhit.ray.dir_z = float(direction.z);
  // Float rounding of the ray: widen Embree's interval; the double tests apply the exact one.
  rayhit.ray.tnear = float(std::max(0.0, t_min * (1.0 - 1e-5)));
  rayhit.ray.tfar = t_max < 1e30 ? float(t_max * (1.0 + 1e-5)) : std::numeric_limits<float>::infinity();
  rayhit.ray.time = 0.0f;
  rayhit.ray.mask = 0xffffffffu;
  rayhit.ray.id = 0;
  rayhit.ray.flags = 0;
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  // Intervals [first, last] need the triangles of samples first ... last + 1.
  first_interval = std::max(first_interval, 0);
  last_interval = std::min(last_interval, tao_.sample_count() - 2);
  const int first_chunk = first_interval / kChunkSamples;
  const int last_chunk = first_interval <= last_interval ? (last_interval + 1) / kChunkSamples : -1;
  for (int chunk = first_chunk; chunk <= last_chunk; ++chunk) {
    c.chunk_first_sample = chunk * kChunkSamples;
    rtcIntersect1(impl_->triangle_chunks[size_t(chunk)], &c.context, &rayhit);
    rtcIntersect1(impl_->patch_chunk_scenes[size_t(chunk)], &c.context, &rayhit);
  }

  // A primitive referenced from several BVH leaves reports the same hit more than once, with
  // the same distance (the same double computation): adjacent after sorting.
  std::sort(hits.begin() + long(first), hits.end(), [](const TaoHit& x, const TaoHit& y) {
    if (x.distance != y.distance) return x.distance < y.distance;
    if (x.on_patch != y.on_patch) return x.on_patch < y.on_patch;
    if (x.step != y.step) return x.step < y.step;
    if (x.primitive != y.primitive) return x.primitive < y.primitive;
    return x.time < y.time;
  });
  hits.erase(std::unique(hits.begin() + long(first), hits.end()), hits.end());
}

}  // namespace impasto
