#include "canvas/proxy_distance.h"

#include "base/embree.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <xmmintrin.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>

namespace impasto {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr unsigned kMaxLeafSize = 4;
constexpr uint32_t kLeafBit = 0x80000000u;
// Clusters farther than this many radii are replaced by their dipole in the winding number
// (Barill et al. 2018 use 2 with second-order terms; the first-order dipole alone needs more).
constexpr double kWindingFarRatio = 3.0;

// Per-triangle data for Ericson's closest point test (Real-Time Collision Detection §5.1.5),
// with the dot products that depend on the triangle alone computed once: with ap = p - a,
//   d1 = ab·ap, d2 = ac·ap, d3 = ab·bp = d1 - ab·ab, d4 = ac·bp = d2 - ab·ac,
//   d5 = ab·cp = d1 - ab·ac, d6 = ac·cp = d2 - ac·ac,
// so a query costs two dot products, plus one for the plane distance that rejects most
// triangles before them.
struct alignas(64) TriangleRecord {
  Vec3 a, ab, ac;
  Vec3 unit_normal;  // of the plane, zero for a degenerate triangle (not the oriented one)
  double ab_ab, ab_ac, ac_ac;
  int32_t triangle;  // index in the mesh
  uint32_t flags;    // kDegenerate, kUnreliableSign << feature
};
constexpr uint32_t kDegenerate = 1u;
// Feature codes: 0 face, 1..3 edges ab, bc, ca (mesh edges 0, 1, 2), 4..6 vertices a, b, c.
constexpr uint32_t kUnreliableSignShift = 1u;

enum FeatureCode : int { kFace = 0, kEdgeAB = 1, kEdgeBC = 2, kEdgeCA = 3, kVertexA = 4, kVertexB = 5, kVertexC = 6 };

double length2(const Vec3& v) { return glm::dot(v, v); }

// Closest point on a degenerate (collinear) triangle: the nearest of its three sides.
struct SideHit {
  double distance2;
  int feature;
  double t;  // along the side
};
SideHit closest_on_sides(const TriangleRecord& r, const Vec3& p) {
  const Vec3 ap = p - r.a;
  const Vec3 bc = r.ac - r.ab;
  SideHit best{std::numeric_limits<double>::infinity(), kVertexA, 0.0};
  const Vec3 starts[3] = {ap, ap - r.ab, ap - r.ac};
  const Vec3 sides[3] = {r.ab, bc, -r.ac};
  for (int k = 0; k < 3; ++k) {
    const double dd = glm::dot(sides[k], sides[k]);
    const double t = dd > 0.0 ? std::clamp(glm::dot(starts[k], sides[k]) / dd, 0.0, 1.0) : 0.0;
    const double d2 = length2(starts[k] - t * sides[k]);
    if (d2 < best.distance2) {
      int feature = kEdgeAB + k;
      if (t <= 0.0) feature = kVertexA + k;
      else if (t >= 1.0) feature = kVertexA + (k + 1) % 3;
      best = {d2, feature, t};
    }
  }
  return best;
}

// Squared distance from p to the triangle (the hot loop: no closest point, no feature).
inline double triangle_distance2(const TriangleRecord& r, const Vec3& p) {
  const Vec3 ap = p - r.a;
  if (r.flags & kDegenerate) return closest_on_sides(r, p).distance2;
  const double d1 = glm::dot(r.ab, ap), d2 = glm::dot(r.ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return length2(ap);  // vertex a
  const double d3 = d1 - r.ab_ab, d4 = d2 - r.ab_ac;
  if (d3 >= 0.0 && d4 <= d3) return length2(ap - r.ab);  // vertex b
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return length2(ap - (d1 / (d1 - d3)) * r.ab);  // ab
  const double d5 = d1 - r.ab_ac, d6 = d2 - r.ac_ac;
  if (d6 >= 0.0 && d5 <= d6) return length2(ap - r.ac);  // vertex c
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return length2(ap - (d2 / (d2 - d6)) * r.ac);  // ac
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {  // bc
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return length2(ap - r.ab - w * (r.ac - r.ab));
  }
  const double plane = glm::dot(ap, r.unit_normal);  // face interior
  return plane * plane;
}

// The same test, returning the closest point and its feature (for the winning triangle).
struct TriangleHit {
  Vec3 point;
  int feature;
};
TriangleHit closest_on_triangle(const TriangleRecord& r, const Vec3& p) {
  const Vec3 ap = p - r.a;
  if (r.flags & kDegenerate) {
    const SideHit s = closest_on_sides(r, p);
    const Vec3 corners[3] = {r.a, r.a + r.ab, r.a + r.ac};
    const int side = s.feature >= kVertexA ? -1 : s.feature - kEdgeAB;
    if (side < 0) return {corners[s.feature - kVertexA], s.feature};
    return {corners[side] + s.t * (corners[(side + 1) % 3] - corners[side]), s.feature};
  }
  const double d1 = glm::dot(r.ab, ap), d2 = glm::dot(r.ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {r.a, kVertexA};
  const double d3 = d1 - r.ab_ab, d4 = d2 - r.ab_ac;
  if (d3 >= 0.0 && d4 <= d3) return {r.a + r.ab, kVertexB};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return {r.a + (d1 / (d1 - d3)) * r.ab, kEdgeAB};
  const double d5 = d1 - r.ab_ac, d6 = d2 - r.ac_ac;
  if (d6 >= 0.0 && d5 <= d6) return {r.a + r.ac, kVertexC};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return {r.a + (d2 / (d2 - d6)) * r.ac, kEdgeCA};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {r.a + r.ab + w * (r.ac - r.ab), kEdgeBC};
  }
  // Face interior: the projection onto the plane.
  return {p - glm::dot(ap, r.unit_normal) * r.unit_normal, kFace};
}

// The smallest circle around a triangle (the ball around a degenerate one): the circumcircle
// of an acute triangle, else the circle on its longest side; the radius reaches every corner.
struct Disk {
  Vec3 centre;
  double radius;
};
Disk enclosing_disk(const TriangleRecord& r) {
  const Vec3 corners[3] = {r.a, r.a + r.ab, r.a + r.ac};
  const Vec3 bc = r.ac - r.ab;
  const double ab2 = r.ab_ab, ac2 = r.ac_ac, bc2 = length2(bc);
  Vec3 centre;
  if (ab2 >= ac2 + bc2) centre = 0.5 * (corners[0] + corners[1]);       // obtuse at c
  else if (ac2 >= ab2 + bc2) centre = 0.5 * (corners[0] + corners[2]);  // obtuse at b
  else if (bc2 >= ab2 + ac2) centre = 0.5 * (corners[1] + corners[2]);  // obtuse at a
  else {
    const Vec3 n = glm::cross(r.ab, r.ac);
    centre = r.a + (ac2 * glm::cross(n, r.ab) + ab2 * glm::cross(r.ac, n)) / (2.0 * length2(n));
  }
  // A (nearly) collinear triangle that rounding let through to the circumcircle: its centroid.
  if (!std::isfinite(centre.x + centre.y + centre.z) || length2(centre - r.a) > 4.0 * (ab2 + ac2 + bc2))
    centre = (corners[0] + corners[1] + corners[2]) / 3.0;
  double radius = 0.0;
  for (const Vec3& p : corners) radius = std::max(radius, glm::length(p - centre));
  return {centre, radius};
}

// Solid angle of triangle (a, b, c) seen from the origin (Van Oosterom & Strackee 1983),
// positive when the triangle is counter-clockwise seen from outside and the origin is behind it.
double solid_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
  const double det = glm::dot(a, glm::cross(b, c));
  const double div = la * lb * lc + glm::dot(a, b) * lc + glm::dot(b, c) * la + glm::dot(c, a) * lb;
  return 2.0 * std::atan2(det, div);
}

// A lower bound on the distance to each of a leaf's (up to 4) triangles, in single precision
// relative to the mesh's centre, tested for all four at once before any triangle record is
// read: the triangle lies in its plane n · y = offset, inside the disk of radius r around m
// (its smallest enclosing circle), so for x at signed height h = n · x - offset above the
// plane and in-plane offset w = (x - m) - h n from the disk's centre,
//   |x - y|² >= h² + max(|w| - r, 0)²     for every point y of the triangle.
// A degenerate triangle has n = 0 (h = 0, w = x - m: the distance to its enclosing ball).
// Empty slots never pass (r = -inf).
struct alignas(64) LeafBounds {
  float normal[3][4];
  float offset[4];
  float disk_centre[3][4];
  float disk_radius[4];
};
constexpr uint32_t kNoTriangle = 0xFFFFFFFFu;

// A 4-wide node: child boxes in single precision (relative to the mesh's centre, rounded
// outward and padded) for SIMD distance tests; child codes: a node index, or kLeafBit |
// first record << 3 | record count.
struct alignas(64) BvhNode {
  float lower[3][4];
  float upper[3][4];
  uint32_t child[4];
};

// Dipole of a cluster of triangles for the winding number: Σ area · n, the area-weighted
// centroid, and a radius enclosing the cluster around it.
struct ClusterDipole {
  Vec3 area_normal{0.0};
  Vec3 centroid{0.0};
  double area = 0.0;
  double radius = 0.0;
};

// The tree as rtcBuildBVH hands it over, before flattening.
struct BuildNode {
  bool leaf = false;
  unsigned count = 0;
  BuildNode* children[4] = {nullptr, nullptr, nullptr, nullptr};
  RTCBounds bounds[4];
  unsigned primitives[kMaxLeafSize];
};

void* create_node(RTCThreadLocalAllocator allocator, unsigned child_count, void*) {
  auto* node = new (rtcThreadLocalAlloc(allocator, sizeof(BuildNode), 16)) BuildNode();
  node->count = child_count;
  return node;
}
void set_node_children(void* node, void** children, unsigned child_count, void*) {
  for (unsigned i = 0; i < child_count; ++i)
    static_cast<BuildNode*>(node)->children[i] = static_cast<BuildNode*>(children[i]);
}
void set_node_bounds(void* node, const RTCBounds** bounds, unsigned child_count, void*) {
  for (unsigned i = 0; i < child_count; ++i) static_cast<BuildNode*>(node)->bounds[i] = *bounds[i];
}
void* create_leaf(RTCThreadLocalAllocator allocator, const RTCBuildPrimitive* primitives,
                  size_t primitive_count, void*) {
  auto* node = new (rtcThreadLocalAlloc(allocator, sizeof(BuildNode), 16)) BuildNode();
  node->leaf = true;
  node->count = unsigned(primitive_count);
  for (size_t i = 0; i < primitive_count; ++i) node->primitives[i] = primitives[i].primID;
  return node;
}

// Each thread's memory of its previous queries on one proxy (keyed by the proxy's owner id,
// never reused, so it cannot answer for another mesh):
// - the previous answer's record, whose distance bounds the next query from above;
// - a local set of leaves: every leaf whose box is within `radius` of `centre`. A query x
//   whose upper bound u (the distance to the previous answer's triangle) satisfies
//   |x - centre| + u <= radius has all triangles within u of x in the set (each lies within
//   |x - centre| + u of the centre), so scanning the set alone finds the exact closest
//   triangle. Consecutive stroke points are close, so the set, centred a few steps ahead
//   along the last step, serves several queries before it is gathered again.
constexpr int kCachedLeafCapacity = 128;
struct QueryCache {
  uint64_t owner = 0;
  uint32_t record = 0;   // previous answer
  int leaf_count = -1;   // -1: no set
  Vec3 previous{0.0};    // previous query point
  Vec3 centre{0.0};
  double radius = 0.0;
  // The leaves' boxes (as in their parent node) in groups of 4, and their child codes;
  // unused slots have empty boxes.
  alignas(16) float lower[3][kCachedLeafCapacity] = {};
  alignas(16) float upper[3][kCachedLeafCapacity] = {};
  uint32_t code[kCachedLeafCapacity] = {};
};
thread_local QueryCache t_cache;
// The set is centred this many steps ahead of the query and reaches this many steps beyond
// its bound.
constexpr double kCacheLeadSteps = 1.5;
constexpr double kCacheMarginSteps = 0.5;
struct ClosestSearch;
std::atomic<uint64_t> g_next_owner{1};

float round_down(double v) {
  const float f = float(v);
  return double(f) > v ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}
float round_up(double v) {
  const float f = float(v);
  return double(f) < v ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

}  // namespace

struct ProxySignedDistance::Impl {
  ProxyMesh mesh;
  ClosestPointMethod method;
  uint64_t owner = g_next_owner.fetch_add(1);
  double orientation = 1.0;  // -1 when a closed manifold's normals point inward
  bool winding_sign = false;
  double gradient_delta = 0.0;
  double diagonal = 0.0;
  Vec3 centre{0.0};
  float box_pad = 0.0f;
  double cache_step_limit = 0.0;  // steps at least this long skip the local leaf set

