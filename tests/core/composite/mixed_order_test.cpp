#include "composite/mixed_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

namespace impasto {
namespace {

using Fragments = std::vector<MixedOrderFragment>;

// Premultiplied RGBA in double, for the reference.
struct Rgba {
  double c[3] = {0.0, 0.0, 0.0};
  double a = 0.0;
};

// a ⊕ b, a on top (the over operator with premultiplied alpha, §2.2.1).
Rgba over(const Rgba& a, const Rgba& b) {
  Rgba r;
  for (int k = 0; k < 3; ++k) r.c[k] = a.c[k] + (1.0 - a.a) * b.c[k];
  r.a = a.a + (1.0 - a.a) * b.a;
  return r;
}

Rgba rgba(const MixedOrderFragment& f) {
  Rgba r;
  r.c[0] = f.color.x, r.c[1] = f.color.y, r.c[2] = f.color.z;
  r.a = f.alpha;
  return r;
}

// Indices of `fragments` in paint order: stroke number, then array position.
std::vector<size_t> paint_order(const Fragments& fragments) {
  std::vector<size_t> order(fragments.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return fragments[a].stroke_number < fragments[b].stroke_number;
  });
  return order;
}

// C of §2.2.5 written from the definitions: S(z) evaluated by brute force on every piece
// between the sorted breakpoints (where fragments enter and leave the window, z_i ± d/2, and
// box filters open and close, z_i ± γd/2, where S is constant), the box filter integrated
// exactly piece by piece, then c''_i = c'_i α_i / α'_i composited in depth order.
// `depth_only` makes S the plain sum of the window's fragments. With `growth` b the window is
// d(z) = d + b z: S(z) holds the fragments within d(z)/2 of z, fragment i's box is γ d(z_i).
Rgba reference_composite(const Fragments& fragments, double d, double gamma,
                         bool depth_only = false, double growth = 0.0) {
  const std::vector<size_t> paint = paint_order(fragments);
  const auto window = [&](double z) { return d + growth * z; };
  const auto S = [&](double z) {
    Rgba s;
    // Paint order with later strokes on top: composite from the latest stroke down.
    for (auto it = paint.rbegin(); it != paint.rend(); ++it) {
      const MixedOrderFragment& f = fragments[*it];
      if (!(z - window(z) / 2 < f.depth && f.depth < z + window(z) / 2)) continue;
      if (depth_only) {
        for (int k = 0; k < 3; ++k) s.c[k] += f.color[k];
        s.a += f.alpha;
      } else {
        s = over(s, rgba(f));
      }
    }
    return s;
  };
  std::vector<double> breaks;
  for (const MixedOrderFragment& f : fragments) {
    const double z = f.depth;
    // z' + d(z')/2 = z and z' - d(z')/2 = z: where the window's ends pass the fragment.
    breaks.push_back((z - d / 2) / (1 + growth / 2));
    breaks.push_back((z + d / 2) / (1 - growth / 2));
    breaks.push_back(z - gamma * window(z) / 2);
    breaks.push_back(z + gamma * window(z) / 2);
  }
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  std::vector<Rgba> pieces;
  for (size_t k = 0; k + 1 < breaks.size(); ++k) pieces.push_back(S(0.5 * (breaks[k] + breaks[k + 1])));

  std::vector<size_t> depth_order(fragments.size());
  std::iota(depth_order.begin(), depth_order.end(), size_t(0));
  std::stable_sort(depth_order.begin(), depth_order.end(),
                   [&](size_t a, size_t b) { return fragments[a].depth < fragments[b].depth; });
  Rgba result;
  double transmittance = 1.0;
  for (const size_t i : depth_order) {
    const MixedOrderFragment& f = fragments[i];
    if (f.alpha == 0.0f) continue;
    const double box = gamma * window(f.depth);
    const double lo = double(f.depth) - box / 2, hi = double(f.depth) + box / 2;
    Rgba replacement;
    for (size_t k = 0; k < pieces.size(); ++k) {
      const double overlap = std::min(hi, breaks[k + 1]) - std::max(lo, breaks[k]);
      if (overlap <= 0.0) continue;
      for (int c = 0; c < 3; ++c) replacement.c[c] += pieces[k].c[c] * overlap / box;
      replacement.a += pieces[k].a * overlap / box;
    }
    for (int c = 0; c < 3; ++c)
      result.c[c] += transmittance * replacement.c[c] * f.alpha / replacement.a;
    transmittance *= 1.0 - f.alpha;
  }
  result.a = 1.0 - transmittance;
  return result;
}

double max_difference(const Rgba& a, const Rgba& b) {
  double m = std::abs(a.a - b.a);
  for (int k = 0; k < 3; ++k) m = std::max(m, std::abs(a.c[k] - b.c[k]));
  return m;
}

Rgba rgba(const Vec4f& v) {
  Rgba r;
  r.c[0] = v.x, r.c[1] = v.y, r.c[2] = v.z;
  r.a = v.w;
  return r;
}

MixedOrderSettings exact_settings(double d, double gamma) {
  MixedOrderSettings s;
  s.paint_order_window = d;
  s.smoothing = gamma;
  s.opaque_transmittance = 0.0;
  return s;
}

Rgba fast(const Fragments& fragments, const MixedOrderSettings& settings,
          bool depth_only = false) {
  MixedOrderWorkspace workspace;
  const MixedOrderPixel pixel =
      depth_only ? depth_only_composite(fragments.data(), fragments.size(), settings, workspace)
                 : mixed_order_composite(fragments.data(), fragments.size(), settings, workspace);
  return rgba(pixel.color);
}

MixedOrderFragment fragment(std::mt19937& rng, float depth, int32_t stroke_number,
                            float min_alpha, float max_alpha) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const float alpha = min_alpha + (max_alpha - min_alpha) * unit(rng);
  return {Vec3f(unit(rng), unit(rng), unit(rng)) * alpha, alpha, depth, stroke_number};
}

