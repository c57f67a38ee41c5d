#include "embedding/embedding_tools.h"

#include "base/hash_rng.h"
#include "embedding/embedding_objective.h"

#include <LBFGS.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace impasto {

namespace {

bool finite(const Vec2& v) { return std::isfinite(v.x) && std::isfinite(v.y); }

// Checks the painted stroke and returns its points with consecutive duplicates merged.
std::vector<StrokeSample> painted_samples(const Camera& camera, const PaintedStroke& stroke) {
  const size_t n = stroke.pixel.size();
  if (n == 0) throw std::invalid_argument("embedding: the stroke has no points");
  if (!stroke.pressure.empty() && stroke.pressure.size() != n)
    throw std::invalid_argument("embedding: " + std::to_string(n) + " pixels but " +
                                std::to_string(stroke.pressure.size()) + " pressures");
  if (!(stroke.width_px > 0.0) || !std::isfinite(stroke.width_px))
    throw std::invalid_argument("embedding: the painted width must be positive and finite");
  std::vector<StrokeSample> samples;
  samples.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const double pressure = stroke.pressure.empty() ? 1.0 : stroke.pressure[i];
    if (!finite(stroke.pixel[i]))
      throw std::invalid_argument("embedding: pixel position of point " + std::to_string(i) +
                                  " is not finite");
    if (!(pressure >= 0.0 && pressure <= 1.0))
      throw std::invalid_argument("embedding: pressure of point " + std::to_string(i) +
                                  " is outside [0, 1]");
    if (!samples.empty() && glm::length(stroke.pixel[i] - samples.back().pixel) < 1e-6) continue;
    samples.push_back({stroke.pixel[i], pressure, view_ray(camera, stroke.pixel[i]), {}});
  }
  return samples;
}

void check_finite(double value, const char* name) {
  if (!std::isfinite(value))
    throw std::invalid_argument(std::string("embedding: ") + name + " must be finite");
}
void check_weight(double value, const char* name) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string("embedding: ") + name + " must be finite and >= 0");
}

// The hierarchical (hat-function) basis over m values: y = H x adds to each value the mean
// of its two coarser neighbours, coarse levels first (node 0 is the coarsest; a node without a
// right neighbour takes its left one). Ordered coarse to fine, H is unit triangular, so it is
// invertible, and in
// its coordinates smooth changes of a whole stroke are single variables: L-BFGS, whose
// initial Hessian is a multiple of the identity, converges in far fewer iterations on the
// angle term (a squared second difference, condition number ~ n^4 in plain depths).
int coarsest_half_stride(Eigen::Index m) {
  int h = 1;
  while (2 * h < m) h *= 2;
  return h;
}
void hierarchical_to_values(Eigen::VectorXd& y) {  // y <- H y
  const Eigen::Index m = y.size();
  for (int h = coarsest_half_stride(m); h >= 1; h /= 2)
    for (Eigen::Index i = h; i < m; i += 2 * h)
      y[i] += i + h < m ? 0.5 * (y[i - h] + y[i + h]) : y[i - h];
}
void values_to_hierarchical(Eigen::VectorXd& y) {  // y <- H^-1 y
  const Eigen::Index m = y.size();
  for (int h = 1; h <= coarsest_half_stride(m); h *= 2)
    for (Eigen::Index i = h; i < m; i += 2 * h)
      y[i] -= i + h < m ? 0.5 * (y[i - h] + y[i + h]) : y[i - h];
}
void transpose_to_hierarchical(Eigen::VectorXd& g) {  // g <- H^T g
  const Eigen::Index m = g.size();
  for (int h = 1; h <= coarsest_half_stride(m); h *= 2)
    for (Eigen::Index i = h; i < m; i += 2 * h) {
      if (i + h < m) {
        g[i - h] += 0.5 * g[i];
        g[i + h] += 0.5 * g[i];
      } else {
        g[i - h] += g[i];
      }
    }
}