  std::vector<TriangleRecord> records;     // in leaf order
  // Per record, the pseudonormal of each feature (by feature code), where a zero one is
  // replaced by the face's: one read for the winner instead of two dependent ones.
  std::vector<std::array<Vec3, 7>> record_normals;
  std::vector<uint32_t> record_of_triangle;
  std::vector<Vec3> face_normals;          // oriented, per triangle
  std::vector<Vec3> edge_normals;          // per mesh edge
  std::vector<Vec3> vertex_normals;
  std::vector<BvhNode> nodes;
  std::vector<LeafBounds> leaf_bounds;     // one per 4 records
  std::vector<ClusterDipole> dipoles;      // 4 per node, one per child slot

  RTCDevice device = nullptr;
  RTCScene scene = nullptr;

  explicit Impl(const ProxyMesh& m, ClosestPointMethod how) : mesh(m), method(how) {}
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  void compute_normals();
  void build_hierarchy();
  void build_embree_scene();
  uint32_t flatten(const BuildNode* node, std::vector<uint32_t>& order);
  ClusterDipole dipole_of_leaf(uint32_t first, uint32_t count) const;
  Vec3 feature_normal(const TriangleRecord& r, int feature) const;
  void tabulate_record_normals();
  uint32_t closest(const Vec3& x) const;

