#pragma once
// The embedding tools of thesis §3.3.3: a stroke painted in 2D gets depths along its view rays
// by minimising the objective of §3.3.1 (embedding_objective.h) with L-BFGS (LBFGSpp), from
// the initialisation of §3.3.5, after the refinement of §3.3.6 (level set tool).
//
//   level set: w_level = 1, w_angle = 0.1, w_length = 0 on every point, level l (plus an
//              optional random offset per stroke or per point)
//   hair:      end points on l_start / l_end (w_level = 1), inner points w_level = 0,
//              w_angle = 1, w_length = 0.05, a fixed point prepended along -∇f at p_1
//   feather:   the same, the prepended point tangential to the level set at p_1, in the
//              tangent direction with the largest angle to p_1 -> p_N
//
// Every output point lies on the view ray of its 2D position, so it projects back to where it
// was painted in the painting camera.
#include "base/camera.h"
#include "canvas/canvas_field.h"
#include "embedding/stroke_refinement.h"

#include <cstdint>
#include <vector>

namespace impasto {

// A stroke as painted: frame pixels of the painting camera (Camera::project's convention,
// origin at the bottom-left), pen pressure, painted width.
struct PaintedStroke {
  std::vector<Vec2> pixel;      // p-hat_i, at least one
  std::vector<double> pressure; // in [0, 1], one per pixel, or empty for all 1
  double width_px = 10.0;       // rho, the painted screen width in pixels (> 0)
};

// An embedded stroke in the per-point form of core/stroke/strokes.h.
struct EmbeddedStroke {
  std::vector<Vec3> position;          // p_i, world space
  std::vector<double> world_radius;    // r_i = (width_px / 2) / pixels-per-unit at p_i's depth
  std::vector<double> pressure;        // painted, interpolated for refined points
  std::vector<Vec2> reference_screen;  // the 2D position p_i was embedded from, pixels
  std::vector<double> ray_parameter;   // t_i, distance along the view ray
};

struct EmbeddingStats {
  long field_queries = 0;    // sample() calls: tracing, refinement and optimisation
  // The part of field_queries made by each phase: sphere tracing the painted points (and the
  // cross-level tools' prepended point), refinement (tracing the inserted points and
  // converging inner-silhouette bridges), and the solve.
  long trace_queries = 0;
  long refinement_queries = 0;
  long solve_queries = 0;
  int solver_iterations = 0; // L-BFGS iterations, summed over the output strokes
  long objective_evaluations = 0;  // E and ∇E evaluations of those iterations' line searches
};

struct EmbeddingResult {
  std::vector<EmbeddedStroke> strokes;  // one, or more where inner silhouettes cut the stroke
  EmbeddingStats stats;
};

// L-BFGS (LBFGSpp, strong Wolfe line search) over the free depths, expressed in a
// hierarchical hat-function basis along the stroke: the same minimiser as in plain depths,
// reached in about a third of the iterations (the angle term is badly conditioned in t).
struct SolverSettings {
  int max_iterations = 60;  // L-BFGS iterations (per round of the level set tool's solve, at most 30)
  // Stop when |∇E| <= gradient_tolerance * sqrt(n) * (mean initial t): scaled by the stroke's
  // distance so that a scene modelled in centimetres converges like one in metres (the level
  // term's gradient is 2 (f - l) (∇f . d), so this bounds |f - l| near 1e-7 of the distance).
  double gradient_tolerance = 1e-7;
  // Or when E / (mean t)^2 decreased by less than this (relative to max(1, E / (mean t)^2))
  // over 3 iterations.
  double relative_decrease = 1e-8;
};

enum class LevelOffsetMode { None, PerStroke, PerPoint };

struct LevelSetTool {
  double level = 0.0;          // l, field units
  double level_weight = 1.0;   // w_level
  double angle_weight = 0.1;   // w_angle
  double length_weight = 0.0;  // w_length
  // Fuzzy embedding (§3.3.3): the target level moves by offset_amplitude * u, u uniform in
  // [-1, 1), drawn from `seed` once per stroke or once per output point (deterministic).
  LevelOffsetMode offset_mode = LevelOffsetMode::None;
  double offset_amplitude = 0.0;
  uint64_t seed = 0;
  // Where part of a stroke is off the silhouette, only the points off it and the points
  // within `silhouette_margin` points of them are solved for; the others keep their traced
  // depth, where E_level is already 0 and the angle term's pull is negligible (they are the
  // bulk of the field queries of a full solve, and its slow convergence is off the silhouette).
  // A piece entirely inside the silhouette therefore keeps its traced depths: the direct
  // projection that E_level alone gives there (§3.3.3; the angle term is for silhouette
  // crossings). Solved, the angle term pulled short hand-jittered dabs off the level, by up to
  // 1e-2 on the painted head (unit size) and on 40 % of its skin points by more than 2e-3.
  // Negative: always solve for every point. Per-point offsets always solve for every point.
  int silhouette_margin = 12;
  // The relative-decrease stop of `solver` for a piece with a run of 8 or more points off the
  // silhouette (when larger than solver.relative_decrease), in each round of the sampled solve
  // (see below). There E_level keeps the irreducible residuals (f - l)² of the points' closest
  // approaches and the angle term is quartic near straight: E is flat, and beyond about 1e-6
  // the iterations only straighten the curve by a degree or so. (1e-5, enough when every
  // iteration saw the field, stops each round after a few iterations: on a 30k-triangle
  // proxy the strokes kept corners of up to 19° where the field's facets meet.)
  double off_silhouette_relative_decrease = 1e-6;
  // The solve samples the field only where the points move to (ray_field_model.h): rounds of
  // L-BFGS on a model of f along each ray, each round followed by a field query per point that
  // moved (points already within 2e-5 of the mean depth of a sample need none; 1e-2 off the
  // silhouette), at most 8 rounds; the rounds stop early once a round's L-BFGS converged
  // within its step bound and the model predicted f at every new sample within 2e-5 of the
  // mean depth. The painted points' rays are traced together
  // (trace_rays_to_level), inserted points next to their neighbours (trace_to_level_near).
  bool refine = true;
  RefinementSettings refinement;
  TraceSettings trace;
  SolverSettings solver;
};

struct CrossLevelTool {
  double level_start = 0.0;       // l_start, where p_1 lies
  double level_end = 0.1;         // l_end, where p_N lies
  double end_level_weight = 1.0;  // w_level of the end points (inner points: 0)
  double angle_weight = 1.0;
  double length_weight = 0.05;
  // An end point whose ray reaches its level is held there (the text's "constrained to lie on
  // these prescribed levels"); otherwise it is free, pulled by w_level from the closest
  // approximation. false: both ends always free with weight end_level_weight.
  bool pin_reached_ends = true;
  TraceSettings trace;
  SolverSettings solver;
};

// The three tools. Each validates its input and throws std::invalid_argument naming the
// problem (no points, non-finite pixel or pressure, pressure outside [0, 1], non-positive
// width, non-finite level, negative weight). Consecutive pixels closer than 1e-6 px are merged
// (a zero-length stroke becomes a single point). Strokes entirely off the silhouette get the
// depths of fill_missed_depths and stay finite. Depths are clamped to the camera's clipping
// range after the solve. Each call is independent: calls on several threads are safe when the
// field's sample() is.
EmbeddingResult embed_level_set(const CanvasField& field, const Camera& camera,
                                const PaintedStroke& stroke, const LevelSetTool& tool);
EmbeddingResult embed_hair(const CanvasField& field, const Camera& camera,
                           const PaintedStroke& stroke, const CrossLevelTool& tool);
EmbeddingResult embed_feather(const CanvasField& field, const Camera& camera,
                              const PaintedStroke& stroke, const CrossLevelTool& tool);

}  // namespace impasto