// LBFGSpp on the free depths only, in the hierarchical basis; the rest stay at their initial values. Keeps the best
// point it was asked about, so a line search that gives up (LBFGSpp throws) loses nothing.
class Solve {
 public:
  Solve(const EmbeddingObjective& objective, std::vector<double> t, std::vector<bool> free)
      : objective_(objective), full_(Eigen::Map<Eigen::VectorXd>(t.data(), Eigen::Index(t.size()))) {
    // The solver sees E / distance^2 (the same minimiser): its stopping tests then mean the
    // same in a scene modelled in centimetres as in one modelled in metres.
    const double distance = std::max(full_.cwiseAbs().mean(), 1e-150);
    energy_scale_ = 1.0 / (distance * distance);
    for (size_t i = 0; i < free.size(); ++i)
      if (free[i]) free_index_.push_back(int(i));
    full_gradient_.resize(full_.size());
  }

  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) {
    ++evaluations_;
    values_ = x;
    hierarchical_to_values(values_);
    for (size_t k = 0; k < free_index_.size(); ++k) full_[free_index_[k]] = values_[Eigen::Index(k)];
    const double energy = energy_scale_ * objective_(full_, full_gradient_);
    gradient.resize(x.size());
    for (size_t k = 0; k < free_index_.size(); ++k)
      gradient[Eigen::Index(k)] = energy_scale_ * full_gradient_[free_index_[k]];
    transpose_to_hierarchical(gradient);
    if (std::isfinite(energy) && gradient.allFinite() && energy < best_energy_)
      best_energy_ = energy, best_ = x;
    return std::isfinite(energy) ? energy : std::numeric_limits<double>::infinity();
  }

  long evaluations() const { return evaluations_; }

  // Minimises; returns the iterations used and leaves the depths in *t.
  int run(const SolverSettings& settings, std::vector<double>* t) {
    int iterations = 0;
    if (!free_index_.empty()) {
      Eigen::VectorXd x(Eigen::Index(free_index_.size()));
      for (size_t k = 0; k < free_index_.size(); ++k) x[Eigen::Index(k)] = full_[free_index_[k]];
      values_to_hierarchical(x);
      LBFGSpp::LBFGSParam<double> param;
      const double distance = 1.0 / std::sqrt(energy_scale_);
      param.epsilon = settings.gradient_tolerance * std::sqrt(double(x.size())) / distance;
      param.epsilon_rel = 0.0;
      param.past = 3;
      param.delta = settings.relative_decrease;
      param.max_iterations = settings.max_iterations;
      param.max_linesearch = 40;
      param.linesearch = LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_STRONG_WOLFE;
      LBFGSpp::LBFGSSolver<double, LBFGSpp::LineSearchNocedalWright> solver(param);
      double energy = 0.0;
      try {
        iterations = solver.minimize(*this, x, energy);
      } catch (const std::exception&) {
        // The line search found no decrease (at a kink of a C0 field, or at rounding level):
        // the best point seen stands.
      }
      if (best_.size() == x.size()) x = best_;
      hierarchical_to_values(x);
      for (size_t k = 0; k < free_index_.size(); ++k) full_[free_index_[k]] = x[Eigen::Index(k)];
    }
    t->assign(full_.data(), full_.data() + full_.size());
    return iterations;
  }

 private:
  const EmbeddingObjective& objective_;
  Eigen::VectorXd full_, full_gradient_, values_;
  std::vector<int> free_index_;
  double energy_scale_ = 1.0;
  double best_energy_ = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_;
  long evaluations_ = 0;
};

// Minimises E over the free depths from `t`; returns the depths.
std::vector<double> solve_depths(const CanvasField& field, const std::vector<StrokeSample>& samples,
                                 std::vector<double> t, std::vector<bool> free,
                                 ObjectiveTerms terms, const SolverSettings& solver,
                                 EmbeddingStats* stats) {
  std::vector<ViewRay> rays;
  rays.reserve(samples.size());
  for (const StrokeSample& s : samples) rays.push_back(s.ray);
  const EmbeddingObjective objective(field, rays, std::move(terms));
  Solve solve(objective, std::move(t), std::move(free));
  stats->solver_iterations += solve.run(solver, &t);
  stats->objective_evaluations += solve.evaluations();
  stats->field_queries += objective.field_queries();
  stats->solve_queries += objective.field_queries();
  return t;
}