  // Closest record to x and its squared distance.
  uint32_t closest_record(const Vec3& x, double& best2) const;
  uint32_t traverse(ClosestSearch& search) const;
  void prefetch_leaf(uint32_t code) const;
  bool gather_leaves(const Vec3& c, double radius, QueryCache& cache) const;
  uint32_t closest_record_embree(const Vec3& x, double& best2) const;
  double winding_number(const Vec3& x) const;
  ClosestPoint closest_point(const Vec3& x) const;
};

void ProxySignedDistance::Impl::compute_normals() {
  const auto& V = mesh.vertices();
  const auto& F = mesh.triangles();
  const ProxyTopology& topo = mesh.topology();
  winding_sign = !topo.closed_manifold();
  orientation = (!winding_sign && topo.signed_volume < 0.0) ? -1.0 : 1.0;

  face_normals.assign(F.size(), Vec3(0.0));
  edge_normals.assign(size_t(topo.edge_count), Vec3(0.0));
  vertex_normals.assign(V.size(), Vec3(0.0));
  std::vector<uint8_t> edge_touches_degenerate(size_t(topo.edge_count), 0);
  std::vector<uint8_t> vertex_touches_degenerate(V.size(), 0);
  const auto& edges = mesh.triangle_edges();
  for (size_t t = 0; t < F.size(); ++t) {
    if (mesh.degenerate(int(t))) {
      for (int k = 0; k < 3; ++k) {
        edge_touches_degenerate[size_t(edges[3 * t + size_t(k)])] = 1;
        vertex_touches_degenerate[size_t(F[t][size_t(k)])] = 1;
      }
      continue;
    }
    const Vec3 p[3] = {V[size_t(F[t][0])], V[size_t(F[t][1])], V[size_t(F[t][2])]};
    const Vec3 n = orientation * glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
    face_normals[t] = n;
    for (int k = 0; k < 3; ++k) {
      edge_normals[size_t(edges[3 * t + size_t(k)])] += n;
      // Angle of the triangle at corner k.
      const Vec3 u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
      const double angle = std::atan2(glm::length(glm::cross(u, w)), glm::dot(u, w));
      vertex_normals[size_t(F[t][size_t(k)])] += angle * n;
    }
  }
  auto normalise = [](Vec3& v) {
    const double l = glm::length(v);
    v = l > 0.0 ? v / l : Vec3(0.0);
  };
  for (Vec3& n : edge_normals) normalise(n);
  for (Vec3& n : vertex_normals) normalise(n);

  records.resize(F.size());
  for (size_t t = 0; t < F.size(); ++t) {
    TriangleRecord& r = records[t];
    const Vec3 a = V[size_t(F[t][0])], b = V[size_t(F[t][1])], c = V[size_t(F[t][2])];
    r.a = a;
    r.ab = b - a;
    r.ac = c - a;
    r.ab_ab = glm::dot(r.ab, r.ab);
    r.ab_ac = glm::dot(r.ab, r.ac);
    r.ac_ac = glm::dot(r.ac, r.ac);
    r.unit_normal = face_normals[t];
    r.triangle = int32_t(t);
    r.flags = mesh.degenerate(int(t)) ? kDegenerate : 0u;
    // Features whose pseudonormal cannot be trusted for the sign: next to a zero-area
    // triangle (its normal is undefined) or zero.
    const bool face_bad = mesh.degenerate(int(t));
    if (face_bad) r.flags |= 1u << (kUnreliableSignShift + kFace);
    for (int k = 0; k < 3; ++k) {
      const size_t e = size_t(edges[3 * t + size_t(k)]);
      if (edge_touches_degenerate[e] || length2(edge_normals[e]) == 0.0)
        r.flags |= 1u << (kUnreliableSignShift + kEdgeAB + k);
      const size_t v = size_t(F[t][size_t(k)]);
      if (vertex_touches_degenerate[v] || length2(vertex_normals[v]) == 0.0)
        r.flags |= 1u << (kUnreliableSignShift + kVertexA + k);
    }
  }

  Vec3 lower(std::numeric_limits<double>::infinity()), upper(-lower);
  for (const ProxyTriangle& tri : F)
    for (int32_t v : tri) lower = glm::min(lower, V[size_t(v)]), upper = glm::max(upper, V[size_t(v)]);
  centre = 0.5 * (lower + upper);
  diagonal = glm::length(upper - lower);
  gradient_delta = 1e-8 * diagonal;
  box_pad = float(1e-6 * diagonal + 1e-30);
}

ClusterDipole ProxySignedDistance::Impl::dipole_of_leaf(uint32_t first, uint32_t count) const {
  ClusterDipole d;
  double area = 0.0;
  for (uint32_t i = first; i < first + count; ++i) {
    const TriangleRecord& r = records[i];
    const Vec3 twice = orientation * glm::cross(r.ab, r.ac);
    const double a = 0.5 * glm::length(twice);
    d.area_normal += 0.5 * twice;
    d.centroid += a * (r.a + (r.ab + r.ac) / 3.0);
    area += a;
  }
  d.area = area;
  d.centroid = area > 0.0 ? d.centroid / area : records[first].a;
  for (uint32_t i = first; i < first + count; ++i) {
    const TriangleRecord& r = records[i];
    for (const Vec3& p : {r.a, r.a + r.ab, r.a + r.ac})
      d.radius = std::max(d.radius, glm::length(p - d.centroid));
  }
  return d;
}

uint32_t ProxySignedDistance::Impl::flatten(const BuildNode* build, std::vector<uint32_t>& order) {
  const uint32_t index = uint32_t(nodes.size());
  nodes.emplace_back();
  dipoles.resize(4 * nodes.size());
  BvhNode node;
  for (int axis = 0; axis < 3; ++axis)
    for (int i = 0; i < 4; ++i) {
      node.lower[axis][i] = std::numeric_limits<float>::infinity();
      node.upper[axis][i] = -std::numeric_limits<float>::infinity();
    }
  for (int i = 0; i < 4; ++i) node.child[i] = kLeafBit;  // empty leaf
  for (unsigned i = 0; i < build->count; ++i) {
    const BuildNode* child = build->children[i];
    if (child->leaf) {
      // Leaves start at multiples of 4 records, so that each has one LeafBounds entry.
      const uint32_t first = uint32_t(order.size());
      for (unsigned k = 0; k < 4; ++k)
        order.push_back(k < child->count ? child->primitives[k] : kNoTriangle);
      node.child[i] = kLeafBit | (first << 3) | child->count;
    } else {
      node.child[i] = flatten(child, order);
    }
    const RTCBounds& b = build->bounds[i];
    node.lower[0][i] = b.lower_x - box_pad, node.lower[1][i] = b.lower_y - box_pad;
    node.lower[2][i] = b.lower_z - box_pad;
    node.upper[0][i] = b.upper_x + box_pad, node.upper[1][i] = b.upper_y + box_pad;
    node.upper[2][i] = b.upper_z + box_pad;
  }
  nodes[index] = node;
  return index;
}

void ProxySignedDistance::Impl::build_hierarchy() {
  const size_t n = records.size();
  std::vector<RTCBuildPrimitive> primitives(n);
  for (size_t t = 0; t < n; ++t) {
    const TriangleRecord& r = records[t];
    Vec3 lo = r.a - centre, hi = lo;
    for (const Vec3& p : {r.a + r.ab - centre, r.a + r.ac - centre}) lo = glm::min(lo, p), hi = glm::max(hi, p);
    RTCBuildPrimitive& prim = primitives[t];
    prim.lower_x = round_down(lo.x), prim.lower_y = round_down(lo.y), prim.lower_z = round_down(lo.z);
    prim.upper_x = round_up(hi.x), prim.upper_y = round_up(hi.y), prim.upper_z = round_up(hi.z);
    prim.geomID = 0;
    prim.primID = unsigned(t);
  }
  RTCBVH bvh = rtcNewBVH(device);
  RTCBuildArguments args = rtcDefaultBuildArguments();
  args.buildQuality = RTC_BUILD_QUALITY_MEDIUM;
  args.maxBranchingFactor = 4;
  // Leaves of (up to) 4 triangles: a leaf's 4 triangles are tested at once (LeafBounds), so the
  // SAH counts them in blocks of 4, and no leaf is split below 4. (With single-triangle costs
  // the builder made nearly every leaf one triangle: 4 times the records, a quarter of each
  // SIMD test used, twice the node visits.)
  args.minLeafSize = kMaxLeafSize;
  args.maxLeafSize = kMaxLeafSize;
  args.sahBlockSize = kMaxLeafSize;
  args.traversalCost = 1.0f;
  args.intersectionCost = 1.0f;
  args.bvh = bvh;
  args.primitives = primitives.data();
  args.primitiveCount = n;
  args.primitiveArrayCapacity = n;
  args.createNode = create_node;
  args.setNodeChildren = set_node_children;
  args.setNodeBounds = set_node_bounds;
  args.createLeaf = create_leaf;
  const BuildNode* root = static_cast<const BuildNode*>(rtcBuildBVH(&args));
  if (!root) {
    rtcReleaseBVH(bvh);
    throw std::runtime_error("Embree could not build the proxy hierarchy (error " +
                             std::to_string(int(rtcGetDeviceError(device))) + ")");
  }
  std::vector<uint32_t> order;
  order.reserve(2 * n);
  if (root->leaf) {
    // A handful of triangles: one node above the single leaf.
    BuildNode top;
    top.count = 1;
    top.children[0] = const_cast<BuildNode*>(root);
    RTCBounds all{};
    all.lower_x = all.lower_y = all.lower_z = std::numeric_limits<float>::infinity();
    all.upper_x = all.upper_y = all.upper_z = -std::numeric_limits<float>::infinity();
    for (const RTCBuildPrimitive& p : primitives) {
      all.lower_x = std::min(all.lower_x, p.lower_x), all.upper_x = std::max(all.upper_x, p.upper_x);
      all.lower_y = std::min(all.lower_y, p.lower_y), all.upper_y = std::max(all.upper_y, p.upper_y);
      all.lower_z = std::min(all.lower_z, p.lower_z), all.upper_z = std::max(all.upper_z, p.upper_z);
    }
    top.bounds[0] = all;
    flatten(&top, order);
  } else {
    flatten(root, order);
  }
  rtcReleaseBVH(bvh);

  // Records in leaf order, so that a leaf reads consecutive memory; padding slots hold an
  // (unused) copy of the first triangle.
  std::vector<TriangleRecord> sorted(order.size());
  record_of_triangle.assign(n, 0);
  leaf_bounds.assign(order.size() / 4, LeafBounds());
  for (size_t i = 0; i < order.size(); ++i) {
    LeafBounds& bounds = leaf_bounds[i / 4];
    const size_t slot = i % 4;
    if (order[i] == kNoTriangle) {
      sorted[i] = records[0];
      for (int axis = 0; axis < 3; ++axis) bounds.normal[axis][slot] = 0.0f, bounds.disk_centre[axis][slot] = 0.0f;
      bounds.offset[slot] = 0.0f, bounds.disk_radius[slot] = -std::numeric_limits<float>::infinity();
      continue;
    }
    const TriangleRecord& r = sorted[i] = records[order[i]];
    record_of_triangle[size_t(r.triangle)] = uint32_t(i);
    const Vec3& normal = r.unit_normal;  // zero for a degenerate triangle
    const Disk disk = enclosing_disk(r);
    for (int axis = 0; axis < 3; ++axis) {
      bounds.normal[axis][slot] = float(normal[axis]);
      bounds.disk_centre[axis][slot] = float(disk.centre[axis] - centre[axis]);
    }
    bounds.offset[slot] = float(glm::dot(normal, r.a - centre));
    bounds.disk_radius[slot] = round_up(disk.radius);
  }
  records.swap(sorted);

  // Steps longer than a typical leaf would gather sets too large to pay off.
  double leaf_diagonals = 0.0;
  size_t leaf_count = 0;
  for (const BvhNode& node : nodes)
    for (int i = 0; i < 4; ++i)
      if ((node.child[i] & kLeafBit) && (node.child[i] & 7u)) {
        leaf_diagonals += glm::length(Vec3(node.upper[0][i] - node.lower[0][i], node.upper[1][i] - node.lower[1][i],
                                           node.upper[2][i] - node.lower[2][i]));
        ++leaf_count;
      }
  cache_step_limit = leaf_count ? leaf_diagonals / double(leaf_count) : 0.0;

  // Dipoles bottom-up: children are flattened after their parent, so walk the nodes backwards.
  for (size_t ni = nodes.size(); ni-- > 0;) {
    const BvhNode& node = nodes[ni];
    for (int i = 0; i < 4; ++i) {
      const uint32_t code = node.child[i];
      ClusterDipole& d = dipoles[4 * ni + size_t(i)];
      if (code & kLeafBit) {
        const uint32_t count = code & 7u;
        if (count) d = dipole_of_leaf((code & ~kLeafBit) >> 3, count);
        continue;
      }
      d = ClusterDipole();
      for (int k = 0; k < 4; ++k) {
        const ClusterDipole& c = dipoles[4 * size_t(code) + size_t(k)];
        d.area_normal += c.area_normal;
        d.centroid += c.area * c.centroid;
        d.area += c.area;
      }
      d.centroid = d.area > 0.0 ? d.centroid / d.area
                                : Vec3(0.5 * (node.lower[0][i] + node.upper[0][i]),
                                       0.5 * (node.lower[1][i] + node.upper[1][i]),
                                       0.5 * (node.lower[2][i] + node.upper[2][i])) + centre;
      // Enclosing radius: the farthest corner of the child's box.
      for (int corner = 0; corner < 8; ++corner) {
        const Vec3 p = centre + Vec3(corner & 1 ? node.upper[0][i] : node.lower[0][i],
                                     corner & 2 ? node.upper[1][i] : node.lower[1][i],
                                     corner & 4 ? node.upper[2][i] : node.lower[2][i]);
        d.radius = std::max(d.radius, glm::length(p - d.centroid));
      }
    }
  }
}

namespace {

struct EmbreeQueryState {
  const std::vector<TriangleRecord>* records;
  const std::vector<uint32_t>* record_of_triangle;
  Vec3 point;
  double best2;
  uint32_t best;
};

bool embree_closest_callback(RTCPointQueryFunctionArguments* args) {
  auto* state = static_cast<EmbreeQueryState*>(args->userPtr);
  const uint32_t record = (*state->record_of_triangle)[args->primID];
  const double d2 = triangle_distance2((*state->records)[record], state->point);
  if (d2 < state->best2) {
    state->best2 = d2;
    state->best = record;
    args->query->radius = round_up(std::sqrt(d2));
    return true;
  }
  return false;
}

}  // namespace

void ProxySignedDistance::Impl::build_embree_scene() {
  const auto& V = mesh.vertices();
  const auto& F = mesh.triangles();
  scene = rtcNewScene(device);
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), V.size()));
  for (size_t i = 0; i < V.size(); ++i)
    for (int c = 0; c < 3; ++c) vertices[3 * i + size_t(c)] = float(V[i][c]);
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), F.size()));
  for (size_t t = 0; t < F.size(); ++t)
    for (int c = 0; c < 3; ++c) indices[3 * t + size_t(c)] = unsigned(F[t][size_t(c)]);
  rtcSetGeometryPointQueryFunction(geometry, embree_closest_callback);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene);
}

