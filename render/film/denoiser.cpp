#include "render/film/denoiser.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace mien::render {

namespace {

// Rows filtered by one task: a fixed band (not the scheduler's split), so the pixels a task
// reads and the order it adds them in do not depend on the thread count. 16 rows keep the
// patch's 2 * patch_radius extra rows a small share of a band's distance work.
constexpr int kBandRows = 16;

// Guards the colour distance's denominator where both variances are 0 (Rousselle et al. 2012's
// epsilon): equal noise-free pixels get distance 0, different ones a huge distance.
constexpr float kVarianceEpsilon = 1e-10f;

// A pixel's features, each group scaled by 1 / (k_f * sqrt(tau)) so its squared difference is
// its feature distance (Rousselle et al. 2013, eq. 6 without the variance term).
struct Features {
  std::array<float, 3> albedo, normal;
  float log_depth, alpha;
};

float squared(float v) { return v * v; }

float distance(const Features& p, const Features& q) {
  float albedo = 0.0f, normal = 0.0f;
  for (int c = 0; c < 3; ++c) {
    albedo += squared(p.albedo[c] - q.albedo[c]);
    normal += squared(p.normal[c] - q.normal[c]);
  }
  // The largest of the features' distances decides (Rousselle et al. 2013, eq. 7).
  return std::max({albedo, normal, squared(p.log_depth - q.log_depth), squared(p.alpha - q.alpha)});
}

std::vector<Features> scaled_features(const DenoiserInput& in, const DenoiserSettings& s) {
  const std::size_t n = static_cast<std::size_t>(in.width) * in.height;
  const auto scale = [&](float tau) { return 1.0f / (s.feature_k * std::sqrt(tau)); };
  const float sa = scale(s.albedo_tau), sn = scale(s.normal_tau), sd = scale(s.depth_tau), sx = scale(s.alpha_tau);
  std::vector<Features> f(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      f[i].albedo[c] = in.albedo[3 * i + c] * sa;
      f[i].normal[c] = in.normal[3 * i + c] * sn;
    }
    // 1e-6: a zero depth (no camera distance) stays finite.
    f[i].log_depth = std::log(std::max(in.depth[i], 1e-6f)) * sd;
    f[i].alpha = in.alpha[i] * sx;
  }
  return f;
}

// The squared difference of the halves, (A - B)^2 per channel, averaged over a
// (2 r + 1)^2 box clipped to the image. Rows in parallel, each pixel's sum in a fixed order.
std::vector<float> smoothed_difference(const DenoiserInput& in, int r) {
  const int w = in.width, h = in.height;
  std::vector<float> d(3 * static_cast<std::size_t>(w) * h), rows(d.size()), out(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = squared(in.half_a[i] - in.half_b[i]);
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& range) {
    for (int y = range.begin(); y < range.end(); ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c) {
          float sum = 0.0f;
          for (int j = std::max(0, x - r); j <= std::min(w - 1, x + r); ++j) sum += d[3 * (static_cast<std::size_t>(y) * w + j) + c];
          rows[3 * (static_cast<std::size_t>(y) * w + x) + c] = sum;
        }
  });
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& range) {
    for (int y = range.begin(); y < range.end(); ++y) {
      const int y0 = std::max(0, y - r), y1 = std::min(h - 1, y + r);
      for (int x = 0; x < w; ++x) {
        const float count = static_cast<float>((y1 - y0 + 1) * (std::min(w - 1, x + r) - std::max(0, x - r) + 1));
        for (int c = 0; c < 3; ++c) {
          float sum = 0.0f;
          for (int j = y0; j <= y1; ++j) sum += rows[3 * (static_cast<std::size_t>(j) * w + x) + c];
          out[3 * (static_cast<std::size_t>(y) * w + x) + c] = sum / count;
        }
      }
    }
  });
  return out;
}

// Everything the bands share: inputs, per-pixel features and the halves' variances.
struct Frame {
  int width, height;
  std::span<const float> a, b;
  std::vector<float> var_a, var_b;  // RGB, each half's variance
  std::vector<Features> features;
};

// Rousselle et al. 2012, eq. 9: the per-pixel colour distance of p and q in the guide buffer
// u, with its variance v, averaged over the three channels.
float colour_distance(std::span<const float> u, const std::vector<float>& v, std::size_t p, std::size_t q, float k2) {
  float sum = 0.0f;
  for (int c = 0; c < 3; ++c) {
    const float vp = v[3 * p + c], vq = v[3 * q + c];
    sum += (squared(u[3 * p + c] - u[3 * q + c]) - (vp + std::min(vp, vq))) / (kVarianceEpsilon + k2 * (vp + vq));
  }
  return sum / 3.0f;
}

