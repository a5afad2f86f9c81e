#include "render/integrator/pixel_filter.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mien::render {

namespace {
// Table nodes over the width: the piecewise-linear density differs from the window by
// (width / 256)^2 / 8 times its curvature, under 10^-4 of its peak at any width used.
constexpr int kSegments = 256;
}  // namespace

PixelFilter::PixelFilter(float width) : width_(width) {
  if (!(width > 0.0f && std::isfinite(width))) throw std::invalid_argument("PixelFilter: width must be finite and > 0");
  density_.resize(kSegments + 1);
  cdf_.resize(kSegments + 1);
  const double h = static_cast<double>(width) / kSegments;
  double cdf = 0.0;
  for (int i = 0; i <= kSegments; ++i) {
    density_[i] = static_cast<float>(density(-0.5 * width + i * h));
    if (i > 0) cdf += 0.5 * h * (static_cast<double>(density_[i - 1]) + density_[i]);
    cdf_[i] = static_cast<float>(cdf);
  }
  guide_.resize(kSegments);
  for (int b = 0; b < kSegments; ++b)
    guide_[b] = segment_of(static_cast<float>(b) / kSegments * cdf_.back(), b > 0 ? guide_[b - 1] : 0);
}

// The segment i in [0, kSegments) whose integral holds `target`: the first node past 0 whose
// cdf exceeds it, less one (the last segment where none does), searched from segment `start`
// either way, so the answer is exact whatever `start` is.
int PixelFilter::segment_of(float target, int start) const {
  int i = start;
  while (i > 0 && cdf_[i] > target) --i;
  while (i + 1 < kSegments && !(cdf_[i + 1] > target)) ++i;
  return i;
}

double PixelFilter::density(double x) const {
  const double w = width_;
  if (std::abs(x) > 0.5 * w) return 0.0;
  const auto& a = kCoefficients;
  const double t = 2.0 * std::numbers::pi * (x / w + 0.5);
  return (a[0] - a[1] * std::cos(t) + a[2] * std::cos(2.0 * t) - a[3] * std::cos(3.0 * t)) / (a[0] * w);
}

double PixelFilter::variance() const {
  const auto& a = kCoefficients;
  const double pi2 = std::numbers::pi * std::numbers::pi;
  const double w = width_;
  return w * w * (a[0] / 12.0 - a[1] / (2.0 * pi2) + a[2] / (8.0 * pi2) - a[3] / (18.0 * pi2)) / a[0];
}

float PixelFilter::sample(float u) const {
  const float target = u * cdf_.back();
  // The segment [i, i + 1] whose integral holds the target.
  const int i = segment_of(target, guide_[std::min(static_cast<int>(u * kSegments), kSegments - 1)]);
  const float h = width_ / kSegments;
  // Inside it the density is a + b s over s in [0, 1] (in units of h): solve a s + b s^2 / 2 = q
  // in the form that stays exact where a or b vanish.
  const float a = density_[i], b = density_[i + 1] - density_[i];
  const float q = (target - cdf_[i]) / h;
  const float root = std::sqrt(std::max(a * a + 2.0f * b * q, 0.0f));
  const float s = a + root > 0.0f ? std::clamp(2.0f * q / (a + root), 0.0f, 1.0f) : 0.0f;
  return -0.5f * width_ + (static_cast<float>(i) + s) * h;
}

}  // namespace mien::render