namespace {

// The state of one closest-triangle search: the point in single precision relative to the
// mesh's centre for the SIMD box and triangle bound tests, the best record so far and the
// pruning limits derived from it.
struct ClosestSearch {
  const std::vector<TriangleRecord>& records;
  const std::vector<LeafBounds>& leaf_bounds;
  Vec3 x;
  __m128 px, py, pz;
  double bound_slack;
  uint32_t best;
  double best2;
  double best_distance;  // sqrt(best2)
  float limit;        // on squared box distances
  float bound_limit;  // on squared triangle bounds (LeafBounds)

  ClosestSearch(const std::vector<TriangleRecord>& r, const std::vector<LeafBounds>& bounds,
                const Vec3& point, const Vec3& centre, double diagonal, uint32_t start)
      : records(r), leaf_bounds(bounds), x(point), best(start) {
    const Vec3 local = x - centre;
    px = _mm_set1_ps(float(local.x)), py = _mm_set1_ps(float(local.y)), pz = _mm_set1_ps(float(local.z));
    // Triangle bounds: every quantity in them is at most S = |x - centre| + diagonal and is
    // computed from single-precision data in a few operations, so each carries an error of a
    // few tens of float epsilons (6e-8) times S; the slack is ten times that.
    // (|x - centre| is taken as its upper bound |x|₁, which needs no square root.)
    bound_slack = 1e-5 * (std::abs(local.x) + std::abs(local.y) + std::abs(local.z) + diagonal);
    set_best(start, triangle_distance2(records[start], x));
  }
  void set_best(uint32_t record, double d2) {
    best = record, best2 = d2;
    // Single-precision box distances are compared with a little slack (the boxes are padded).
    limit = float(d2 * (1.0 + 1e-5));
    best_distance = std::sqrt(d2);
    const double reach = best_distance * (1.0 + 1e-5) + bound_slack;
    bound_limit = float(reach * reach);
  }