// A pixel of `count` fragments on a few surfaces (depth spread within each smaller than d)
// plus scattered ones, with distinct stroke numbers 0, step, 2 step, ... in random order.
Fragments random_pixel(std::mt19937& rng, int count, double d, float min_alpha = 0.005f,
                       float max_alpha = 0.05f, int32_t step = 1) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> surfaces;
  for (int k = 0; k < 4; ++k) surfaces.push_back(1.0 + 10.0 * d * unit(rng));
  std::vector<int32_t> strokes(static_cast<size_t>(count));
  for (int k = 0; k < count; ++k) strokes[size_t(k)] = k * step;
  std::shuffle(strokes.begin(), strokes.end(), rng);
  Fragments fragments;
  for (int k = 0; k < count; ++k) {
    const double z = k % 5 == 4 ? 1.0 + 11.0 * d * unit(rng)
                                : surfaces[size_t(k) % surfaces.size()] + 0.6 * d * (unit(rng) - 0.5);
    fragments.push_back(fragment(rng, float(z), strokes[size_t(k)], min_alpha, max_alpha));
  }
  return fragments;
}

constexpr double kFastTolerance = 1e-5;

TEST(MixedOrder, FastAlgorithmEqualsReferenceOnRandomPixels) {
  std::mt19937 rng(7);
  const double d = 0.05;
  for (int pixel = 0; pixel < 12; ++pixel) {
    const double gamma = pixel % 3 == 0 ? 1.0 : pixel % 3 == 1 ? 0.5 : 0.1;
    Fragments fragments = random_pixel(rng, 200 + 25 * pixel, d);
    const Rgba expected = reference_composite(fragments, d, gamma);
    ASSERT_GT(expected.a, 0.5);
    EXPECT_LT(max_difference(fast(fragments, exact_settings(d, gamma)), expected), kFastTolerance);
    // The same fragments given in paint order take the path without the rank sort.
    Fragments in_paint_order;
    for (const size_t i : paint_order(fragments)) in_paint_order.push_back(fragments[i]);
    EXPECT_LT(max_difference(fast(in_paint_order, exact_settings(d, gamma)), expected),
              kFastTolerance);
  }
}

TEST(MixedOrder, EqualStrokeNumbersKeepArrayOrder) {
  // Several fragments of one stroke in a pixel (overlapping splats): array order is paint order.
  std::mt19937 rng(8);
  const double d = 0.05;
  Fragments fragments = random_pixel(rng, 240, d);
  for (MixedOrderFragment& f : fragments) f.stroke_number /= 6;
  EXPECT_LT(max_difference(fast(fragments, exact_settings(d, 0.5)),
                           reference_composite(fragments, d, 0.5)),
            kFastTolerance);
}

