#include "stroke/canvas_texture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <vector>

namespace impasto {
namespace {

using Complex = std::complex<double>;

// E = sum_i |T(p_i) - r_i|^2 for a similarity T (rotation, scale, translation).
double energy(const Similarity2D& t, const std::vector<Vec2>& current,
              const std::vector<Vec2>& reference) {
  double e = 0.0;
  for (size_t i = 0; i < current.size(); ++i) {
    const Vec2 d = t.apply(current[i]) - reference[i];
    e += glm::dot(d, d);
  }
  return e;
}

TEST(Similarity2D, FitRecoversExactSimilarity) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Complex z = std::polar(0.1 + 3.0 * (u(rng) + 1.0), M_PI * u(rng));
    const Vec2 t(200.0 * u(rng), 200.0 * u(rng));
    const int n = 2 + int(rng() % 20);
    std::vector<Vec2> current(static_cast<size_t>(n)), reference(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      current[size_t(i)] = Vec2(500.0 * u(rng), 500.0 * u(rng));
      const Complex q = z * Complex(current[size_t(i)].x, current[size_t(i)].y);
      reference[size_t(i)] = Vec2(q.real(), q.imag()) + t;
    }
    const Similarity2D fit = fit_similarity(current.data(), reference.data(), n);
    EXPECT_NEAR(fit.z.real(), z.real(), 1e-9 * std::abs(z));
    EXPECT_NEAR(fit.z.imag(), z.imag(), 1e-9 * std::abs(z));
    for (int i = 0; i < n; ++i) {
      const Vec2 mapped = fit.apply(current[size_t(i)]);
      EXPECT_NEAR(mapped.x, reference[size_t(i)].x, 1e-9 * 1000.0);
      EXPECT_NEAR(mapped.y, reference[size_t(i)].y, 1e-9 * 1000.0);
    }
    // Any other point follows the same similarity.
    const Vec2 x(37.0, -81.0);
    const Complex q = z * Complex(x.x, x.y);
    EXPECT_LT(glm::length(fit.apply(x) - (Vec2(q.real(), q.imag()) + t)), 1e-9 * 1000.0);
  }
}

TEST(Similarity2D, FitIsLeastSquaresOptimumForNoisyPoints) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 3 + int(rng() % 15);
    std::vector<Vec2> current(static_cast<size_t>(n)), reference(static_cast<size_t>(n));
    const Complex z = std::polar(1.5, 0.7);
    for (int i = 0; i < n; ++i) {
      current[size_t(i)] = Vec2(100.0 * u(rng), 100.0 * u(rng));
      const Complex q = z * Complex(current[size_t(i)].x, current[size_t(i)].y);
      reference[size_t(i)] = Vec2(q.real(), q.imag()) + Vec2(10.0, -4.0) +
                             Vec2(20.0 * u(rng), 20.0 * u(rng));  // noise
    }
    const Similarity2D fit = fit_similarity(current.data(), reference.data(), n);
    const double e = energy(fit, current, reference);
    EXPECT_GT(e, 0.0);
    for (const Complex dz : {Complex(1e-3, 0), Complex(-1e-3, 0), Complex(0, 1e-3),
                             Complex(0, -1e-3), Complex(1e-2, 1e-2), Complex(-1e-2, 5e-3)}) {
      Similarity2D perturbed = fit;
      perturbed.z += dz;
      EXPECT_GT(energy(perturbed, current, reference), e) << dz;
    }
    for (const Vec2 dt : {Vec2(1e-2, 0.0), Vec2(0.0, -1e-2), Vec2(0.3, 0.3)}) {
      Similarity2D moved = fit;
      moved.reference_centroid += dt;
      EXPECT_GT(energy(moved, current, reference), e) << dt.x << "," << dt.y;
    }
  }
}

TEST(Similarity2D, DegenerateInputIsATranslation) {
  const Vec2 one_current[] = {Vec2(3.0, 4.0)}, one_reference[] = {Vec2(-1.0, 7.0)};
  const Similarity2D single = fit_similarity(one_current, one_reference, 1);
  EXPECT_EQ(single.z, Complex(1.0, 0.0));
  EXPECT_LT(glm::length(single.apply(Vec2(3.0, 4.0)) - Vec2(-1.0, 7.0)), 1e-12);
  const Vec2 same[] = {Vec2(2.0, 2.0), Vec2(2.0, 2.0), Vec2(2.0, 2.0)};
  const Vec2 spread[] = {Vec2(0.0, 0.0), Vec2(1.0, 0.0), Vec2(5.0, 3.0)};
  const Similarity2D collapsed = fit_similarity(same, spread, 3);
  EXPECT_EQ(collapsed.z, Complex(1.0, 0.0));
  EXPECT_LT(glm::length(collapsed.apply(Vec2(2.0, 2.0)) - Vec2(2.0, 1.0)), 1e-12);
  EXPECT_EQ(fit_similarity(nullptr, nullptr, 0).z, Complex(1.0, 0.0));
}

Similarity2D some_similarity() {
  Similarity2D s;
  s.z = std::polar(2.5, 2.0);  // |z| = 2.5, rotated by 2 rad
  s.current_centroid = Vec2(10.0, 20.0);
  s.reference_centroid = Vec2(-3.0, 4.0);
  return s;
}

