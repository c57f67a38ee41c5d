#include "motion/tao_intersector.h"

#include "base/embree.h"
#include "motion/bilinear_patch.h"
#include "motion/ray_triangle.h"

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

// One ray of a packet as the callbacks see it.
struct RayLane {
  const TaoRay* ray = nullptr;
  std::vector<TaoHit>* hits = nullptr;
  // A sample's triangles are reported when it lies in [first_sample, last_sample], an
  // interval's patches when it lies in [first_sample, last_sample - 1].
  int first_sample = 0, last_sample = -1;
};

// The context of one intersect_packet call: Embree's context first, so the callbacks can cast.
struct CollectContext {
  embree::QueryContext context;
  const TimeAggregateObject* tao;
  int chunk_first_sample;  // sample of the chunk scene being traversed (its geometry ID 0)
  RayLane lanes[TaoIntersector::kPacketRays];
  // The union of the lanes' [first_sample, last_sample]: a patch of an interval outside
  // [first_sample, last_sample - 1] is tested for no lane.
  int first_sample, last_sample;
  PatchRayLanes patch_rays;  // the same rays, lane by lane, for the patch test
  // The lanes' TaoRay::back_faces when they all have the same, else null.
  const BackFacingTves* back_faces;
};
static_assert(TaoIntersector::kPacketRays == kPatchLanes);

bool count_embree_bytes(void* user, ssize_t bytes, bool /*post*/) {
  static_cast<std::atomic<long long>*>(user)->fetch_add(bytes, std::memory_order_relaxed);
  return true;
}

// The ray's hit with triangle f of `sample` (ray_triangle_hit).
bool double_precision_hit(const TimeAggregateObject& tao, int sample, int f, const Vec3& origin,
                          const Vec3& direction, double& u, double& v, double& distance) {
  const auto& t = tao.triangles()[size_t(f)];
  return ray_triangle_hit(origin, direction, tao.position(sample, t[0]), tao.position(sample, t[1]),
                          tao.position(sample, t[2]), u, v, distance);
}

// From the hit (u, v, distance) of the ray with `triangle` of `sample` (double_precision_hit),
// steps across the edge beyond which the point lies furthest (the corner weight most negative)
// to the triangle on the other side, until one holds the point; then updates the arguments to
// that triangle and its hit. Gives up, leaving them, after a few steps or at an open edge.
void walk_to_triangle_holding_hit(const TimeAggregateObject& tao, int sample, const Vec3& origin,
                                  const Vec3& direction, int& triangle, double& u, double& v,
                                  double& distance) {
  constexpr int kMaxSteps = 8;
  int at = triangle, previous = -1;
  double at_u = u, at_v = v, at_distance = distance;
  for (int step = 0; step < kMaxSteps; ++step) {
    const double weights[3] = {1.0 - at_u - at_v, at_u, at_v};
    // The edges of triangle_edges (v0 v1, v1 v2, v2 v0) opposite corners 2, 0 and 1.
    constexpr int kOppositeEdge[3] = {1, 2, 0};
    int corner = -1;
    for (int c = 0; c < 3; ++c)
      if (weights[c] < 0.0 && (corner < 0 || weights[c] < weights[corner])) corner = c;
    if (corner < 0) {  // inside
      triangle = at, u = at_u, v = at_v, distance = at_distance;
      return;
    }
    const int edge = tao.triangle_edges(at)[size_t(kOppositeEdge[corner])];
    const int first = tao.edge_triangle_start()[size_t(edge)];
    if (tao.edge_triangle_start()[size_t(edge) + 1] - first != 2) return;
    const int* pair = tao.edge_triangles().data() + first;
    const int across = pair[0] == at ? pair[1] : pair[0];
    if (across == previous) return;  // back and forth: the point lies on no triangle here
    previous = at;
    at = across;
    if (!double_precision_hit(tao, sample, at, origin, direction, at_u, at_v, at_distance)) return;
  }
}

// Whether the hit (u, v) lies on the triangle within kOnBoundary in its corner weights.
constexpr double kOnBoundary = 1e-9;
// Patch hits this close to a sample time (in r) have the edge's triangles at that sample tested
// for hits too (patch_intersect).
constexpr double kNearSample = 1e-5;
bool holds(double u, double v) {
  return u >= -kOnBoundary && v >= -kOnBoundary && u + v <= 1.0 + kOnBoundary;
}