  // Squared distances from the point to four boxes (SoA: lower[axis][i], upper[axis][i]).
  __m128 box_distance2(const float* lx, const float* ly, const float* lz, const float* ux,
                       const float* uy, const float* uz) const {
    const __m128 zero = _mm_setzero_ps();
    const __m128 dx = _mm_max_ps(_mm_max_ps(_mm_sub_ps(_mm_load_ps(lx), px), _mm_sub_ps(px, _mm_load_ps(ux))), zero);
    const __m128 dy = _mm_max_ps(_mm_max_ps(_mm_sub_ps(_mm_load_ps(ly), py), _mm_sub_ps(py, _mm_load_ps(uy))), zero);
    const __m128 dz = _mm_max_ps(_mm_max_ps(_mm_sub_ps(_mm_load_ps(lz), pz), _mm_sub_ps(pz, _mm_load_ps(uz))), zero);
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
  }

  // Squared lower bounds (LeafBounds) on the distances to the 4 triangles of a leaf.
  __m128 triangle_bound2(const LeafBounds& b) const {
    const __m128 nx = _mm_load_ps(b.normal[0]), ny = _mm_load_ps(b.normal[1]), nz = _mm_load_ps(b.normal[2]);
    const __m128 h = _mm_sub_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(nx, px), _mm_mul_ps(ny, py)), _mm_mul_ps(nz, pz)),
                                _mm_load_ps(b.offset));
    const __m128 wx = _mm_sub_ps(_mm_sub_ps(px, _mm_load_ps(b.disk_centre[0])), _mm_mul_ps(h, nx));
    const __m128 wy = _mm_sub_ps(_mm_sub_ps(py, _mm_load_ps(b.disk_centre[1])), _mm_mul_ps(h, ny));
    const __m128 wz = _mm_sub_ps(_mm_sub_ps(pz, _mm_load_ps(b.disk_centre[2])), _mm_mul_ps(h, nz));
    const __m128 w = _mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(wx, wx), _mm_mul_ps(wy, wy)), _mm_mul_ps(wz, wz)));
    const __m128 outside = _mm_max_ps(_mm_sub_ps(w, _mm_load_ps(b.disk_radius)), _mm_setzero_ps());
    return _mm_add_ps(_mm_mul_ps(h, h), _mm_mul_ps(outside, outside));
  }

  // The leaf's triangles whose lower bounds are below the best so far (with slack for single
  // precision) are tested exactly.
  void test_leaf(uint32_t first) {
    int mask = _mm_movemask_ps(_mm_cmplt_ps(triangle_bound2(leaf_bounds[first / 4]), _mm_set1_ps(bound_limit)));
    // The best so far (usually the previous query's triangle, in the nearest leaf) is known.
    if (best - first < 4u) mask &= ~(1 << (best - first));
    while (mask) {
      const uint32_t i = first + uint32_t(__builtin_ctz(unsigned(mask)));
      mask &= mask - 1;
      const double d2 = triangle_distance2(records[i], x);
      if (d2 < best2) set_best(i, d2);
    }
  }

  // The leaf's triangles whose lower bounds are below the best so far, kept for later.
  void collect_leaf(uint32_t first, float* bound, uint32_t* record, int& count) const {
    alignas(16) float b[4];
    const __m128 b2 = triangle_bound2(leaf_bounds[first / 4]);
    _mm_store_ps(b, b2);
    int mask = _mm_movemask_ps(_mm_cmplt_ps(b2, _mm_set1_ps(bound_limit)));
    if (best - first < 4u) mask &= ~(1 << (best - first));
    while (mask) {
      const int i = __builtin_ctz(unsigned(mask));
      mask &= mask - 1;
      bound[count] = b[i], record[count++] = first + uint32_t(i);
    }
  }
  // Tests the collected triangles exactly, lowest bound first, until the lowest bound left
  // cannot beat the best: the first tests usually find the closest triangle, whose distance
  // then rules out the rest.
  void test_collected(float* bound, uint32_t* record, int count) {
    while (count > 0) {
      int k = 0;
      for (int j = 1; j < count; ++j) k = bound[j] < bound[k] ? j : k;
      if (!(bound[k] < bound_limit)) return;
      const double d2 = triangle_distance2(records[record[k]], x);
      if (d2 < best2) set_best(record[k], d2);
      --count, bound[k] = bound[count], record[k] = record[count];
    }
  }
};

}  // namespace