// Rounds of solve_depths_on_samples at most.
constexpr int kMaxSampleRounds = 8;
// L-BFGS iterations per round at most: the first rounds minimise a model that the next
// sample changes anyway (60, the whole budget, in the first round cost a quarter more
// iterations in all for turning angles a half degree smaller).
constexpr int kMaxRoundIterations = 30;
// How far a point may move in one round, relative to the mean depth: where the model is
// extrapolated far from its samples (a slope with no curvature yet) it is not to be trusted.
constexpr double kSampleRoundTrust = 0.02;
// A point whose ray hits the level set and that is closer than this to a sample of its ray
// (relative to the mean depth, about 1e-4 for a unit proxy seen from 5 units) needs no new
// one: the model's error there is about half the error of its curvature times the distance
// squared, far below the level set tool's accuracy even where an edge of a mesh proxy, close
// by, makes f curve sharply along the ray.
constexpr double kSampleStepTolerance = 2e-5;
// The same for a point whose ray misses it (off the silhouette): there f changes slowly along
// the ray, its level term only bends the stroke towards the closest approach, and E is flat;
// as fine a tolerance as for the hits only adds rounds that move the points by a hair, and
// these queries, far off the surface, are a mesh proxy's dearest. (Benchmark's leaving strokes
// on the mesh, with the model's Hermite cubic between samples: 2e-3 / 1e-2 take 129 / 65
// solve queries; E of the results, with the field itself, is 1e-5 / 5e-5 above that of 5e-4
// (relative), the mean largest turning angle of a stroke stays at 7.6-7.8° and the largest at
// 10.5-10.6°. With the nearest sample's quadratic, 5e-3 had left corners of 15°.)
constexpr double kMissSampleStepTolerance = 1e-2;
// The rounds stop when the model predicted the field within this (relative to the mean
// depth) at every point it sampled: the next round would minimise nearly the same model.
constexpr double kModelSurpriseTolerance = 2e-5;