// Records the hit (u, v, distance) of lane l's ray with `triangle` of `sample` (u, v clamped onto
// the triangle) unless it lies outside the ray's range or both its TVEs face away from the ray.
void record_triangle_hit(const TimeAggregateObject& tao, const RayLane& l, int sample,
                         int triangle, double u, double v, double distance) {
  u = std::clamp(u, 0.0, 1.0);
  v = std::clamp(v, 0.0, 1.0);
  if (u + v > 1.0) {
    const double excess = 0.5 * (u + v - 1.0);
    u -= excess;
    v -= excess;
  }
  if (!(distance > l.ray->t_min && distance < l.ray->t_max)) return;
  uint8_t back_facing = 0;
  if (const BackFacingTves* away = l.ray->back_faces) {  // TVEs of sample - 1 and sample
    const bool first_away = sample - 1 < l.first_sample || away->faces_away(triangle, sample - 1);
    const bool second_away = sample >= l.last_sample || away->faces_away(triangle, sample);
    if (first_away && second_away) return;
    back_facing = uint8_t(first_away | second_away << 1);
  }
  l.hits->push_back(
      {distance, tao.times()[size_t(sample)], sample, triangle, false, back_facing, u, v});
}

// The packet ray (its index in intersect_packet's packet, which it stores as the ray's id) of
// a callback's lane: Embree calls back with the packet it was given only where the CPU runs
// packets of that size natively (16: AVX-512); elsewhere it splits and regroups the rays.
unsigned packet_ray(const RTCRayN* rays, unsigned lanes, unsigned lane) {
  return RTCRayN_id(const_cast<RTCRayN*>(rays), lanes, lane);
}