TEST(MixedOrder, SameDepthAdjacentStrokesMerge) {
  // Property 1: fragments j and i at one depth, j painted right after i, equal their paint
  // order composite f_j ⊕ f_i.
  std::mt19937 rng(11);
  const double d = 0.05;
  for (int pixel = 0; pixel < 10; ++pixel) {
    Fragments fragments = random_pixel(rng, 250, d, 0.005f, 0.05f, /*step=*/2);
    const size_t i = size_t(rng() % fragments.size());
    MixedOrderFragment later =
        fragment(rng, fragments[i].depth, fragments[i].stroke_number + 1, 0.05f, 0.6f);
    Fragments split = fragments;
    split.push_back(later);
    const Rgba merged_rgba = over(rgba(later), rgba(fragments[i]));
    Fragments merged = fragments;
    merged[i].color = Vec3f(float(merged_rgba.c[0]), float(merged_rgba.c[1]), float(merged_rgba.c[2]));
    merged[i].alpha = float(merged_rgba.a);
    for (const double gamma : {0.5, 1.0}) {
      const MixedOrderSettings settings = exact_settings(d, gamma);
      EXPECT_LT(max_difference(reference_composite(split, d, gamma),
                               reference_composite(merged, d, gamma)),
                1e-6);
      EXPECT_LT(max_difference(fast(split, settings), fast(merged, settings)), kFastTolerance);
    }
  }
}

TEST(MixedOrder, SeparationByMoreThanDSplitsIntoTwoComposites) {
  // Property 2: when z_{i+1} > z_i + d, C(f_1..f_n) = C(f_1..f_i) ⊕ C(f_{i+1}..f_n).
  std::mt19937 rng(12);
  const double d = 0.05;
  for (int pixel = 0; pixel < 10; ++pixel) {
    // Depths squeezed from [1, 1 + 11 d] into [1, 1 + 4 d]; every other fragment moved
    // behind the others by 5.05 d, so the two groups lie more than d apart.
    Fragments all = random_pixel(rng, 300, d);
    Fragments near, far;
    for (size_t k = 0; k < all.size(); ++k) {
      MixedOrderFragment& f = all[k];
      f.depth = float(1.0 + (double(f.depth) - 1.0) * 4.0 / 11.0 + (k % 2 ? 5.05 * d : 0.0));
      (k % 2 ? far : near).push_back(f);
    }
    ASSERT_GT(near.size(), 50u);
    ASSERT_GT(far.size(), 50u);
    for (const double gamma : {0.3, 1.0}) {
      const MixedOrderSettings settings = exact_settings(d, gamma);
      const Rgba split = over(reference_composite(near, d, gamma), reference_composite(far, d, gamma));
      EXPECT_LT(max_difference(reference_composite(all, d, gamma), split), 1e-9);
      EXPECT_LT(max_difference(fast(all, settings), over(fast(near, settings), fast(far, settings))),
                kFastTolerance);
    }
  }
}

TEST(MixedOrder, ZeroAlphaFragmentsHaveNoEffect) {
  // Property 3.
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double d = 0.05;
  for (int pixel = 0; pixel < 10; ++pixel) {
    const Fragments fragments = random_pixel(rng, 220, d);
    Fragments with_transparent = fragments;
    for (int k = 0; k < 80; ++k) {
      MixedOrderFragment transparent{Vec3f(0.0f), 0.0f, float(1.0 + 11.0 * d * unit(rng)),
                                     int32_t(rng() % 300)};
      with_transparent.insert(with_transparent.begin() + long(rng() % with_transparent.size()),
                              transparent);
    }
    const MixedOrderSettings settings = exact_settings(d, 0.5);
    EXPECT_LT(max_difference(reference_composite(fragments, d, 0.5),
                             reference_composite(with_transparent, d, 0.5)),
              1e-12);
    EXPECT_EQ(fast(fragments, settings).a, fast(with_transparent, settings).a);
    EXPECT_LT(max_difference(fast(fragments, settings), fast(with_transparent, settings)), 1e-7);
  }
}

// The bound of the continuity proof (§2.2.5): moving one depth by ε changes C by at most
// 4 n ε^(1/3) + (6 n ε^(1/3) + 2 ε) / (γ d) in the L∞ norm.
double continuity_bound(size_t n, double epsilon, double d, double gamma) {
  const double cube_root = std::cbrt(epsilon);
  return 4.0 * double(n) * cube_root + (6.0 * double(n) * cube_root + 2.0 * epsilon) / (gamma * d);
}