void ProxySignedDistance::Impl::prefetch_leaf(uint32_t code) const {
  const uint32_t first = (code & ~kLeafBit) >> 3;
  _mm_prefetch(reinterpret_cast<const char*>(&leaf_bounds[first / 4]), _MM_HINT_T0);
  _mm_prefetch(reinterpret_cast<const char*>(&leaf_bounds[first / 4]) + 64, _MM_HINT_T0);
  // And its triangle records: strokes keep reaching new triangles at their front, whose
  // records are not in cache (the loads of records were the hottest instructions).
  const char* leaf_records = reinterpret_cast<const char*>(&records[first]);
  for (int line = 0; line < int((code & 7u) * sizeof(TriangleRecord) / 64); ++line)
    _mm_prefetch(leaf_records + 64 * line, _MM_HINT_T0);
}

uint32_t ProxySignedDistance::Impl::traverse(ClosestSearch& search) const {
  uint32_t stack_code[128];
  float stack_d2[128];
  int top = 0;
  stack_code[top] = 0, stack_d2[top] = 0.0f, ++top;
  while (top > 0) {
    --top;
    if (stack_d2[top] >= search.limit) continue;
    const uint32_t code = stack_code[top];
    if (code & kLeafBit) {
      search.test_leaf((code & ~kLeafBit) >> 3);
      continue;
    }
    const BvhNode& node = nodes[code];
    const __m128 d2 = search.box_distance2(node.lower[0], node.lower[1], node.lower[2],
                                           node.upper[0], node.upper[1], node.upper[2]);
    alignas(16) float child_d2[4];
    _mm_store_ps(child_d2, d2);
    int mask = _mm_movemask_ps(_mm_cmplt_ps(d2, _mm_set1_ps(search.limit)));
    // Push the children that may hold a closer triangle, farthest first (popped last).
    const int first_push = top;
    while (mask) {
      const int i = __builtin_ctz(unsigned(mask));
      mask &= mask - 1;
      int slot = top++;
      while (slot > first_push && stack_d2[slot - 1] < child_d2[i]) {
        stack_d2[slot] = stack_d2[slot - 1], stack_code[slot] = stack_code[slot - 1];
        --slot;
      }
      stack_d2[slot] = child_d2[i], stack_code[slot] = node.child[i];
      // Start loading what the child will read while the nearer ones are visited.
      const uint32_t child = node.child[i];
      if (child & kLeafBit) {
        prefetch_leaf(child);
      } else {
        _mm_prefetch(reinterpret_cast<const char*>(&nodes[child]), _MM_HINT_T0);
        _mm_prefetch(reinterpret_cast<const char*>(&nodes[child]) + 64, _MM_HINT_T0);
      }
    }
  }
  return search.best;
}

