#pragma once
// Feature-guided non-local-means denoising of a frame's beauty (docs/render.md, "Denoising"),
// after Rousselle, Knaus & Zwicker 2012 ("Adaptive rendering with non-local means filtering",
// SIGGRAPH Asia: the colour distance normalised by variance, the dual-buffer cross-filtering)
// and Rousselle, Manzi & Zwicker 2013 ("Robust denoising using feature and color information",
// Pacific Graphics: the feature weights, the minimum of colour and feature weights).
//
// The path tracer's samples split into two halves (even- and odd-numbered, so independent
// noise with the same mean); the squared difference of their means estimates the variance,
// smoothed over a small box. Each half is filtered with weights computed from the OTHER half,
// so a weight never correlates with the noise of the value it averages (that correlation is
// the plain NL-means' bias); the result is the two filtered halves weighted by their samples.
//
// Patch distances by the box-filter trick (per offset, the per-pixel distances summed along
// rows and down columns with running sums: O(1) a pixel-offset whatever the patch's size),
// equal to the direct sums to float rounding. Deterministic: a pure function of the buffers;
// rows are filtered in fixed bands, each pixel accumulated by one task in a fixed order of
// offsets, so the output is bit-identical for any thread count.
#include <span>
#include <vector>

#include "render/integrator/frame_image.h"

namespace mien::render {

struct DenoiserSettings {
  // A 15x15 search window and 7x7 patches: Rousselle et al. 2012's r = 7 (their 15x15 window)
  // and f = 3; Cycles 2.79's default radius of 8 is about the same.
  int search_radius = 7;
  int patch_radius = 3;
  // Colour weights' sensitivity k_c (larger: more smoothing): Rousselle et al. 2013's 0.45.
  float colour_k = 0.45f;
  // Feature weights' sensitivity k_f: Rousselle et al. 2013's 0.6.
  float feature_k = 0.6f;
  // Feature distances are normalised by these squared scales (the features are noise-free
  // here: averaged over a pixel's samples, depth from its centre ray, so no variance term).
  // Albedo and normals 1e-2 (an albedo difference of 0.1, or normals 5.7 degrees apart, give
  // a distance of 1 / k_f^2): the paper's 1e-3 kept the skin maps' own pore-scale variation
  // from being averaged and left 9.4 code values RMS of a 16-sample eye close-up's 13.2, 1e-2
  // 6.8, 3e-2 6.5 (docs/BENCHMARKS.md, "The denoiser"); 1e-2 keeps more of the edges. Alpha the
  // paper's 1e-3 (coverage 0.03 apart). Depth as log depth, so a relative difference, 1e-4
  // (1 % of the camera distance: 1 cm at a metre, where the head's own relief on one side of a
  // silhouette is several cm).
  float albedo_tau = 1e-2f;
  float normal_tau = 1e-2f;
  float depth_tau = 1e-4f;
  float alpha_tau = 1e-3f;
  // The variance estimate (one degree of freedom a pixel) averaged over a 7x7 box: 49 pixels
  // bring its relative error to about 20 %, Rousselle et al. 2012 smooth theirs the same way.
  int variance_radius = 3;
};

struct DenoiserInput {
  int width = 0;
  int height = 0;
  // RGB, row-major: the means of two disjoint halves of each pixel's samples; half_a holds
  // the share a_share of the samples (0.5 for an even count).
  std::span<const float> half_a, half_b;
  float a_share = 0.5f;
  std::span<const float> albedo;  // RGB
  std::span<const float> normal;  // XYZ, unit or 0
  std::span<const float> depth;   // camera distance, > 0
  std::span<const float> alpha;   // coverage
};

struct DenoiserOutput {
  std::vector<float> colour;    // RGB, denoised
  std::vector<float> variance;  // RGB, the estimated variance of the noisy pixel mean (smoothed)
};

// One dual-buffer pass: each half filtered with NL-means weights whose colour distances come
// from the OTHER half (its values `a` or `b` and their variances), and whose feature
// distances come from `in`'s features. All RGB, the image's size. Besides each filtered half,
// the sum of the weights of each pixel's window (the centre's weight is 1): the filtered
// value's derivative with respect to its own noisy input is 1 / weight, which the error
// estimate needs (Stein's unbiased risk estimate).
struct CrossFiltered {
  std::vector<float> a, b;                 // RGB
  std::vector<float> weight_a, weight_b;   // one a pixel
};
CrossFiltered cross_filter(const DenoiserInput& in, std::span<const float> a, std::span<const float> b,
                           std::span<const float> var_a, std::span<const float> var_b,
                           const DenoiserSettings& settings = {});

// Throws std::invalid_argument when the buffers disagree with the size or the settings are
// out of range (radii < 0, k <= 0, tau <= 0, a_share outside (0, 1)).
DenoiserOutput denoise(const DenoiserInput& input, const DenoiserSettings& settings = {});

// Denoises image.beauty, traced with `samples_per_pixel` samples and beauty_even filled
// (IntegratorSettings::half_buffers): the beauty as traced moves to noisy_beauty, the variance
// goes to beauty_variance and beauty_even is released. With one sample there is no second
// half: the image is left as traced. Throws std::invalid_argument when beauty_even is missing.
void denoise_frame(FrameImage& image, int samples_per_pixel, const DenoiserSettings& settings = {});

}  // namespace mien::render