TEST(MixedOrder, ContinuousInDepthWithinTheProofsBound) {
  // Property 4: moving one fragment's depth by ε, also across its depth-order neighbour.
  std::mt19937 rng(14);
  const double d = 0.05;
  for (int pixel = 0; pixel < 8; ++pixel) {
    const double gamma = pixel % 2 ? 0.5 : 1.0;
    const MixedOrderSettings settings = exact_settings(d, gamma);
    Fragments fragments = random_pixel(rng, 200, d, 0.02f, 0.4f);
    const size_t i = size_t(rng() % fragments.size());
    for (const bool across_neighbour : {false, true}) {
      if (across_neighbour) {
        // Put fragment i just in front of another fragment, so the move swaps their order.
        const size_t j = (i + 1) % fragments.size();
        fragments[i].depth = std::nextafter(fragments[j].depth, 0.0f);
      }
      for (const double step : {1e-2, 1e-3, 1e-4, 1e-5}) {
        Fragments moved = fragments;
        moved[i].depth = float(double(fragments[i].depth) + step);
        // The step the float depths actually make.
        const double epsilon = double(moved[i].depth) - double(fragments[i].depth);
        const double bound = continuity_bound(fragments.size(), epsilon, d, gamma);
        const double reference_change = max_difference(reference_composite(fragments, d, gamma),
                                                       reference_composite(moved, d, gamma));
        EXPECT_LE(reference_change, bound);
        const double fast_change = max_difference(fast(fragments, settings), fast(moved, settings));
        EXPECT_LE(fast_change, bound + kFastTolerance);
        // Much tighter in practice: the change vanishes with ε (the thesis conjectures a
        // Lipschitz constant independent of n).
        EXPECT_LE(reference_change, 20.0 * epsilon / (gamma * d)) << "step " << step;
      }
    }
  }
}

TEST(MixedOrder, DepthOnlyVariantEqualsItsDefinition) {
  std::mt19937 rng(15);
  const double d = 0.05;
  for (int pixel = 0; pixel < 8; ++pixel) {
    const double gamma = pixel % 2 ? 0.5 : 1.0;
    const Fragments fragments = random_pixel(rng, 250 + 20 * pixel, d);
    EXPECT_LT(max_difference(fast(fragments, exact_settings(d, gamma), /*depth_only=*/true),
                             reference_composite(fragments, d, gamma, /*depth_only=*/true)),
              kFastTolerance);
    // Stroke numbers do not matter to it.
    Fragments renumbered = fragments;
    for (MixedOrderFragment& f : renumbered) f.stroke_number = int32_t(rng() % 7);
    EXPECT_LT(max_difference(fast(fragments, exact_settings(d, gamma), true),
                             fast(renumbered, exact_settings(d, gamma), true)),
              1e-6);
  }
}

TEST(MixedOrder, EarlyOutStaysWithinItsEpsilon) {
  std::mt19937 rng(16);
  const double d = 0.05;
  for (const double epsilon : {1.0 / 1024.0, 1e-2, 1e-1}) {
    for (int pixel = 0; pixel < 8; ++pixel) {
      // Opaque-ish paint: the transmittance drops below ε after a few fragments.
      const Fragments fragments = random_pixel(rng, 300, d, 0.05f, 0.9f);
      MixedOrderSettings early = exact_settings(d, 0.5);
      early.opaque_transmittance = epsilon;
      for (const bool depth_only : {false, true}) {
        const Rgba exact = fast(fragments, exact_settings(d, 0.5), depth_only);
        EXPECT_LE(max_difference(fast(fragments, early, depth_only), exact), epsilon + 1e-6);
      }
      EXPECT_LE(max_difference(fast(fragments, early), reference_composite(fragments, d, 0.5)),
                epsilon + kFastTolerance);
    }
  }
}

TEST(MixedOrder, WorkspaceReuseAcrossPixelsGivesTheSameResult) {
  std::mt19937 rng(17);
  const double d = 0.05;
  const MixedOrderSettings settings = exact_settings(d, 0.5);
  const Fragments small = random_pixel(rng, 30, d), large = random_pixel(rng, 700, d);
  MixedOrderWorkspace workspace;
  const MixedOrderPixel first = mixed_order_composite(small.data(), small.size(), settings, workspace);
  mixed_order_composite(large.data(), large.size(), settings, workspace);
  depth_only_composite(large.data(), large.size(), settings, workspace);
  const MixedOrderPixel again = mixed_order_composite(small.data(), small.size(), settings, workspace);
  EXPECT_EQ(first.color, again.color);
  EXPECT_EQ(first.depth, again.depth);
}