bool ProxySignedDistance::Impl::gather_leaves(const Vec3& c, double radius, QueryCache& cache) const {
  const Vec3 local = c - centre;
  const __m128 px = _mm_set1_ps(float(local.x)), py = _mm_set1_ps(float(local.y)),
               pz = _mm_set1_ps(float(local.z)), zero = _mm_setzero_ps();
  // Every leaf whose (padded, outward-rounded) box is within radius is kept: slack for the
  // point's rounding to single precision and the arithmetic below.
  const double reach = radius * (1.0 + 1e-5) + 1e-6 * (glm::length(local) + diagonal);
  const __m128 limit = _mm_set1_ps(float(reach * reach * (1.0 + 1e-5)));
  int count = 0;
  uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const BvhNode& node = nodes[stack[--top]];
    const __m128 dx = _mm_max_ps(_mm_max_ps(_mm_sub_ps(_mm_load_ps(node.lower[0]), px),
                                            _mm_sub_ps(px, _mm_load_ps(node.upper[0]))), zero);
    const __m128 dy = _mm_max_ps(_mm_max_ps(_mm_sub_ps(_mm_load_ps(node.lower[1]), py),
                                            _mm_sub_ps(py, _mm_load_ps(node.upper[1]))), zero);
    const __m128 dz = _mm_max_ps(_mm_max_ps(_mm_sub_ps(_mm_load_ps(node.lower[2]), pz),
                                            _mm_sub_ps(pz, _mm_load_ps(node.upper[2]))), zero);
    const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
    int mask = _mm_movemask_ps(_mm_cmple_ps(d2, limit));
    while (mask) {
      const int i = __builtin_ctz(unsigned(mask));
      mask &= mask - 1;
      const uint32_t child = node.child[i];
      if (!(child & kLeafBit)) {
        _mm_prefetch(reinterpret_cast<const char*>(&nodes[child]), _MM_HINT_T0);
        _mm_prefetch(reinterpret_cast<const char*>(&nodes[child]) + 64, _MM_HINT_T0);
        stack[top++] = child;
        continue;
      }
      if (count == kCachedLeafCapacity) return false;
      prefetch_leaf(child);
      for (int axis = 0; axis < 3; ++axis)
        cache.lower[axis][count] = node.lower[axis][i], cache.upper[axis][count] = node.upper[axis][i];
      cache.code[count++] = child;
    }
  }
  cache.leaf_count = count;
  for (int k = count; k % 4; ++k) {  // empty boxes never pass
    for (int axis = 0; axis < 3; ++axis)
      cache.lower[axis][k] = std::numeric_limits<float>::infinity(),
      cache.upper[axis][k] = -std::numeric_limits<float>::infinity();
    cache.code[k] = kLeafBit;
  }
  cache.centre = c;
  cache.radius = radius;
  return true;
}

uint32_t ProxySignedDistance::Impl::closest_record(const Vec3& x, double& best2) const {
  QueryCache& cache = t_cache;
  if (cache.owner != owner) {
    cache.owner = owner;
    cache.record = 0;
    cache.leaf_count = -1;
    cache.previous = x;
  }
  // Upper bound from the previous query's triangle.
  ClosestSearch search(records, leaf_bounds, x, centre, diagonal, cache.record);
  const double bound = search.best_distance;
  // |x - centre| + bound <= radius, squared.
  bool local = cache.leaf_count >= 0 && bound <= cache.radius &&
               length2(x - cache.centre) <= (cache.radius - bound) * (cache.radius - bound);
  if (!local) {
    // Gather a new set around a point ahead along the last step, reaching a few steps beyond
    // the current query's bound; only for steps short against the leaves.
    const Vec3 step = x - cache.previous;
    const double step_length = glm::length(step);
    cache.leaf_count = -1;
    if (step_length > 0.0 && step_length < cache_step_limit) {
      const Vec3 c = x + kCacheLeadSteps * step;
      const double radius = kCacheLeadSteps * step_length + bound + kCacheMarginSteps * step_length;
      local = gather_leaves(c, radius, cache);
    }
  }
  cache.previous = x;
  if (local) {
    // The leaves whose boxes are nearer than the bound, all at once, then their triangles.
    const __m128 limit = _mm_set1_ps(search.limit);
    uint64_t leaves[kCachedLeafCapacity / 64] = {};
    for (int g = 0; g < cache.leaf_count; g += 4) {
      const __m128 d2 = search.box_distance2(&cache.lower[0][g], &cache.lower[1][g], &cache.lower[2][g],
                                             &cache.upper[0][g], &cache.upper[1][g], &cache.upper[2][g]);
      leaves[g / 64] |= uint64_t(_mm_movemask_ps(_mm_cmplt_ps(d2, limit))) << (g % 64);
    }
    float bound[4 * kCachedLeafCapacity];
    uint32_t record[4 * kCachedLeafCapacity];
    int count = 0;
    for (int w = 0; w < (cache.leaf_count + 63) / 64; ++w)
      while (leaves[w]) {
        const int i = 64 * w + __builtin_ctzll(leaves[w]);
        leaves[w] &= leaves[w] - 1;
        search.collect_leaf((cache.code[i] & ~kLeafBit) >> 3, bound, record, count);
      }
    search.test_collected(bound, record, count);
  } else {
    traverse(search);
  }
  cache.record = search.best;
  best2 = search.best2;
  return search.best;
}

