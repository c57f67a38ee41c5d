#include "motion/bilinear_patch.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace impasto {

PatchRay::PatchRay(const Vec3& o, const Vec3& d)
    : origin(o), direction(d), length2(glm::dot(d, d)), u1(0.0), u2(0.0) {
  if (!(length2 > 0.0)) return;
  const Vec3 w = d / std::sqrt(length2);
  const Vec3 helper = std::abs(w.x) < 0.6 ? Vec3(1, 0, 0)
                      : std::abs(w.y) < 0.6 ? Vec3(0, 1, 0)
                                            : Vec3(0, 0, 1);
  u1 = glm::normalize(glm::cross(w, helper));
  u2 = glm::cross(w, u1);
}

int intersect_bilinear_patch(const BilinearPatch& patch, const Vec3& origin,
                             const Vec3& direction, double t_min, double t_max,
                             PatchHit hits[2]) {
  return intersect_bilinear_patch(patch, PatchRay(origin, direction), t_min, t_max, hits);
}

void PatchRayLanes::set(int lane, const PatchRay& ray, double t_min_, double t_max_) {
  ox[lane] = ray.origin.x, oy[lane] = ray.origin.y, oz[lane] = ray.origin.z;
  dx[lane] = ray.direction.x, dy[lane] = ray.direction.y, dz[lane] = ray.direction.z;
  u1x[lane] = ray.u1.x, u1y[lane] = ray.u1.y, u1z[lane] = ray.u1.z;
  u2x[lane] = ray.u2.x, u2y[lane] = ray.u2.y, u2z[lane] = ray.u2.z;
  length2[lane] = ray.length2, t_min[lane] = t_min_, t_max[lane] = t_max_;
}

int intersect_bilinear_patch(const BilinearPatch& patch, const PatchRay& ray, double t_min,
                             double t_max, PatchHit hits[2]) {
  PatchRayLanes rays;
  for (int lane = 0; lane < kPatchLanes; ++lane) rays.set(lane, ray, t_min, t_max);
  PatchLaneHits found;
  if (!intersect_bilinear_patch_lanes(patch, rays, 0, 1, found)) return 0;
  for (int k = 0; k < found.count[0]; ++k)
    hits[k] = {found.distance[k][0], found.r[k][0], found.s[k][0]};
  return found.count[0];
}

