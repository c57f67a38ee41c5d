#pragma once
// The sculpted canvas of thesis §3.4: the proxy's signed distance minus the contributions of
// sculpt strokes,
//   f(x)  = f_proxy(x) - Σ_j K_j(x) C(r_j(x), R_j)                          (Eq. 3.8)
//   C(r, R) = 2 r³/R³ - 3 r²/R² + 1 for r < R, 0 otherwise    (Wyvill et al. 1986)
// with r_j the distance from x to sculpt stroke j's polyline and K_j(x) the stroke's
// magnitudes K_{j,i} interpolated linearly to the closest point of the polyline. When a
// stroke is added, each of its points p_i gets
//   K_{j,i} = s_j |f(p_i + s_j d_j R_j n_i)| / C(d_j R_j, R_j),   n_i = ∇f(p_i) / |∇f(p_i)|,
// from the field as it is before the stroke (earlier sculpt strokes included), s_j = +1
// outward, -1 inward: the zero level set then passes near p_i + s_j d_j R_j n_i whatever the
// earlier strokes did. ∇f = ∇f_proxy - Σ_j (K_j ∇C + C ∇K_j), with
// ∇C = (6 r²/R³ - 6 r/R²) ∇r (§3.4.1; ∇K_j, which the thesis leaves out, makes ∇f the exact
// derivative of f).
#include "canvas/canvas_field.h"
#include "canvas/proxy_distance.h"

#include <memory>
#include <vector>

namespace impasto {

// C(r, R) of §3.4 (1 at r = 0, 0 for r >= R, C' = 0 at both ends). r >= 0, R > 0.
double wyvill_contribution(double r, double radius);
// dC/dr = 6 r²/R³ - 6 r/R² for r < R, 0 otherwise.
double wyvill_contribution_derivative(double r, double radius);

struct SculptStroke {
  std::vector<Vec3> points;  // p_i: the embedded sculpt stroke, world space, >= 1 point
  double radius = 0.1;       // R_j: radius of influence, scene units, > 0
  double strength = 0.5;     // d_j in [0, 1): the surface moves by about d_j R_j
  bool outward = true;       // s_j = +1 (outward protrusion) or -1 (inward)
};

class SculptedCanvas final : public CanvasField {
 public:
  // The unsculpted canvas f = f_proxy.
  explicit SculptedCanvas(std::shared_ptr<const ProxySignedDistance> proxy);

  // Adds sculpt stroke j: computes its K_{j,i} from the current field (see above). Throws
  // std::invalid_argument for no points, non-finite points, R <= 0 or d outside [0, 1).
  void add_sculpt_stroke(const SculptStroke& stroke);
  // Removes every sculpt stroke.
  void clear() { strokes_.clear(); }

  int sculpt_stroke_count() const { return int(strokes_.size()); }
  // K_{j,i} of sculpt stroke j, one per point.
  const std::vector<double>& magnitudes(int stroke) const { return strokes_[size_t(stroke)].magnitude; }

  // f and ∇f of Eq. 3.8 at x. Thread-safe.
  FieldSample sample(const Vec3& x) const override;
  // 1 + Σ_j (max_i |K_{j,i}| · 3 / (2 R_j) + max over segments of |K_{j,i+1} - K_{j,i}| /
  // segment length): Hart's bound of §3.4.1, plus the slope of the interpolated K_j. (Where
  // the polyline bends, the closest point jumps across the bend's bisector and K_j with it;
  // the bound ignores that jump, which is small when neighbouring K_{j,i} are alike.)
  double lipschitz_bound() const override;
  // §3.4.1: outside every stroke's region of influence, f = f_proxy (1-Lipschitz) up to the
  // nearest region, so the level set is at least min(|f - l|, distance to that region) away;
  // the larger of that and |f - l| / L. Inside a region, |f - l| / L.
  double level_set_clearance(const Vec3& x, double value, double level) const override;

  const ProxySignedDistance& proxy() const { return *proxy_; }

  // The display copy of §3.4.1: the proxy's vertices, those within reach of a sculpt stroke
  // moved along their angle-weighted normal onto the zero level set of f (sphere tracing,
  // then Newton steps, to `tolerance` scene units). One position per proxy vertex; vertices
  // whose line along the normal finds no zero stay where they are.
  std::vector<Vec3> display_vertices(double tolerance = 1e-7) const;

 private:
  struct Stroke {
    std::vector<Vec3> points;
    std::vector<double> magnitude;  // K_{j,i}
    double radius = 0.0;
    Vec3 lower{0.0}, upper{0.0};   // bounding box of the points, grown by R
    double lipschitz = 0.0;        // this stroke's share of the bound
  };
  // Σ_j K_j C_j and its gradient at x; whether any stroke reaches x.
  bool contribution(const Vec3& x, double& value, Vec3& gradient) const;

  std::shared_ptr<const ProxySignedDistance> proxy_;
  std::vector<Stroke> strokes_;
};

}  // namespace impasto