// Filters rows [y_begin, y_end) of both halves into filtered_a / filtered_b (RGB, the band's
// own rows of the image-sized outputs).
void filter_band(const Frame& fr, const DenoiserSettings& s, int y_begin, int y_end, std::vector<float>& filtered_a,
                 std::vector<float>& filtered_b) {
  const int w = fr.width, h = fr.height, f = s.patch_radius, r = s.search_radius;
  const float k2 = s.colour_k * s.colour_k;
  const float patch_area = static_cast<float>((2 * f + 1) * (2 * f + 1));
  const int band = y_end - y_begin, rows = band + 2 * f;  // the band and its patches' rows
  const std::size_t band_pixels = static_cast<std::size_t>(band) * w;
  // Weighted sums of each half and their weights; both start from the centre pixel (weight 1).
  std::vector<float> sum_a(3 * band_pixels), sum_b(3 * band_pixels), weight_a(band_pixels, 1.0f), weight_b(band_pixels, 1.0f);
  for (std::size_t i = 0; i < band_pixels; ++i) {
    const std::size_t p = static_cast<std::size_t>(y_begin) * w + i;
    for (int c = 0; c < 3; ++c) {
      sum_a[3 * i + c] = fr.a[3 * p + c];
      sum_b[3 * i + c] = fr.b[3 * p + c];
    }
  }
  // Per offset: distances from guide A (which weigh B) and from guide B (which weigh A), first
  // per pixel, then summed along each patch row.
  std::vector<float> from_a(w), from_b(w), row_a(static_cast<std::size_t>(rows) * w), row_b(row_a.size());
  for (int oy = -r; oy <= r; ++oy)
    for (int ox = -r; ox <= r; ++ox) {
      if (ox == 0 && oy == 0) continue;
      // Pixels p whose partner q = p + o lies in the image; patches are clamped to this region.
      const int x_lo = std::max(0, -ox), x_hi = std::min(w, w - ox), y_lo = std::max(0, -oy), y_hi = std::min(h, h - oy);
      const int out_lo = std::max(y_begin, y_lo), out_hi = std::min(y_end, y_hi);
      if (x_lo >= x_hi || out_lo >= out_hi) continue;
      const int row_lo = std::max(out_lo - f, y_lo), row_hi = std::min(out_hi + f, y_hi);
      for (int y = row_lo; y < row_hi; ++y) {
        for (int x = x_lo; x < x_hi; ++x) {
          const std::size_t p = static_cast<std::size_t>(y) * w + x, q = static_cast<std::size_t>(y + oy) * w + (x + ox);
          from_a[x] = colour_distance(fr.a, fr.var_a, p, q, k2);
          from_b[x] = colour_distance(fr.b, fr.var_b, p, q, k2);
        }
        float* ra = &row_a[static_cast<std::size_t>(y - (y_begin - f)) * w];
        float* rb = &row_b[static_cast<std::size_t>(y - (y_begin - f)) * w];
        for (int x = x_lo; x < x_hi; ++x) {
          float sa = 0.0f, sb = 0.0f;
          for (int j = x - f; j <= x + f; ++j) {
            const int jc = std::clamp(j, x_lo, x_hi - 1);
            sa += from_a[jc];
            sb += from_b[jc];
          }
          ra[x] = sa;
          rb[x] = sb;
        }
      }
      for (int y = out_lo; y < out_hi; ++y)
        for (int x = x_lo; x < x_hi; ++x) {
          float da = 0.0f, db = 0.0f;
          for (int j = y - f; j <= y + f; ++j) {
            const std::size_t row = static_cast<std::size_t>(std::clamp(j, row_lo, row_hi - 1) - (y_begin - f)) * w;
            da += row_a[row + x];
            db += row_b[row + x];
          }
          const std::size_t p = static_cast<std::size_t>(y) * w + x, q = static_cast<std::size_t>(y + oy) * w + (x + ox);
          const float feature = distance(fr.features[p], fr.features[q]);
          // The smaller of the colour and feature weights (Rousselle et al. 2013, eq. 8):
          // exp(-max) of the distances.
          const float wa = std::exp(-std::max({0.0f, db / patch_area, feature}));  // weighs A, from guide B
          const float wb = std::exp(-std::max({0.0f, da / patch_area, feature}));  // weighs B, from guide A
          const std::size_t i = static_cast<std::size_t>(y - y_begin) * w + x;
          weight_a[i] += wa;
          weight_b[i] += wb;
          for (int c = 0; c < 3; ++c) {
            sum_a[3 * i + c] += wa * fr.a[3 * q + c];
            sum_b[3 * i + c] += wb * fr.b[3 * q + c];
          }
        }
    }
  for (std::size_t i = 0; i < band_pixels; ++i) {
    const std::size_t p = static_cast<std::size_t>(y_begin) * w + i;
    for (int c = 0; c < 3; ++c) {
      filtered_a[3 * p + c] = sum_a[3 * i + c] / weight_a[i];
      filtered_b[3 * p + c] = sum_b[3 * i + c] / weight_b[i];
    }
  }
}

}  // namespace

