#pragma once
// The reconstruction filter, applied by filter importance sampling (pbrt-v4's FilterSampler,
// Cycles' filter table): each camera sample's film position is drawn from the filter around
// its pixel's centre and counts with weight 1 in that pixel alone. A pixel is then the
// filter-weighted average of the image around it, and it is accumulated by one task in sample
// order, so frames stay bit-identical whatever the thread count (nothing is splatted into
// neighbours).
//
// The filter is the separable four-term Blackman-Harris window (Harris 1978) over `width`
// pixels: f(x) f(y), f(x) = a0 - a1 cos(t) + a2 cos(2t) - a3 cos(3t), t = 2 pi (x / width + 1/2),
// |x| <= width / 2. Its offsets are drawn per axis from one uniform number each, by inverting
// the CDF of the window tabulated as a piecewise-linear density, so the sampler's
// stratification of a pixel carries over to the film.
#include <array>
#include <vector>

#include "render/scene/camera.h"  // kDefaultPixelFilterWidth

namespace mien::render {

class PixelFilter {
 public:
  // Harris 1978, Table 1: the minimum four-term Blackman-Harris window (-92 dB side lobes).
  static constexpr std::array<double, 4> kCoefficients = {0.35875, 0.48829, 0.14128, 0.01168};

  // width in pixels, > 0 (SceneDescription bounds it to [1, 8]).
  explicit PixelFilter(float width = kDefaultPixelFilterWidth);
  float width() const { return width_; }
  // The offset from the pixel's centre, in pixels, for a uniform u in [0, 1).
  float sample(float u) const;
  // The window's value, normalised to integrate to 1 over the line.
  double density(double x) const;
  // Its variance along one axis, px^2: width^2 (a0/12 - a1/(2 pi^2) + a2/(8 pi^2) - a3/(18 pi^2)) / a0.
  double variance() const;

 private:
  float width_;
  std::vector<float> density_;  // at the table's nodes, unnormalised
  std::vector<float> cdf_;      // the piecewise-linear density's integral up to each node
  // Per bucket of u (kSegments of them), the segment holding the bucket's lowest u: where
  // sample()'s search starts (a guide table, as Chen & Asau 1974's, in place of a binary search
  // whose mispredicted branches cost about 4 % of a preview frame).
  std::vector<int> guide_;
  int segment_of(float target, int start) const;
};

}  // namespace mien::render