// Minimises E over the free depths from `t` with the level term on the field model of
// ray_field_model.h. The model starts from the samples of the points' traces. Each round
// minimises E on it (no field queries), scales the step back where a point would move by more
// than kSampleRoundTrust of the mean depth, and samples the field where a point with a level
// weight ended farther than kSampleStepTolerance (kMissSampleStepTolerance off the
// silhouette) from its samples. It stops when no point needed a sample (there model and field
// agree), when the round converged and the model predicted every new sample within
// kModelSurpriseTolerance, or after kMaxSampleRounds rounds: a field query per point and round
// instead of one per point and L-BFGS evaluation.
std::vector<double> solve_depths_on_samples(const CanvasField& field,
                                            const std::vector<StrokeSample>& samples,
                                            std::vector<double> t, const std::vector<bool>& free,
                                            const ObjectiveTerms& terms,
                                            const SolverSettings& solver, EmbeddingStats* stats) {
  // Only the window from two points before the first free point to two after the last enters
  // the solve: the angles (and lengths) of fixed points farther out are constants of E.
  const size_t n = samples.size();
  const auto first_free = std::find(free.begin(), free.end(), true);
  if (first_free == free.end()) return t;
  const size_t last_free = n - 1 - size_t(std::find(free.rbegin(), free.rend(), true) - free.rbegin());
  const size_t lo = size_t(first_free - free.begin()) >= 2 ? size_t(first_free - free.begin()) - 2 : 0;
  const size_t hi = std::min(last_free + 2, n - 1);
  const size_t m = hi - lo + 1;
  std::vector<ViewRay> rays;
  rays.reserve(m);
  RayFieldModel model(m);
  ObjectiveTerms window_terms;
  window_terms.angle_weight = terms.angle_weight;
  window_terms.length_weight = terms.length_weight;
  if (lo == 0) window_terms.fixed_first = terms.fixed_first;
  std::vector<double> window_t(t.begin() + long(lo), t.begin() + long(hi) + 1);
  const std::vector<bool> window_free(free.begin() + long(lo), free.begin() + long(hi) + 1);
  long queries = 0;
  std::vector<size_t> modelled;  // points with a level weight
  for (size_t k = 0; k < m; ++k) {
    const size_t i = lo + k;
    rays.push_back(samples[i].ray);
    window_terms.level_weight.push_back(terms.level_weight[i]);
    window_terms.level.push_back(terms.level[i]);
    if (terms.level_weight[i] == 0.0) continue;
    modelled.push_back(k);
    for (const RaySample& s : samples[i].trace.samples) model.add(k, s);
    if (model.sample_count(k) == 0) model.sample(field, k, rays[k], window_t[k]), ++queries;
  }
  EmbeddingObjective objective(field, rays, std::move(window_terms));
  objective.set_field_model(&model);
  double distance = 0.0;
  for (double ti : window_t) distance += std::abs(ti) / double(m);
  const double hit_tolerance = kSampleStepTolerance * std::max(distance, 1e-150);
  const double miss_tolerance = kMissSampleStepTolerance * std::max(distance, 1e-150);
  const double trust = kSampleRoundTrust * distance;
  for (int round = 0; round < kMaxSampleRounds; ++round) {
    Solve solve(objective, window_t, window_free);
    const std::vector<double> before = window_t;
    SolverSettings round_solver = solver;
    round_solver.max_iterations = std::min(solver.max_iterations, kMaxRoundIterations);
    const int iterations = solve.run(round_solver, &window_t);
    stats->solver_iterations += iterations;
    stats->objective_evaluations += solve.evaluations();
    // Farther than `trust`: the whole step is scaled back (so that it stays smooth).
    double largest = 0.0;
    for (size_t k = 0; k < m; ++k) largest = std::max(largest, std::abs(window_t[k] - before[k]));
    if (largest > trust)
      for (size_t k = 0; k < m; ++k)
        window_t[k] = before[k] + (trust / largest) * (window_t[k] - before[k]);
    bool sampled = false;
    double largest_surprise = 0.0;  // |f - model| at the new samples, relative to the distance
    for (size_t k : modelled)
      if (window_free[k] && model.distance_to_sample(k, window_t[k]) >
                                (samples[lo + k].trace.hit ? hit_tolerance : miss_tolerance)) {
        double predicted = 0.0, predicted_slope = 0.0;
        model.evaluate(k, window_t[k], &predicted, &predicted_slope);
        const double value = model.sample(field, k, rays[k], window_t[k]);
        ++queries, sampled = true;
        // (A non-finite value is not added to the model, and max() ignores it here too.)
        largest_surprise = std::max(largest_surprise, std::abs(value - predicted));
      }
    // Done when no point needed a sample, or when this round's L-BFGS converged within the
    // trust step and the model foresaw every new sample.
    const bool converged = iterations < round_solver.max_iterations && largest <= trust &&
                           largest_surprise <= kModelSurpriseTolerance * distance;
    if (!sampled || converged) break;
  }
  std::copy(window_t.begin(), window_t.end(), t.begin() + long(lo));
  stats->field_queries += queries;
  stats->solve_queries += queries;
  return t;
}

// Writes the output stroke from the solved depths, clamped to the clipping range.
EmbeddedStroke emit(const Camera& camera, const std::vector<StrokeSample>& samples,
                    const std::vector<double>& t, double width_px) {

  EmbeddedStroke out;
  const size_t n = samples.size();
  out.position.reserve(n), out.world_radius.reserve(n), out.pressure.reserve(n);
  out.reference_screen.reserve(n), out.ray_parameter.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const ViewRay& ray = samples[i].ray;
    const double ti = std::clamp(std::isfinite(t[i]) ? t[i] : samples[i].trace.t, ray.t_near, ray.t_far);
    const Vec3 p = ray.at(ti);
    const double depth = camera.project(p).depth;
    out.position.push_back(p);
    out.world_radius.push_back(0.5 * width_px / camera.pixels_per_unit(depth));
    out.pressure.push_back(samples[i].pressure);
    out.reference_screen.push_back(samples[i].pixel);
    out.ray_parameter.push_back(ti);
  }
  return out;
}

// Solves (solve_depths), clamps to the clipping range and writes the output stroke.
EmbeddedStroke solve_and_emit(const CanvasField& field, const Camera& camera,
                              const std::vector<StrokeSample>& samples, std::vector<double> t,
                              std::vector<bool> free, ObjectiveTerms terms,
                              const SolverSettings& solver, double width_px,
                              EmbeddingStats* stats) {
  t = solve_depths(field, samples, std::move(t), std::move(free), std::move(terms), solver, stats);
  return emit(camera, samples, t, width_px);
}