namespace {
// The doubles of one SIMD register of the CPU built for (IMPASTO_CPU): the lanes are tested in
// groups of that many.
#if defined(__AVX512F__)
constexpr int kSimdDoubles = 8;
#elif defined(__AVX__)
constexpr int kSimdDoubles = 4;
#else
constexpr int kSimdDoubles = 2;
#endif
static_assert(kPatchLanes % kSimdDoubles == 0);
// A group of lanes as one SIMD value (GCC vector extensions: arithmetic and comparisons act
// lane by lane, each exactly as on a scalar), and a mask of lanes (-1 = set, 0 = clear), as
// comparisons give it.
using Lanes = double __attribute__((vector_size(kSimdDoubles * sizeof(double))));
using LaneMask = int64_t __attribute__((vector_size(kSimdDoubles * sizeof(int64_t))));
constexpr int64_t kSignBit = int64_t(1) << 63;

[[gnu::always_inline]] inline Lanes load(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store(double* p, Lanes v) { std::memcpy(p, &v, sizeof v); }
// No lane of the mask is set; the square root lane by lane (GCC's vector extensions have none):
// one instruction each on x86, else lane after lane.
#if defined(__AVX512F__)
[[gnu::always_inline]] inline bool none(LaneMask m) {
  return _mm512_test_epi64_mask(__m512i(m), __m512i(m)) == 0;
}
// (Masked: _mm512_sqrt_pd starts from an undefined vector, which GCC 12 warns is uninitialized.)
[[gnu::always_inline]] inline Lanes sqrt(Lanes x) { return _mm512_maskz_sqrt_pd(0xff, x); }
#elif defined(__AVX__)
[[gnu::always_inline]] inline bool none(LaneMask m) {
  return _mm256_testz_si256(__m256i(m), __m256i(m)) != 0;
}
[[gnu::always_inline]] inline Lanes sqrt(Lanes x) { return _mm256_sqrt_pd(x); }
#elif defined(__SSE2__)
[[gnu::always_inline]] inline bool none(LaneMask m) { return _mm_movemask_pd(__m128d(m)) == 0; }
[[gnu::always_inline]] inline Lanes sqrt(Lanes x) { return _mm_sqrt_pd(x); }
#else
[[gnu::always_inline]] inline bool none(LaneMask m) {
  int64_t any = 0;
  for (int l = 0; l < kSimdDoubles; ++l) any |= m[l];
  return any == 0;
}
[[gnu::always_inline]] inline Lanes sqrt(Lanes x) {
  for (int l = 0; l < kSimdDoubles; ++l) x[l] = std::sqrt(x[l]);
  return x;
}
#endif
// std::abs, std::copysign, std::max and std::clamp lane by lane.
[[gnu::always_inline]] inline Lanes abs(Lanes x) { return Lanes(LaneMask(x) & ~kSignBit); }
[[gnu::always_inline]] inline Lanes copysign(Lanes x, Lanes sign) {
  return Lanes((LaneMask(x) & ~kSignBit) | (LaneMask(sign) & kSignBit));
}
[[gnu::always_inline]] inline Lanes max(Lanes a, Lanes b) { return a < b ? b : a; }
[[gnu::always_inline]] inline Lanes clamp01(Lanes x) {
  return x < 0.0 ? 0.0 : (1.0 < x ? 1.0 : x);
}
// intersect_bilinear_patch_lanes on the lanes [first, first + kSimdDoubles): whether one of
// them has a hit; their hits.count is set either way.
[[gnu::always_inline]] inline bool intersect_lane_group(const BilinearPatch& patch,
                                                        const PatchRayLanes& ray, int first,
                                                        PatchLaneHits& hits) {
  const Lanes ox = load(ray.ox + first), oy = load(ray.oy + first), oz = load(ray.oz + first);
  // Project onto the plane orthogonal to each ray through its origin: the ray becomes the
  // point 0, and the patch a 2-D bilinear map q(r, s) = A + r B + s C + r s D that must vanish.
  // Corners in the order p00, p01, p10, p11.
  Lanes qx[4], qy[4];
  {
    const Lanes u1x = load(ray.u1x + first), u1y = load(ray.u1y + first),
                u1z = load(ray.u1z + first);
    const Lanes u2x = load(ray.u2x + first), u2y = load(ray.u2y + first),
                u2z = load(ray.u2z + first);
    const Vec3* const corners[4] = {&patch.p00, &patch.p01, &patch.p10, &patch.p11};
    for (int k = 0; k < 4; ++k) {
      const Lanes ex = corners[k]->x - ox, ey = corners[k]->y - oy, ez = corners[k]->z - oz;
      qx[k] = ex * u1x + ey * u1y + ez * u1z;
      qy[k] = ex * u2x + ey * u2y + ez * u2z;
    }
  }
  // The patch lies in the convex hull of its corners: no hit if 0 is outside their box, or
  // outside their box in the frame turned by 45 degrees (x + y, x - y), which is tighter for
  // the thin diagonal patches of edges moving across their own direction.
  const auto one_side = [](const Lanes v[4]) {
    return ((v[0] > 0.0) & (v[1] > 0.0) & (v[2] > 0.0) & (v[3] > 0.0)) |
           ((v[0] < 0.0) & (v[1] < 0.0) & (v[2] < 0.0) & (v[3] < 0.0));
  };
  const Lanes sum[4] = {qx[0] + qy[0], qx[1] + qy[1], qx[2] + qy[2], qx[3] + qy[3]};
  const Lanes difference[4] = {qx[0] - qy[0], qx[1] - qy[1], qx[2] - qy[2], qx[3] - qy[3]};
  const LaneMask alive = ~(one_side(qx) | one_side(qy) | one_side(sum) | one_side(difference)) &
                         (load(ray.length2 + first) > 0.0);  // a zero direction hits nothing
  if (none(alive)) {
    std::fill(hits.count + first, hits.count + first + kSimdDoubles, 0);
    return false;
  }
  const Lanes Ax = qx[0], Ay = qy[0];
  const Lanes Bx = qx[2] - qx[0], By = qy[2] - qy[0];
  const Lanes Cx = qx[1] - qx[0], Cy = qy[1] - qy[0];
  const Lanes Dx = qx[3] - qx[2] - qx[1] + qx[0], Dy = qy[3] - qy[2] - qy[1] + qy[0];
  // For fixed s the map is affine in r: (A + s C) + r (B + s D) = 0 has a solution iff the two
  // vectors are parallel: (A + s C) x (B + s D) = 0, a quadratic a s^2 + b s + c = 0.
  const Lanes a = Cx * Dy - Cy * Dx;
  const Lanes b = (Ax * Dy - Ay * Dx) + (Cx * By - Cy * Bx);
  const Lanes c = Ax * By - Ay * Bx;
  // 1e-15 times the squared size of the projected patch (no square roots needed).
  const Lanes tiny = 1e-15 * max(max(Ax * Ax + Ay * Ay, Bx * Bx + By * By),
                                 max(Cx * Cx + Cy * Cy, Dx * Dx + Dy * Dy));
  // A linear equation when a vanishes (no root when b does too: no area seen from the ray);
  // else the numerically stable pair of roots, real when the discriminant is not negative.
  const LaneMask linear = abs(a) <= tiny;
  const Lanes discriminant = b * b - 4 * a * c;
  const Lanes q = -0.5 * (b + copysign(sqrt(max(discriminant, Lanes{} + 0.0)), b));
  const Lanes roots[2] = {linear ? -c / b : q / a, c / q};
  const LaneMask real[2] = {linear ? ~(abs(b) <= tiny) : ~(discriminant < 0.0),
                            ~linear & ~(discriminant < 0.0) & (q != 0.0)};
  const Lanes dx = load(ray.dx + first), dy = load(ray.dy + first), dz = load(ray.dz + first);
  const Lanes t_min = load(ray.t_min + first), t_max = load(ray.t_max + first),
              length2 = load(ray.length2 + first);
  Lanes distance[2], r_of[2], s_of[2];
  LaneMask valid[2];
  for (int k = 0; k < 2; ++k) {
    const Lanes s = roots[k];
    const double eps = 1e-12;
    const Lanes base_x = Ax + s * Cx, base_y = Ay + s * Cy;
    const Lanes slope_x = Bx + s * Dx, slope_y = By + s * Dy;
    // r from the better-conditioned component of base + r slope = 0.
    const LaneMask use_x = abs(slope_x) >= abs(slope_y);
    const Lanes numerator = use_x ? base_x : base_y, denominator = use_x ? slope_x : slope_y;
    const Lanes r = -numerator / denominator;
    const Lanes rc = clamp01(r), sc = clamp01(s);
    // The patch point P(rc, sc) (BilinearPatch::at), and its ray parameter.
    const Lanes w00 = (1 - rc) * (1 - sc), w01 = (1 - rc) * sc, w10 = rc * (1 - sc), w11 = rc * sc;
    const Lanes px = w00 * patch.p00.x + w01 * patch.p01.x + w10 * patch.p10.x + w11 * patch.p11.x;
    const Lanes py = w00 * patch.p00.y + w01 * patch.p01.y + w10 * patch.p10.y + w11 * patch.p11.y;
    const Lanes pz = w00 * patch.p00.z + w01 * patch.p01.z + w10 * patch.p10.z + w11 * patch.p11.z;
    distance[k] = ((px - ox) * dx + (py - oy) * dy + (pz - oz) * dz) / length2;
    r_of[k] = rc, s_of[k] = sc;
    valid[k] = alive & real[k] & (s >= -eps) & (s <= 1 + eps) & (denominator != 0.0) &
               (r >= -eps) & (r <= 1 + eps) & (distance[k] > t_min) & (distance[k] < t_max);
  }
  if (none(valid[0] | valid[1])) {
    std::fill(hits.count + first, hits.count + first + kSimdDoubles, 0);
    return false;
  }
  // The valid roots, nearest first.
  const LaneMask swap = valid[0] & valid[1] & (distance[1] < distance[0]);
  const LaneMask second_first = ~valid[0] | swap;
  store(hits.distance[0] + first, second_first ? distance[1] : distance[0]);
  store(hits.r[0] + first, second_first ? r_of[1] : r_of[0]);
  store(hits.s[0] + first, second_first ? s_of[1] : s_of[0]);
  store(hits.distance[1] + first, swap ? distance[0] : distance[1]);
  store(hits.r[1] + first, swap ? r_of[0] : r_of[1]);
  store(hits.s[1] + first, swap ? s_of[0] : s_of[1]);
  for (int l = 0; l < kSimdDoubles; ++l)
    hits.count[first + l] = int(valid[0][l] != 0) + int(valid[1][l] != 0);
  return true;
}

}  // namespace

bool intersect_bilinear_patch_lanes(const BilinearPatch& patch, const PatchRayLanes& rays,
                                    int first_lane, int end_lane, PatchLaneHits& hits) {
  bool any_hit = false;
  for (int group = first_lane - first_lane % kSimdDoubles; group < end_lane; group += kSimdDoubles)
    any_hit |= intersect_lane_group(patch, rays, group, hits);
  return any_hit;
}

}  // namespace impasto