uint32_t ProxySignedDistance::Impl::closest_record_embree(const Vec3& x, double& best2) const {
  EmbreeQueryState state{&records, &record_of_triangle, x, 0.0, 0u};
  state.best = t_cache.owner == owner ? t_cache.record : 0u;
  state.best2 = triangle_distance2(records[state.best], x);
  RTCPointQuery query;
  query.x = float(x.x), query.y = float(x.y), query.z = float(x.z), query.time = 0.0f;
  query.radius = round_up(std::sqrt(state.best2) * (1.0 + 1e-6));
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(scene, &query, &context, nullptr, &state);
  if (t_cache.owner != owner) t_cache.owner = owner, t_cache.leaf_count = -1;
  t_cache.record = state.best;
  best2 = state.best2;
  return state.best;
}

double ProxySignedDistance::Impl::winding_number(const Vec3& x) const {
  double omega = 0.0;  // Σ solid angles
  uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const uint32_t ni = stack[--top];
    const BvhNode& node = nodes[ni];
    for (int i = 0; i < 4; ++i) {
      const uint32_t code = node.child[i];
      if (code == kLeafBit) continue;  // empty slot
      const ClusterDipole& d = dipoles[4 * size_t(ni) + size_t(i)];
      const Vec3 to_cluster = d.centroid - x;
      const double r = glm::length(to_cluster);
      if (r > kWindingFarRatio * d.radius) {
        // Dipole term: the solid angle of a small oriented patch, A n · (c - x) / |c - x|³.
        omega += glm::dot(d.area_normal, to_cluster) / (r * r * r);
      } else if (code & kLeafBit) {
        const uint32_t first = (code & ~kLeafBit) >> 3, count = code & 7u;
        for (uint32_t k = first; k < first + count; ++k) {
          const TriangleRecord& t = records[k];
          if (t.flags & kDegenerate) continue;
          const Vec3 a = t.a - x;
          omega += orientation * solid_angle(a, a + t.ab, a + t.ac);
        }
      } else {
        stack[top++] = code;
      }
    }
  }
  return omega / (4.0 * kPi);
}

Vec3 ProxySignedDistance::Impl::feature_normal(const TriangleRecord& r, int feature) const {
  const size_t t = size_t(r.triangle);
  Vec3 n;
  if (feature == kFace) n = face_normals[t];
  else if (feature <= kEdgeCA) n = edge_normals[size_t(mesh.triangle_edges()[3 * t + size_t(feature - kEdgeAB)])];
  else n = vertex_normals[size_t(mesh.triangles()[t][size_t(feature - kVertexA)])];
  // A zero pseudonormal (only next to zero-area triangles): the face's own normal.
  return length2(n) > 0.0 ? n : face_normals[t];
}

void ProxySignedDistance::Impl::tabulate_record_normals() {
  record_normals.resize(records.size());
  for (size_t i = 0; i < records.size(); ++i)
    for (int feature = kFace; feature <= kVertexC; ++feature)
      record_normals[i][size_t(feature)] = feature_normal(records[i], feature);
}

uint32_t ProxySignedDistance::Impl::closest(const Vec3& x) const {
  double best2 = 0.0;
  return method == ClosestPointMethod::Bvh ? closest_record(x, best2) : closest_record_embree(x, best2);
}

ClosestPoint ProxySignedDistance::Impl::closest_point(const Vec3& x) const {
  const uint32_t record = closest(x);
  const TriangleRecord& r = records[record];
  const TriangleHit hit = closest_on_triangle(r, x);
  ClosestPoint out;
  out.point = hit.point;
  out.distance = glm::length(x - hit.point);
  out.triangle = r.triangle;
  out.feature = hit.feature == kFace     ? TriangleFeature::Face
                : hit.feature <= kEdgeCA ? TriangleFeature::Edge
                                         : TriangleFeature::Vertex;
  out.pseudonormal = record_normals[record][size_t(hit.feature)];
  return out;
}

ProxySignedDistance::ProxySignedDistance(const ProxyMesh& mesh, ClosestPointMethod method)
    : impl_(std::make_unique<Impl>(mesh, method)) {
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw std::runtime_error("Embree could not create a device");
  impl_->compute_normals();
  impl_->build_hierarchy();
  impl_->tabulate_record_normals();
  if (method == ClosestPointMethod::EmbreePointQuery) impl_->build_embree_scene();
}

ProxySignedDistance::~ProxySignedDistance() = default;

FieldSample ProxySignedDistance::sample(const Vec3& x) const {
  const Impl& m = *impl_;
  const uint32_t record = m.closest(x);
  const TriangleRecord& r = m.records[record];
  const TriangleHit hit = closest_on_triangle(r, x);
  const Vec3 offset = x - hit.point;
  const double distance = glm::length(offset);
  // A face's pseudonormal is its normal, in the record just read (zero only when degenerate).
  const Vec3& normal = hit.feature == kFace && !(r.flags & kDegenerate) ? r.unit_normal
                                                                        : m.record_normals[record][size_t(hit.feature)];
  const bool unreliable =
      m.winding_sign || (r.flags & (1u << (kUnreliableSignShift + unsigned(hit.feature))));
  double sign = 1.0;
  if (distance > 0.0) {
    if (unreliable) sign = m.winding_number(x) >= 0.5 ? -1.0 : 1.0;
    else sign = glm::dot(offset, normal) >= 0.0 ? 1.0 : -1.0;  // sign((x - c) · n)
  }
  FieldSample out;
  out.value = sign * distance;
  // §3.3.4: on or very near M the direction to c is unreliable; use the pseudonormal.
  out.gradient = distance < m.gradient_delta ? normal : (sign / distance) * offset;
  return out;
}

void ProxySignedDistance::sample_many(const Vec3* points, size_t count, FieldSample* out) const {
  tbb::parallel_for(tbb::blocked_range<size_t>(0, count, 512), [&](const tbb::blocked_range<size_t>& range) {
    for (size_t i = range.begin(); i != range.end(); ++i) out[i] = sample(points[i]);
  });
}

ClosestPoint ProxySignedDistance::closest_point(const Vec3& x) const { return impl_->closest_point(x); }
double ProxySignedDistance::winding_number(const Vec3& x) const { return impl_->winding_number(x); }
bool ProxySignedDistance::sign_from_winding_number() const { return impl_->winding_sign; }
double ProxySignedDistance::gradient_switch_distance() const { return impl_->gradient_delta; }
const ProxyMesh& ProxySignedDistance::mesh() const { return impl_->mesh; }
const std::vector<Vec3>& ProxySignedDistance::vertex_normals() const { return impl_->vertex_normals; }

}  // namespace impasto