// The temporary point p_0 of the hair (along -∇f) and feather (tangential, largest angle to
// p_1 -> p_N) tools, at the distance of one mean segment from p_1.
Vec3 prepended_point(const CanvasField& field, const Vec3& first, const Vec3& last,
                     const Vec3& view_direction, int point_count, bool feather,
                     EmbeddingStats* stats) {
  Vec3 normal = field.sample(first).gradient;
  ++stats->field_queries, ++stats->trace_queries;
  const double normal_length = glm::length(normal);
  normal = normal_length > 0.0 ? normal / normal_length : -view_direction;
  double spacing = glm::length(last - first) / std::max(point_count - 1, 1);
  if (!(spacing > 0.0)) spacing = 1e-3 * (1.0 + glm::length(first));
  if (!feather) return first - spacing * normal;
  // The unit tangent u with the smallest u . (p_N - p_1): minus the chord's tangential part.
  const Vec3 chord = last - first;
  Vec3 tangent = chord - glm::dot(chord, normal) * normal;
  double tangent_length = glm::length(tangent);
  if (!(tangent_length > 1e-12 * (1.0 + glm::length(chord)))) {
    tangent = glm::cross(normal, view_direction);  // chord along the normal: any tangent
    tangent_length = glm::length(tangent);
    if (!(tangent_length > 0.0)) tangent = glm::cross(normal, Vec3(1, 0, 0)), tangent_length = glm::length(tangent);
    if (!(tangent_length > 0.0)) tangent = glm::cross(normal, Vec3(0, 1, 0)), tangent_length = glm::length(tangent);
  }
  return first - spacing * tangent / tangent_length;
}

// Coarse-to-fine initial depths: points held by the angle and length terms alone (inner hair
// points, level-set points off the silhouette) converge slowly under L-BFGS, more so the more
// points there are (the angle term is quartic near straight). Solving every other point
// first, recursively down to a few points, and interpolating the result into the points
// marked `replace` gives the full solve a start near its optimum. `free` marks variables.
// Used for the hair and feather tools (5-10x faster there).
std::vector<double> coarse_to_fine_depths(const CanvasField& field,
                                          const std::vector<StrokeSample>& samples,
                                          const std::vector<double>& arc, std::vector<double> t,
                                          const std::vector<bool>& free,
                                          const std::vector<bool>& replace,
                                          const ObjectiveTerms& terms,
                                          const SolverSettings& solver, EmbeddingStats* stats) {
  const int n = int(samples.size());
  if (n <= 9) return t;
  std::vector<int> keep;
  for (int i = 0; i < n; i += 2) keep.push_back(i);
  if (keep.back() != n - 1) keep.push_back(n - 1);
  std::vector<StrokeSample> coarse;
  std::vector<double> coarse_arc, coarse_t;
  std::vector<bool> coarse_free, coarse_replace;
  ObjectiveTerms coarse_terms;
  coarse_terms.angle_weight = terms.angle_weight;
  coarse_terms.length_weight = terms.length_weight;
  coarse_terms.fixed_first = terms.fixed_first;
  for (int i : keep) {
    coarse.push_back(samples[i]), coarse_arc.push_back(arc[i]), coarse_t.push_back(t[i]);
    coarse_free.push_back(free[i]);
    coarse_replace.push_back(replace[i]);
    coarse_terms.level_weight.push_back(terms.level_weight[i]);
    coarse_terms.level.push_back(terms.level[i]);
  }
  coarse_t = coarse_to_fine_depths(field, coarse, coarse_arc, std::move(coarse_t), coarse_free,
                                   coarse_replace, coarse_terms, solver, stats);
  coarse_t = solve_depths(field, coarse, std::move(coarse_t), coarse_free, coarse_terms, solver, stats);
  for (size_t k = 0; k + 1 < keep.size(); ++k) {
    const int a = keep[k], b = keep[k + 1];
    for (int i = a; i <= b; ++i) {
      if (!replace[i]) continue;
      const double span = arc[b] - arc[a];
      const double f = span > 0.0 ? (arc[i] - arc[a]) / span : 0.5;
      t[i] = (1.0 - f) * coarse_t[k] + f * coarse_t[k + 1];
    }
  }
  return t;
}