TEST(CanvasTextureMapping, ScaleFadesLinearlyFromFittedToWidthScale) {
  const Similarity2D fitted = some_similarity();
  const double s = 0.8;
  const CanvasFadeRanges ranges;  // thesis: 0.7, 0.9, 0.85, 0.95
  for (double delta = 0.0; delta <= 1.0 + 1e-12; delta += 0.01) {
    const CanvasTextureMapping m = fade_canvas_mapping(fitted, delta, s, ranges);
    const double magnitude = std::abs(m.rotated.z);
    if (delta <= 0.7) {
      EXPECT_EQ(m.rotated.z, fitted.z) << delta;
    } else if (delta >= 0.9) {
      EXPECT_NEAR(magnitude, s, 1e-12) << delta;
    } else {
      const double t = (delta - 0.7) / 0.2;
      EXPECT_NEAR(magnitude, (1.0 - t) * 2.5 + t * s, 1e-12) << delta;
    }
    // z' = f(delta) z keeps the rotation; z'' = |z'| has none; centroids are kept.
    EXPECT_NEAR(std::arg(m.rotated.z), 2.0, 1e-12);
    EXPECT_NEAR(m.scale_only.z.real(), magnitude, 1e-12);
    EXPECT_EQ(m.scale_only.z.imag(), 0.0);
    EXPECT_EQ(m.rotated.current_centroid, fitted.current_centroid);
    EXPECT_EQ(m.scale_only.reference_centroid, fitted.reference_centroid);
  }
}

TEST(CanvasTextureMapping, ScaleOnlyWeightRampsBetweenGammas) {
  const Similarity2D fitted = some_similarity();
  const CanvasFadeRanges ranges;
  for (double delta = 0.0; delta <= 1.0 + 1e-12; delta += 0.005) {
    const float w = fade_canvas_mapping(fitted, delta, 1.0, ranges).scale_only_weight;
    if (delta <= 0.85)
      EXPECT_EQ(w, 0.0f) << delta;
    else if (delta >= 0.95)
      EXPECT_EQ(w, 1.0f) << delta;
    else
      EXPECT_NEAR(w, (delta - 0.85) / 0.1, 1e-6) << delta;
  }
  // Other ranges are honoured.
  const CanvasFadeRanges custom{0.2, 0.4, 0.5, 0.6};
  EXPECT_NEAR(fade_canvas_mapping(fitted, 0.55, 1.0, custom).scale_only_weight, 0.5f, 1e-6f);
  EXPECT_NEAR(std::abs(fade_canvas_mapping(fitted, 0.3, 1.0, custom).rotated.z), 1.75, 1e-12);
}

ImageFloat random_alpha(int size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  ImageFloat alpha(size, size);
  for (size_t i = 0; i < alpha.pixel_count(); ++i) alpha.data()[i] = u(rng);
  return alpha;
}

TEST(CanvasTexture, RepeatsEveryTile) {
  const double tile = 40.0;
  const ImageFloat alpha = random_alpha(16, 5);
  const CanvasTexture canvas = CanvasTexture::from_alpha(alpha, tile);
  // Texel centres land on texel values.
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      EXPECT_NEAR(canvas.sample(Vec2((x + 0.5) * tile / 16.0, (y + 0.5) * tile / 16.0)),
                  alpha.at(x, y), 1e-5f);
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(0.0, tile);
  for (int i = 0; i < 200; ++i) {
    const Vec2 p(u(rng), u(rng));
    const float a = canvas.sample(p);
    EXPECT_NEAR(canvas.sample(p + Vec2(tile, 0.0)), a, 1e-4f);
    EXPECT_NEAR(canvas.sample(p + Vec2(0.0, tile)), a, 1e-4f);
    EXPECT_NEAR(canvas.sample(p - Vec2(3.0 * tile, 2.0 * tile)), a, 1e-4f);
  }
  // Not constant within a tile (the repetition is not trivially true).
  EXPECT_NE(canvas.sample(Vec2(1.0, 1.0)), canvas.sample(Vec2(tile / 2.0, 1.0)));
}

TEST(CanvasTexture, AlphaBlendsRotatedAndScaleOnlyLookups) {
  const CanvasTexture canvas = CanvasTexture::from_alpha(random_alpha(8, 7), 24.0);
  const Similarity2D fitted = some_similarity();
  const Vec2 pixel(13.3, 27.9);
  for (const double delta : {0.5, 0.9, 0.99}) {
    const CanvasTextureMapping m = fade_canvas_mapping(fitted, delta, 1.3, CanvasFadeRanges());
    const float a_rotated = canvas.sample(m.rotated.apply(pixel));
    const float a_scale = canvas.sample(m.scale_only.apply(pixel));
    const float w = m.scale_only_weight;
    EXPECT_NEAR(canvas.alpha(m, pixel), (1.0f - w) * a_rotated + w * a_scale, 1e-6f) << delta;
  }
}

TEST(CanvasTexture, InvalidInputThrows) {
  EXPECT_THROW(CanvasTexture::from_alpha(ImageFloat(), 10.0), std::invalid_argument);
  EXPECT_THROW(CanvasTexture::from_alpha(ImageFloat(4, 4, 1.0f), 0.0), std::invalid_argument);
  EXPECT_THROW(CanvasTexture::from_alpha(ImageFloat(4, 4, 1.0f), std::nan("")),
               std::invalid_argument);
  const std::string path = "/nonexistent/canvas_paper.png";
  try {
    CanvasTexture::from_file(path, 10.0);
    FAIL() << "from_file read a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace impasto