DenoiserOutput denoise(const DenoiserInput& in, const DenoiserSettings& s) {
  const std::size_t n = static_cast<std::size_t>(std::max(in.width, 0)) * static_cast<std::size_t>(std::max(in.height, 0));
  if (n == 0 || in.half_a.size() != 3 * n || in.half_b.size() != 3 * n || in.albedo.size() != 3 * n ||
      in.normal.size() != 3 * n || in.depth.size() != n || in.alpha.size() != n)
    throw std::invalid_argument("denoise: buffers do not match the image's size");
  if (s.search_radius < 0 || s.patch_radius < 0 || s.variance_radius < 0 || !(s.colour_k > 0.0f) ||
      !(s.feature_k > 0.0f) || !(s.albedo_tau > 0.0f) || !(s.normal_tau > 0.0f) || !(s.depth_tau > 0.0f) ||
      !(s.alpha_tau > 0.0f) || !(in.a_share > 0.0f && in.a_share < 1.0f))
    throw std::invalid_argument("denoise: settings out of range");

  // (A - B)^2 estimates sigma^2 (1 / n_A + 1 / n_B) for a sample variance sigma^2; with
  // n_A = a N: var(A) = sigma^2 / n_A = (1 - a) (A - B)^2, var(B) = a (A - B)^2, and the
  // mean of all N samples a A + (1 - a) B has a (1 - a) (A - B)^2.
  const float a = in.a_share;
  const std::vector<float> difference = smoothed_difference(in, s.variance_radius);
  Frame fr{in.width, in.height, in.half_a, in.half_b, std::vector<float>(3 * n), std::vector<float>(3 * n),
           scaled_features(in, s)};
  DenoiserOutput out{std::vector<float>(3 * n), std::vector<float>(3 * n)};
  for (std::size_t i = 0; i < 3 * n; ++i) {
    fr.var_a[i] = (1.0f - a) * difference[i];
    fr.var_b[i] = a * difference[i];
    out.variance[i] = a * (1.0f - a) * difference[i];
  }

  std::vector<float> filtered_a(3 * n), filtered_b(3 * n);
  const int bands = (in.height + kBandRows - 1) / kBandRows;
  tbb::parallel_for(tbb::blocked_range<int>(0, bands, 1), [&](const tbb::blocked_range<int>& range) {
    for (int band = range.begin(); band < range.end(); ++band)
      filter_band(fr, s, band * kBandRows, std::min(in.height, (band + 1) * kBandRows), filtered_a, filtered_b);
  });
  for (std::size_t i = 0; i < 3 * n; ++i) out.colour[i] = a * filtered_a[i] + (1.0f - a) * filtered_b[i];
  return out;
}

void denoise_frame(FrameImage& image, int samples_per_pixel, const DenoiserSettings& settings) {
  const std::size_t n = image.pixel_count();
  if (image.beauty_even.size() != 3 * n)
    throw std::invalid_argument("denoise_frame: the frame has no half buffer (IntegratorSettings::half_buffers)");
  if (samples_per_pixel < 2) {
    image.beauty_even.clear();
    return;
  }
  // The even-numbered samples are ceil(N / 2) of N; the odd ones' mean follows from the whole.
  const int even_count = (samples_per_pixel + 1) / 2, odd_count = samples_per_pixel / 2;
  const float spp = static_cast<float>(samples_per_pixel);
  std::vector<float> odd(3 * n);
  for (std::size_t i = 0; i < odd.size(); ++i)
    odd[i] = (spp * image.beauty[i] - static_cast<float>(even_count) * image.beauty_even[i]) / static_cast<float>(odd_count);
  DenoiserInput in;
  in.width = image.width;
  in.height = image.height;
  in.half_a = image.beauty_even;
  in.half_b = odd;
  in.a_share = static_cast<float>(even_count) / spp;
  in.albedo = image.albedo;
  in.normal = image.normal;
  in.depth = image.depth;
  in.alpha = image.alpha;
  DenoiserOutput out = denoise(in, settings);
  image.noisy_beauty = std::move(image.beauty);
  image.beauty = std::move(out.colour);
  image.beauty_variance = std::move(out.variance);
  image.beauty_even.clear();
  image.beauty_even.shrink_to_fit();
}

}  // namespace mien::render