EmbeddingResult embed_cross_level(const CanvasField& field, const Camera& camera,
                                  const PaintedStroke& stroke, const CrossLevelTool& tool,
                                  bool feather) {
  check_finite(tool.level_start, "level_start");
  check_finite(tool.level_end, "level_end");
  check_weight(tool.end_level_weight, "end_level_weight");
  check_weight(tool.angle_weight, "angle_weight");
  check_weight(tool.length_weight, "length_weight");
  std::vector<StrokeSample> samples = painted_samples(camera, stroke);
  EmbeddingResult result;
  const int n = int(samples.size());

  // §3.3.5: only the end points are traced, to their levels (or their closest approach).
  samples[0].trace = trace_to_level(field, samples[0].ray, tool.level_start, tool.trace);
  result.stats.trace_queries += samples[0].trace.queries;
  if (n > 1) {
    samples[n - 1].trace = trace_to_level(field, samples[n - 1].ray, tool.level_end, tool.trace);
    result.stats.trace_queries += samples[n - 1].trace.queries;
  }
  result.stats.field_queries += result.stats.trace_queries;
  // Inner points: t interpolated linearly (in 2D arc length) between the ends.
  std::vector<double> arc(n, 0.0);
  for (int i = 1; i < n; ++i) arc[i] = arc[i - 1] + glm::length(samples[i].pixel - samples[i - 1].pixel);
  std::vector<double> t(n);
  const double t_first = samples[0].trace.t, t_last = samples[n - 1].trace.t;
  for (int i = 0; i < n; ++i) {
    const double f = arc[n - 1] > 0.0 ? arc[i] / arc[n - 1] : 0.0;
    t[i] = (1.0 - f) * t_first + f * t_last;
  }

  ObjectiveTerms terms;
  terms.level_weight.assign(n, 0.0);
  terms.level.assign(n, tool.level_start);
  terms.level_weight[0] = terms.level_weight[n - 1] = tool.end_level_weight;
  terms.level[n - 1] = n > 1 ? tool.level_end : tool.level_start;
  terms.angle_weight = tool.angle_weight;
  terms.length_weight = tool.length_weight;
  std::vector<bool> free(n, true);
  if (tool.pin_reached_ends) {
    // A pinned end's level term is a constant: weight 0 spares its field queries.
    if (samples[0].trace.hit) free[0] = false, terms.level_weight[0] = 0.0;
    if (n > 1 && samples[n - 1].trace.hit) free[n - 1] = false, terms.level_weight[n - 1] = 0.0;
  }
  if (n > 1)
    terms.fixed_first = prepended_point(field, samples[0].ray.at(t[0]), samples[n - 1].ray.at(t[n - 1]),
                                        samples[0].ray.direction, n, feather, &result.stats);
  t = coarse_to_fine_depths(field, samples, arc, std::move(t), free, free, terms, tool.solver,
                            &result.stats);
  result.strokes.push_back(solve_and_emit(field, camera, samples, std::move(t), std::move(free),
                                          std::move(terms), tool.solver, stroke.width_px,
                                          &result.stats));
  return result;
}

// Consecutive misses from which a piece counts as leaving the silhouette (fewer: rays grazing
// an outline, whose points must still converge onto the level).
constexpr size_t kOffSilhouetteRun = 8;

size_t longest_miss_run(const std::vector<StrokeSample>& piece) {
  size_t longest = 0, run = 0;
  for (const StrokeSample& s : piece) longest = std::max(longest, run = s.trace.hit ? 0 : run + 1);
  return longest;
}

}  // namespace