TEST(MixedOrder, BackgroundAndDepthPass) {
  MixedOrderWorkspace workspace;
  MixedOrderSettings settings;
  const Vec4f background(0.1f, 0.2f, 0.3f, 0.5f);
  const MixedOrderPixel empty = mixed_order_composite(nullptr, 0, settings, workspace, background, 7.0f);
  EXPECT_EQ(empty.color, background);
  EXPECT_EQ(empty.depth, 7.0f);
  // A faint fragment in front does not set the depth; the opaque one behind it does.
  const Fragments fragments{{Vec3f(0.001f), 0.001f, 2.0f, 0}, {Vec3f(0.5f, 0.0f, 0.0f), 1.0f, 3.0f, 1}};
  const MixedOrderPixel pixel =
      mixed_order_composite(fragments.data(), fragments.size(), settings, workspace, background, 7.0f);
  EXPECT_EQ(pixel.depth, 3.0f);
  EXPECT_FLOAT_EQ(pixel.color.w, 1.0f);
  EXPECT_NEAR(pixel.color.x, 0.001f + 0.999f * 0.5f, 1e-6f);
}

TEST(MixedOrder, AllFragmentsAtOneDepthGiveThePaintOrderComposite) {
  std::mt19937 rng(18);
  Fragments fragments = random_pixel(rng, 400, 0.05, 0.01f, 0.3f);
  for (MixedOrderFragment& f : fragments) f.depth = 2.5f;
  Rgba paint;
  const std::vector<size_t> order = paint_order(fragments);
  for (auto it = order.rbegin(); it != order.rend(); ++it) paint = over(paint, rgba(fragments[*it]));
  EXPECT_LT(max_difference(fast(fragments, exact_settings(0.05, 0.5)), paint), kFastTolerance);
  MixedOrderSettings defaults;
  EXPECT_LT(max_difference(fast(fragments, defaults), paint), defaults.opaque_transmittance + 1e-5);
}

TEST(MixedOrder, NearlyTransparentFragmentsKeepTheirColour) {
  // Alphas far below float precision next to 1 (the fading ends of splats): c' / α' must
  // not come apart, so every replacement colour stays within its fragment's alpha.
  std::mt19937 rng(20);
  for (int pixel = 0; pixel < 20; ++pixel) {
    Fragments fragments;
    for (int k = 0; k < 6; ++k)
      fragments.push_back(fragment(rng, 4.9978f + 0.0006f * float(k % 3), 10, 1e-9f, 1e-6f));
    for (const double d : {1e-7, 1e-3}) {
      const Rgba result = fast(fragments, exact_settings(d, 0.5));
      EXPECT_LT(max_difference(result, reference_composite(fragments, d, 0.5)), 1e-12);
      for (int c = 0; c < 3; ++c) EXPECT_LE(result.c[c], result.a * (1.0 + 1e-4));
    }
  }
}

TEST(MixedOrder, HundredThousandFragmentsInOnePixelAreFinite) {
  std::mt19937 rng(19);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  Fragments fragments;
  for (int k = 0; k < 100000; ++k)
    fragments.push_back(fragment(rng, 1.0f + unit(rng), int32_t(rng() % 100000), 0.0f, 0.01f));
  for (const double epsilon : {0.0, 1.0 / 1024.0}) {
    MixedOrderSettings settings = exact_settings(0.05, 0.5);
    settings.opaque_transmittance = epsilon;
    for (const bool depth_only : {false, true}) {
      const Rgba result = fast(fragments, settings, depth_only);
      for (int c = 0; c < 3; ++c) {
        EXPECT_TRUE(std::isfinite(result.c[c]));
        EXPECT_GE(result.c[c], 0.0);
        EXPECT_LE(result.c[c], result.a + 1e-5);
      }
      EXPECT_GT(result.a, 0.99);
      EXPECT_LE(result.a, 1.0);
    }
  }
}