// Triangle hits reported by Embree (its float test is watertight) are recomputed in double
// precision, recorded, and rejected so that traversal goes on.
void triangle_filter(const RTCFilterFunctionNArguments* args) {
  const auto* c = reinterpret_cast<const CollectContext*>(args->context);
  const TimeAggregateObject& tao = *c->tao;
  for (unsigned lane = 0; lane < args->N; ++lane) {
    if (args->valid[lane] == 0) continue;
    args->valid[lane] = 0;  // never accept: every primitive along the ray must be visited
    const RayLane& l = c->lanes[packet_ray(args->ray, args->N, lane)];
    const int sample = c->chunk_first_sample + int(RTCHitN_geomID(args->hit, args->N, lane));
    if (sample < l.first_sample || sample > l.last_sample) continue;
    int triangle = int(RTCHitN_primID(args->hit, args->N, lane));
    const Vec3& origin = l.ray->origin;
    const Vec3& direction = l.ray->direction;
    double u = RTCHitN_u(args->hit, args->N, lane), v = RTCHitN_v(args->hit, args->N, lane);
    double distance = RTCRayN_tfar(args->ray, args->N, lane);
    // Seen edge on (no double precision hit), Embree's hit is kept. Else, near an edge or a
    // vertex, Embree's float test may give the hit to a triangle that double precision places
    // the point a hair outside of: it goes to the triangle that holds the point, found by
    // walking across the edges the point lies beyond. (Else the TVEs of that triangle would
    // miss their ends at this sample: a hole in the trace.)
    if (double_precision_hit(tao, sample, triangle, origin, direction, u, v, distance))
      walk_to_triangle_holding_hit(tao, sample, origin, direction, triangle, u, v, distance);
    record_triangle_hit(tao, l, sample, triangle, u, v, distance);
  }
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

// Both roots of the ray / patch equation are recorded for every ray of the packet that
// reached the patch; the rays themselves are left untouched so that traversal goes on.
void patch_intersect(const RTCIntersectFunctionNArguments* args) {
  const auto* c = reinterpret_cast<const CollectContext*>(args->context);
  const TimeAggregateObject& tao = *c->tao;
  const int edges = tao.edge_count();
  // Primitive ID = (interval - the chunk's first interval) * N_E + edge.
  const int local_interval = int(args->primID) / edges;
  const int edge = int(args->primID) - local_interval * edges;
  const int interval =
      static_cast<const PatchChunk*>(args->geometryUserPtr)->first_interval + local_interval;
  if (interval < c->first_sample || interval >= c->last_sample) return;
  const int first_triangle = tao.edge_triangle_start()[size_t(edge)];
  const int* const edge_triangles = tao.edge_triangles().data() + first_triangle;
  const int triangle_count = tao.edge_triangle_start()[size_t(edge) + 1] - first_triangle;
  const bool two_triangles = triangle_count == 2;
  // No lane would keep a hit: about half the patches of a closed mesh. (The edge's triangles at
  // the samples next to a crossing are then left to Embree's test alone: there, the TVEs of
  // the neighbouring interval still face away.)
  if (c->back_faces && two_triangles && c->back_faces->faces_away(edge_triangles[0], interval) &&
      c->back_faces->faces_away(edge_triangles[1], interval))
    return;
  // The patch test for the packet rays this callback carries: where Embree splits the packet
  // (see packet_ray), a callback's rays are a run of the packet, not all of it.
  const RTCRayN* const rays = RTCRayHitN_RayN(args->rayhit, args->N);
  int first_ray = TaoIntersector::kPacketRays, end_ray = 0;
  for (unsigned lane = 0; lane < args->N; ++lane) {
    if (args->valid[lane] == 0) continue;
    const int ray = int(packet_ray(rays, args->N, lane));
    first_ray = std::min(first_ray, ray);
    end_ray = std::max(end_ray, ray + 1);
  }
  if (first_ray >= end_ray) return;
  const BilinearPatch patch = edge_patch(tao, interval, edge);
  PatchLaneHits found;
  if (!intersect_bilinear_patch_lanes(patch, c->patch_rays, first_ray, end_ray, found)) return;
  const double t0 = tao.times()[size_t(interval)], t1 = tao.times()[size_t(interval) + 1];
  for (unsigned lane = 0; lane < args->N; ++lane) {
    if (args->valid[lane] == 0) continue;
    const unsigned ray = packet_ray(rays, args->N, lane);
    const RayLane& l = c->lanes[ray];
    if (interval < l.first_sample || interval >= l.last_sample) continue;
    if (found.count[ray] == 0) continue;
    // A crossing of the swept edge within a hair of a sample time lies next to the edge's
    // triangles at that sample, which Embree's float test may miss where double precision has
    // the ray meet them (at a silhouette, it misses both): they are tested here too.
    for (int k = 0; k < found.count[ray]; ++k) {
      const double r = found.r[k][ray];
      if (r > kNearSample && r < 1.0 - kNearSample) continue;
      const int sample = r < 0.5 ? interval : interval + 1;
      if (sample < l.first_sample || sample > l.last_sample) continue;
      for (int j = 0; j < triangle_count; ++j) {
        double u, v, distance;
        if (double_precision_hit(tao, sample, edge_triangles[j], l.ray->origin, l.ray->direction,
                                 u, v, distance) &&
            holds(u, v))
          record_triangle_hit(tao, l, sample, edge_triangles[j], u, v, distance);
      }
    }
    uint8_t back_facing = 0;
    if (const BackFacingTves* away = l.ray->back_faces; away && two_triangles) {
      const bool first_away = away->faces_away(edge_triangles[0], interval);
      const bool second_away = away->faces_away(edge_triangles[1], interval);
      if (first_away && second_away) continue;
      back_facing = uint8_t(first_away | second_away << 1);
    }
    for (int k = 0; k < found.count[ray]; ++k)
      l.hits->push_back({found.distance[k][ray], t0 + found.r[k][ray] * (t1 - t0),  // Eq. 5.3
                         interval, edge, true, back_facing, found.r[k][ray], found.s[k][ray]});
  }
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

namespace {

// Embree's float interval of a ray: widened by the float rounding of the ray; the double
// tests apply the exact one.
float embree_tnear(const TaoRay& ray) { return float(std::max(0.0, ray.t_min * (1.0 - 1e-5))); }
float embree_tfar(const TaoRay& ray) {
  return ray.t_max < 1e30 ? float(ray.t_max * (1.0 + 1e-5)) : std::numeric_limits<float>::infinity();
}

// A primitive referenced from several BVH leaves reports the same hit more than once, with
// the same distance (the same double computation): adjacent after sorting.
void sort_and_deduplicate(std::vector<TaoHit>& hits, size_t first) {
  std::sort(hits.begin() + long(first), hits.end(), ray_order);
  hits.erase(std::unique(hits.begin() + long(first), hits.end()), hits.end());
}

}  // namespace

void TaoIntersector::intersect_all(const Vec3& origin, const Vec3& direction, double t_min,
                                   double t_max, std::vector<TaoHit>& hits, int first_interval,
                                   int last_interval) const {
  const TaoRay ray{origin, direction, t_min, t_max, first_interval, last_interval};
  std::vector<TaoHit>* const out = &hits;
  intersect_packet(&ray, 1, &out);
}

void TaoIntersector::intersect_packet(const TaoRay* rays, int count,
                                      std::vector<TaoHit>* const* hits, bool sorted) const {
  if (count < 1 || count > kPacketRays)
    throw std::invalid_argument("TaoIntersector::intersect_packet: 1 to " +
                                std::to_string(kPacketRays) + " rays, not " + std::to_string(count));
  CollectContext c{{}, &tao_, 0, {}, std::numeric_limits<int>::max(), -1, {},
                   rays[0].back_faces};
  // Several rays are those of neighbouring pixels.
  embree::IntersectQuery query(c.context, /*coherent=*/count > 1);
  size_t first_hit[kPacketRays] = {};
  alignas(64) int valid[kPacketRays] = {};
  int first_chunk = std::numeric_limits<int>::max(), last_chunk = -1;
  for (int i = 0; i < count; ++i) {
    const TaoRay& ray = rays[i];
    // Intervals [first, last] need the triangles of samples first ... last + 1.
    const int first_interval = std::max(ray.first_interval, 0);
    const int last_interval = std::min(ray.last_interval, tao_.sample_count() - 2);
    c.lanes[i] = {&ray, hits[i], first_interval, last_interval + 1};
    if (ray.back_faces != c.back_faces) c.back_faces = nullptr;
    first_hit[i] = hits[i]->size();
    if (first_interval > last_interval) continue;
    valid[i] = -1;
    c.first_sample = std::min(c.first_sample, first_interval);
    c.last_sample = std::max(c.last_sample, last_interval + 1);
    first_chunk = std::min(first_chunk, first_interval / kChunkSamples);
    last_chunk = std::max(last_chunk, (last_interval + 1) / kChunkSamples);
  }
  // The patch test computes whole SIMD groups of lanes: those past `count` repeat the last ray.
  for (int i = 0; i < count; ++i) {
    const PatchRay patch_ray(rays[i].origin, rays[i].direction);
    for (int lane = i; lane < (i + 1 < count ? i + 1 : kPacketRays); ++lane)
      c.patch_rays.set(lane, patch_ray, rays[i].t_min, rays[i].t_max);
  }
  if (count == 1) {
    // One ray alone is faster through Embree's single-ray traversal.
    const TaoRay& ray = rays[0];
    RTCRayHit single;
    single.ray.org_x = float(ray.origin.x), single.ray.org_y = float(ray.origin.y),
    single.ray.org_z = float(ray.origin.z);
    single.ray.dir_x = float(ray.direction.x), single.ray.dir_y = float(ray.direction.y),
    single.ray.dir_z = float(ray.direction.z);
    single.ray.tnear = embree_tnear(ray);
    single.ray.tfar = embree_tfar(ray);
    single.ray.time = 0.0f;
    single.ray.mask = 0xffffffffu;
    single.ray.id = 0;
    single.ray.flags = 0;
    single.hit.geomID = single.hit.primID = single.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    for (int chunk = first_chunk; chunk <= last_chunk; ++chunk) {
      c.chunk_first_sample = chunk * kChunkSamples;
      query.intersect1(impl_->triangle_chunks[size_t(chunk)], single);
      query.intersect1(impl_->patch_chunk_scenes[size_t(chunk)], single);
    }
  } else {
    RTCRayHit16 packet;
    for (int i = 0; i < kPacketRays; ++i) {
      const TaoRay& ray = rays[std::min(i, count - 1)];  // unused lanes are invalid copies
      packet.ray.org_x[i] = float(ray.origin.x);
      packet.ray.org_y[i] = float(ray.origin.y);
      packet.ray.org_z[i] = float(ray.origin.z);
      packet.ray.dir_x[i] = float(ray.direction.x);
      packet.ray.dir_y[i] = float(ray.direction.y);
      packet.ray.dir_z[i] = float(ray.direction.z);
      // Embree honours `valid` only where it runs 16-ray packets natively: elsewhere a ray is
      // inactive when its tnear exceeds its tfar.
      packet.ray.tnear[i] = embree_tnear(ray);
      packet.ray.tfar[i] = valid[i] ? embree_tfar(ray) : -std::numeric_limits<float>::infinity();
      packet.ray.time[i] = 0.0f;
      packet.ray.mask[i] = 0xffffffffu;
      packet.ray.id[i] = unsigned(i);
      packet.ray.flags[i] = 0;
      packet.hit.geomID[i] = packet.hit.primID[i] = packet.hit.instID[0][i] =
          RTC_INVALID_GEOMETRY_ID;
    }
    for (int chunk = first_chunk; chunk <= last_chunk; ++chunk) {
      c.chunk_first_sample = chunk * kChunkSamples;
      query.intersect16(valid, impl_->triangle_chunks[size_t(chunk)], packet);
      query.intersect16(valid, impl_->patch_chunk_scenes[size_t(chunk)], packet);
    }
  }
  if (sorted)
    for (int i = 0; i < count; ++i) sort_and_deduplicate(*hits[i], first_hit[i]);
}

}  // namespace impasto
