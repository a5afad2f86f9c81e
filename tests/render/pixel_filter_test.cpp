// The Blackman-Harris reconstruction filter: its sampled offsets follow the window's shape, a
// rendered edge spreads by the window's CDF, and frames stay identical for any thread count.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "render/integrator/pixel_filter.h"
#include "render/integrator/sampler.h"
#include "test_util.h"

namespace mien::render {
namespace {

// The window's CDF over [-width/2, width/2] integrated in closed form here (the filter
// tabulates a piecewise-linear density instead): with t = 2 pi (x / width + 1/2),
// F = (a0 t - a1 sin t + a2 sin 2t / 2 - a3 sin 3t / 3) / (2 pi a0).
double window_cdf(double x, double width) {
  const double a0 = 0.35875, a1 = 0.48829, a2 = 0.14128, a3 = 0.01168;
  x = std::clamp(x, -0.5 * width, 0.5 * width);
  const double t = 2.0 * std::numbers::pi * (x / width + 0.5);
  return (a0 * t - a1 * std::sin(t) + a2 * std::sin(2.0 * t) / 2.0 - a3 * std::sin(3.0 * t) / 3.0) /
         (2.0 * std::numbers::pi * a0);
}

double window_quantile(double p, double width) {
  double lo = -0.5 * width, hi = 0.5 * width;
  for (int i = 0; i < 60; ++i) ((window_cdf(0.5 * (lo + hi), width) < p) ? lo : hi) = 0.5 * (lo + hi);
  return 0.5 * (lo + hi);
}

// Offsets drawn as the renderer draws them (the first two dimensions of each pixel's Sobol
// stream, 256 pixels x 256 samples) fall into 32 bins of equal probability under the window
// as often as they should: chi-square below its 0.1 % point for 31 degrees of freedom (61.10).
TEST(PixelFilter, SampledOffsetsFollowTheWindow) {
  constexpr int kBins = 32, kPixels = 256, kSamples = 256;
  for (const float width : {1.5f, 3.0f, 6.0f}) {
    const PixelFilter filter(width);
    std::vector<double> edges;
    for (int b = 1; b < kBins; ++b) edges.push_back(window_quantile(static_cast<double>(b) / kBins, width));
    for (int axis = 0; axis < 2; ++axis) {
      std::vector<int> count(kBins, 0);
      for (int p = 0; p < kPixels; ++p)
        for (int s = 0; s < kSamples; ++s) {
          SampleStream rng(0, p, 7, s);
          const float u0 = rng.next(), u1 = rng.next();
          const float x = filter.sample(axis == 0 ? u0 : u1);
          ASSERT_LE(std::abs(x), 0.5f * width);
          ++count[std::upper_bound(edges.begin(), edges.end(), x) - edges.begin()];
        }
      const double expected = static_cast<double>(kPixels) * kSamples / kBins;
      double chi2 = 0.0;
      for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
      EXPECT_LT(chi2, 61.10) << "width " << width << " axis " << axis;
    }
  }
}

TEST(PixelFilter, DensityAndVarianceAreTheNormalisedWindow) {
  for (const float width : {1.5f, 3.0f, 6.0f}) {
    const PixelFilter filter(width);
    double mass = 0.0, second = 0.0;
    const int n = 20000;
    const double h = width / n;
    for (int i = 0; i < n; ++i) {
      const double x = -0.5 * width + (i + 0.5) * h;
      mass += filter.density(x) * h;
      second += x * x * filter.density(x) * h;
      EXPECT_NEAR(filter.density(x) * h, window_cdf(x + 0.5 * h, width) - window_cdf(x - 0.5 * h, width), 1e-9);
    }
    EXPECT_NEAR(mass, 1.0, 1e-6);
    EXPECT_NEAR(filter.variance(), second, 1e-6 * width * width);
    EXPECT_EQ(filter.density(0.51 * width), 0.0);
  }
}

// A pinhole's image of a half-plane edge at the image's centre line: each column's alpha is
// the probability that a sample of its pixel lands past the edge, 1 - F(edge - centre).
TEST(PixelFilter, RenderedEdgeSpreadsByTheWindow) {
  const int w = 48, h = 4, spp = 64;
  Lens pinhole;
  for (const float width : {1.5f, 3.0f, 6.0f}) {
    const std::vector<double> alpha = testing::edge_profile(pinhole, 1.0f, w, h, spp, width);
    for (int x = 0; x < w; ++x)
      EXPECT_NEAR(alpha[x], 1.0 - window_cdf(0.5 * w - (x + 0.5), width), 0.02) << "width " << width << " column " << x;
  }
  // The edge's spread grows with the width as computed: the variance of the profile's
  // differences less the columns' 1/12 px^2 (exact to 10^-4 for windows 4.5 px and wider, whose
  // spectrum at 1 cycle per pixel is nil) is the window's variance, width^2 x 0.0192.
  double previous = 0.0;
  for (const float width : {4.5f, 6.0f, 8.0f}) {
    const std::vector<double> alpha = testing::edge_profile(pinhole, 1.0f, w, 16, 128, width);
    double sum = 0.0, mean = 0.0, second = 0.0;
    for (int x = 0; x + 1 < w; ++x) {
      const double d = alpha[x + 1] - alpha[x], at = x + 0.5;
      sum += d;
      mean += d * at;
      second += d * at * at;
    }
    mean /= sum;
    const double variance = second / sum - mean * mean - 1.0 / 12.0;
    std::printf("width %.1f: variance %.4f, window %.4f\n", width, variance, PixelFilter(width).variance());
    EXPECT_NEAR(variance, PixelFilter(width).variance(), 0.03 * PixelFilter(width).variance()) << "width " << width;
    EXPECT_GT(variance, previous);
    previous = variance;
  }
}

// The filter moves samples across pixel borders but each still counts in its own pixel only:
// a wide filter's frame is bit-identical on one and two threads.
TEST(PixelFilter, FrameIsBitIdenticalAcrossThreadCounts) {
  Lens lens;
  lens.f_stop = 2.0f;
  const auto render = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return testing::edge_profile(lens, 0.5f, 32, 8, 8, 6.0f);
  };
  EXPECT_EQ(render(1), render(2));
}

TEST(PixelFilter, RefusesANonPositiveWidth) {
  EXPECT_THROW(PixelFilter(0.0f), std::invalid_argument);
  EXPECT_THROW(PixelFilter(-1.0f), std::invalid_argument);
}

}  // namespace
}  // namespace mien::render