EmbeddingResult embed_level_set(const CanvasField& field, const Camera& camera,
                                const PaintedStroke& stroke, const LevelSetTool& tool) {
  check_finite(tool.level, "level");
  check_finite(tool.offset_amplitude, "offset_amplitude");
  check_weight(tool.off_silhouette_relative_decrease, "off_silhouette_relative_decrease");
  check_weight(tool.level_weight, "level_weight");
  check_weight(tool.angle_weight, "angle_weight");
  check_weight(tool.length_weight, "length_weight");
  std::vector<StrokeSample> samples = painted_samples(camera, stroke);
  EmbeddingResult result;

  // Random level offsets (§3.3.3): stream 0 draws the stroke's, stream 1 the points'.
  const double amplitude = tool.offset_mode == LevelOffsetMode::None ? 0.0 : tool.offset_amplitude;
  const double stroke_level =
      tool.level + (tool.offset_mode == LevelOffsetMode::PerStroke
                        ? amplitude * HashRng(tool.seed, 0).symmetric(0) : 0.0);
  const HashRng point_offsets(tool.seed, 1);

  // §3.3.5: sphere tracing to the stroke's level (per-point offsets act in the solve only, so
  // that the refinement sees the level set and not the noise).
  {
    std::vector<ViewRay> rays;
    rays.reserve(samples.size());
    for (const StrokeSample& s : samples) rays.push_back(s.ray);
    std::vector<LevelTrace> traces = trace_rays_to_level(field, rays, stroke_level, tool.trace);
    for (size_t i = 0; i < samples.size(); ++i) {
      samples[i].trace = std::move(traces[i]);
      result.stats.trace_queries += samples[i].trace.queries;
    }
  }
  result.stats.field_queries += result.stats.trace_queries;
  std::vector<std::vector<StrokeSample>> pieces;
  if (tool.refine) {
    pieces = refine_stroke(field, camera, std::move(samples), stroke_level, tool.trace,
                           tool.refinement, &result.stats.refinement_queries);
    result.stats.field_queries += result.stats.refinement_queries;
  } else {
    pieces.push_back(std::move(samples));
  }

  uint64_t point_number = 0;  // counts output points across pieces for the per-point offsets
  for (const std::vector<StrokeSample>& piece : pieces) {
    const size_t n = piece.size();
    ObjectiveTerms terms;
    terms.level_weight.assign(n, tool.level_weight);
    terms.level.assign(n, stroke_level);
    if (tool.offset_mode == LevelOffsetMode::PerPoint)
      for (size_t i = 0; i < n; ++i) terms.level[i] += amplitude * point_offsets.symmetric(point_number++);
    terms.angle_weight = tool.angle_weight;
    terms.length_weight = tool.length_weight;
    // (Coarse-to-fine starts, as for hair, did not help here: the off-silhouette runs take
    // as many iterations on every level.)
    std::vector<bool> free(n, true);
    SolverSettings solver = tool.solver;
    if (longest_miss_run(piece) >= kOffSilhouetteRun)
      solver.relative_decrease = std::max(solver.relative_decrease, tool.off_silhouette_relative_decrease);
    if (tool.silhouette_margin >= 0 && tool.offset_mode != LevelOffsetMode::PerPoint) {
      // Points from the nearest miss, forwards then backwards; no miss: every point is farther
      // than the margin, and the piece keeps its traced depths.
      std::vector<long> from_miss(n, long(n) + tool.silhouette_margin + 1);
      for (size_t i = 0; i < n; ++i)
        from_miss[i] = !piece[i].trace.hit ? 0 : i > 0 ? from_miss[i - 1] + 1 : from_miss[i];
      for (size_t i = n - 1; i-- > 0;) from_miss[i] = std::min(from_miss[i], from_miss[i + 1] + 1);
      for (size_t i = 0; i < n; ++i)
        if (from_miss[i] > tool.silhouette_margin) free[i] = false, terms.level_weight[i] = 0.0;
    }
    const std::vector<double> t = solve_depths_on_samples(field, piece, initial_depths(piece),
                                                          free, terms, solver,
                                                          &result.stats);
    result.strokes.push_back(emit(camera, piece, t, stroke.width_px));
  }
  return result;
}

EmbeddingResult embed_hair(const CanvasField& field, const Camera& camera,
                           const PaintedStroke& stroke, const CrossLevelTool& tool) {
  return embed_cross_level(field, camera, stroke, tool, false);
}

EmbeddingResult embed_feather(const CanvasField& field, const Camera& camera,
                              const PaintedStroke& stroke, const CrossLevelTool& tool) {
  return embed_cross_level(field, camera, stroke, tool, true);
}

}  // namespace impasto