TEST(MixedOrder, InvalidSettingsAndDepthsThrow) {
  MixedOrderWorkspace workspace;
  const Fragments fragments{{Vec3f(0.1f), 0.2f, 1.0f, 0}, {Vec3f(0.1f), 0.2f, 1.01f, 1}};
  const auto run = [&](double d, double gamma, const Fragments& f) {
    MixedOrderSettings s;
    s.paint_order_window = d;
    s.smoothing = gamma;
    mixed_order_composite(f.data(), f.size(), s, workspace);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const double d : {0.0, -0.1, nan, inf})
    EXPECT_THROW(run(d, 0.5, fragments), std::invalid_argument) << d;
  for (const double gamma : {0.0, -0.5, 1.0001, 2.0, nan})
    EXPECT_THROW(run(0.05, gamma, fragments), std::invalid_argument) << gamma;
  EXPECT_NO_THROW(run(0.05, 1.0, fragments));
  MixedOrderSettings bad_epsilon;
  bad_epsilon.opaque_transmittance = 1.0;
  EXPECT_THROW(validate_mixed_order_settings(bad_epsilon), std::invalid_argument);
  for (const float depth : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    Fragments bad = fragments;
    bad[1].depth = depth;
    EXPECT_THROW(run(0.05, 0.5, bad), std::invalid_argument);
    EXPECT_THROW(depth_only_composite(bad.data(), bad.size(), MixedOrderSettings{}, workspace),
                 std::invalid_argument);
  }
}

TEST(MixedOrder, WindowGrowingWithDepthEqualsItsDefinition) {
  // d(z) = d + b z on pixels at depth 1 .. 1.6: the window there is 1.4 to 2.4 times d at
  // b = 0.05, and up to 20 times at b = 0.9.
  std::mt19937 rng(21);
  const double d = 0.05;
  for (const double growth : {0.05, 0.3, 0.9}) {
    for (int pixel = 0; pixel < 6; ++pixel) {
      const double gamma = pixel % 2 ? 0.5 : 1.0;
      const Fragments fragments = random_pixel(rng, 150 + 20 * pixel, d);
      MixedOrderSettings settings = exact_settings(d, gamma);
      settings.paint_order_window_growth = growth;
      for (const bool depth_only : {false, true})
        EXPECT_LT(max_difference(fast(fragments, settings, depth_only),
                                 reference_composite(fragments, d, gamma, depth_only, growth)),
                  kFastTolerance)
            << "growth " << growth << " pixel " << pixel;
      // The early-out keeps its bound with the growing window too.
      MixedOrderSettings early = settings;
      early.opaque_transmittance = 1e-2;
      EXPECT_LE(max_difference(fast(fragments, early), fast(fragments, settings)), 1e-2 + 1e-6);
    }
  }
}

TEST(MixedOrder, GrowingWindowTurnsDistantSeparationIntoPaintOrder) {
  // Two fragments 0.3 apart at depth 10, the nearer painted first: depth order with d = 0.05,
  // paint order (the later, farther one on top) once d(10) = 0.05 + 0.2 * 10 spans them.
  const Fragments fragments{{Vec3f(0.9f, 0.0f, 0.0f), 0.9f, 10.0f, 0},
                            {Vec3f(0.0f, 0.0f, 0.9f), 0.9f, 10.3f, 1}};
  MixedOrderSettings settings = exact_settings(0.05, 0.5);
  const Rgba constant = fast(fragments, settings);
  settings.paint_order_window_growth = 0.2;
  const Rgba growing = fast(fragments, settings);
  EXPECT_GT(constant.c[0], 0.85);  // red, in front, on top
  EXPECT_LT(constant.c[2], 0.1);
  EXPECT_GT(growing.c[2], 0.85);   // blue, painted later, on top
  EXPECT_LT(growing.c[0], 0.12);   // (pure paint order: 0.9 and 0.09)
}

TEST(MixedOrder, GrowingWindowRejectsItsBadInput) {
  MixedOrderWorkspace workspace;
  MixedOrderSettings settings;
  settings.paint_order_window_growth = 1.0;  // the Lipschitz condition needs b < 1
  EXPECT_THROW(mixed_order_composite(nullptr, 0, settings, workspace), std::invalid_argument);
  settings.paint_order_window_growth = -0.1;
  EXPECT_THROW(mixed_order_composite(nullptr, 0, settings, workspace), std::invalid_argument);
  settings.paint_order_window_growth = 0.5;
  const Fragments behind_camera{{Vec3f(0.5f), 0.5f, -1.0f, 0}};
  EXPECT_THROW(mixed_order_composite(behind_camera.data(), 1, settings, workspace), std::invalid_argument);
}

}  // namespace
}  // namespace impasto
