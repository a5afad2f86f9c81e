#include "render/film/denoiser.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <bit>
#include <stdexcept>

namespace mien::render {

namespace {

// Rows filtered by one task: a fixed band (not the scheduler's split), so the pixels a task
// reads and the order it adds them in do not depend on the thread count. 32 rows keep the
// patch's 2 * patch_radius extra rows of distances a fifth of a band's, and a 480x270 frame
// still has 9 bands for the threads to share.
constexpr int kBandRows = 32;

// Guards the colour distance's denominator where both variances are 0 (Rousselle et al. 2012's
// epsilon): equal noise-free pixels get distance 0, different ones a huge distance.
constexpr float kVarianceEpsilon = 1e-10f;

float squared(float v) { return v * v; }

// A pixel's features as planes (albedo RGB, normal XYZ, log depth, alpha), each group scaled by
// 1 / (k_f * sqrt(tau)) so its squared difference is its feature distance (Rousselle et al.
// 2013, eq. 6 without the variance term).
using FeaturePlanes = std::array<std::vector<float>, 8>;

FeaturePlanes scaled_features(const DenoiserInput& in, const DenoiserSettings& s) {
  const std::size_t n = static_cast<std::size_t>(in.width) * in.height;
  const auto scale = [&](float tau) { return 1.0f / (s.feature_k * std::sqrt(tau)); };
  const float sa = scale(s.albedo_tau), sn = scale(s.normal_tau), sd = scale(s.depth_tau), sx = scale(s.alpha_tau);
  FeaturePlanes f;
  for (auto& plane : f) plane.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      f[c][i] = in.albedo[3 * i + c] * sa;
      f[3 + c][i] = in.normal[3 * i + c] * sn;
    }
    // 1e-6: a zero depth (no camera distance) stays finite.
    f[6][i] = std::log(std::max(in.depth[i], 1e-6f)) * sd;
    f[7][i] = in.alpha[i] * sx;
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

// A pass's buffers, one plane a channel so that a row's pixels are contiguous.
struct Planes {
  std::array<std::vector<float>, 3> c;
};

Planes planar(std::span<const float> rgb) {
  const std::size_t n = rgb.size() / 3;
  Planes p;
  for (int c = 0; c < 3; ++c) {
    p.c[c].resize(n);
    for (std::size_t i = 0; i < n; ++i) p.c[c][i] = rgb[3 * i + c];
  }
  return p;
}

// Everything the bands share: the halves, their variances and the scaled features, as planes.
struct Pass {
  int width, height;
  Planes a, b, var_a, var_b;
  FeaturePlanes features;
};

// e^x for x <= 0, as exp2 of an integer part (the float's exponent bits) and a polynomial of
// the remainder, so the weights' loop vectorises. Degree 6 on |x ln 2| <= ln 2 / 2 leaves
// 1.2e-7 relative, std::exp's own rounding; below -87 (e^-87 = 1.6e-38, the smallest normal
// float) it returns 0 where std::exp returns a denormal, against a weight sum of at least 1.
inline float exp_nonpositive(float x) {
  const float t = std::max(x, -87.0f) * 1.44269504f;  // log2(e)
  const int k = static_cast<int>(t - 0.5f);            // rounds to nearest for t <= 0
  const float f = (t - static_cast<float>(k)) * 0.693147181f;  // in [-ln2 / 2, ln2 / 2]
  const float p = 1.0f + f * (1.0f + f * (0.5f + f * (1.0f / 6 + f * (1.0f / 24 + f * (1.0f / 120 + f * (1.0f / 720))))));
  const float scale = std::bit_cast<float>(static_cast<std::uint32_t>(k + 127) << 23);
  return x < -87.0f ? 0.0f : p * scale;
}

// Per offset, the per-pixel colour distances (Rousselle et al. 2012, eq. 9) are box-filtered
// separably into patch distances with running sums, O(1) a pixel whatever the patch radius.
// The running sums are doubles, so adding and later subtracting a large distance leaves no
// trace in its neighbours' sums; a pixel's distance is capped where, whatever the others in its
// patch (each >= -1 / k_c^2), the patch's weight underflows to 0 anyway (mean above 104), so
// the cap changes no weight and keeps the sums' magnitudes bounded.
void filter_band(const Pass& ps, const DenoiserSettings& s, int y_begin, int y_end, CrossFiltered& out) {
  const int w = ps.width, h = ps.height, f = s.patch_radius, r = s.search_radius;
  const float k2 = s.colour_k * s.colour_k;
  const float patch_area = static_cast<float>((2 * f + 1) * (2 * f + 1));
  const float inv_patch_area = 1.0f / patch_area;
  const float cap = patch_area * (104.0f + 1.0f / k2);
  const int band = y_end - y_begin, rows = band + 2 * f;  // the band and its patches' rows
  const std::size_t band_pixels = static_cast<std::size_t>(band) * w, first = static_cast<std::size_t>(y_begin) * w;
  // Weighted sums of each half and their weights; both start from the centre pixel (weight 1).
  std::array<std::vector<float>, 3> sum_a, sum_b;
  for (int c = 0; c < 3; ++c) {
    sum_a[c].assign(ps.a.c[c].begin() + static_cast<std::ptrdiff_t>(first), ps.a.c[c].begin() + static_cast<std::ptrdiff_t>(first + band_pixels));
    sum_b[c].assign(ps.b.c[c].begin() + static_cast<std::ptrdiff_t>(first), ps.b.c[c].begin() + static_cast<std::ptrdiff_t>(first + band_pixels));
  }
  std::vector<float> weight_a(band_pixels, 1.0f), weight_b(band_pixels, 1.0f);
  // Per offset: distances from guide A (which weigh B) and from guide B (which weigh A): per
  // pixel, summed along each patch row (row_*), then down each patch column (column_*).
  std::vector<float> from_a(w), from_b(w), row_a(static_cast<std::size_t>(rows) * w), row_b(row_a.size());
  std::vector<double> column_a(w), column_b(w);
  std::vector<float> wa(w), wb(w), feature_albedo(w), feature_normal(w);
  for (int oy = -r; oy <= r; ++oy)
    for (int ox = -r; ox <= r; ++ox) {
      if (ox == 0 && oy == 0) continue;
      // Pixels p whose partner q = p + o lies in the image; patches are clamped to this region.
      const int x_lo = std::max(0, -ox), x_hi = std::min(w, w - ox), y_lo = std::max(0, -oy), y_hi = std::min(h, h - oy);
      const int out_lo = std::max(y_begin, y_lo), out_hi = std::min(y_end, y_hi);
      if (x_lo >= x_hi || out_lo >= out_hi) continue;
      const int row_lo = std::max(out_lo - f, y_lo), row_hi = std::min(out_hi + f, y_hi);
      const std::ptrdiff_t offset = static_cast<std::ptrdiff_t>(oy) * w + ox;
      for (int y = row_lo; y < row_hi; ++y) {
        const std::size_t p0 = static_cast<std::size_t>(y) * w;
        // Channel by channel over the row, through unaliased pointers, so the loops vectorise.
        float* __restrict da = from_a.data();
        float* __restrict db = from_b.data();
        std::fill(da + x_lo, da + x_hi, 0.0f);
        std::fill(db + x_lo, db + x_hi, 0.0f);
        for (int c = 0; c < 3; ++c) {
          const float* __restrict ua = ps.a.c[c].data() + p0;
          const float* __restrict ub = ps.b.c[c].data() + p0;
          const float* __restrict va = ps.var_a.c[c].data() + p0;
          const float* __restrict vb = ps.var_b.c[c].data() + p0;
          for (int x = x_lo; x < x_hi; ++x) {
            const float vap = va[x], vaq = va[x + offset], vbp = vb[x], vbq = vb[x + offset];
            da[x] += (squared(ua[x] - ua[x + offset]) - (vap + std::min(vap, vaq))) / (kVarianceEpsilon + k2 * (vap + vaq));
            db[x] += (squared(ub[x] - ub[x + offset]) - (vbp + std::min(vbp, vbq))) / (kVarianceEpsilon + k2 * (vbp + vbq));
          }
        }
        for (int x = x_lo; x < x_hi; ++x) {
          da[x] = std::min(da[x] * (1.0f / 3.0f), cap);
          db[x] = std::min(db[x] * (1.0f / 3.0f), cap);
        }
        // Running sums along the row, the patch clamped to [x_lo, x_hi).
        float* ra = &row_a[static_cast<std::size_t>(y - (y_begin - f)) * w];
        float* rb = &row_b[static_cast<std::size_t>(y - (y_begin - f)) * w];
        double sa = 0.0, sb = 0.0;
        for (int j = x_lo - f; j <= x_lo + f; ++j) {
          const int jc = std::clamp(j, x_lo, x_hi - 1);
          sa += from_a[jc];
          sb += from_b[jc];
        }
        ra[x_lo] = static_cast<float>(sa);
        rb[x_lo] = static_cast<float>(sb);
        for (int x = x_lo + 1; x < x_hi; ++x) {
          const int in = std::min(x + f, x_hi - 1), gone = std::max(x - f - 1, x_lo);
          sa += static_cast<double>(from_a[in]) - from_a[gone];
          sb += static_cast<double>(from_b[in]) - from_b[gone];
          ra[x] = static_cast<float>(sa);
          rb[x] = static_cast<float>(sb);
        }
      }
      const auto row_of = [&](int j) { return static_cast<std::size_t>(std::clamp(j, row_lo, row_hi - 1) - (y_begin - f)) * w; };
      // Running sums down the columns, the patch clamped to [row_lo, row_hi).
      std::fill(column_a.begin() + x_lo, column_a.begin() + x_hi, 0.0);
      std::fill(column_b.begin() + x_lo, column_b.begin() + x_hi, 0.0);
      for (int j = out_lo - f; j <= out_lo + f; ++j) {
        const std::size_t row = row_of(j);
        for (int x = x_lo; x < x_hi; ++x) {
          column_a[x] += row_a[row + x];
          column_b[x] += row_b[row + x];
        }
      }
      for (int y = out_lo; y < out_hi; ++y) {
        if (y > out_lo) {
          const std::size_t in = row_of(y + f), gone = row_of(y - f - 1);
          for (int x = x_lo; x < x_hi; ++x) {
            column_a[x] += static_cast<double>(row_a[in + x]) - row_a[gone + x];
            column_b[x] += static_cast<double>(row_b[in + x]) - row_b[gone + x];
          }
        }
        const std::size_t p0 = static_cast<std::size_t>(y) * w;
        // The features' distances (Rousselle et al. 2013, eq. 6) group by group: albedo, normal,
        // then depth and alpha with the weights; the largest decides (eq. 7).
        float* __restrict albedo = feature_albedo.data();
        float* __restrict normal = feature_normal.data();
        std::fill(albedo + x_lo, albedo + x_hi, 0.0f);
        std::fill(normal + x_lo, normal + x_hi, 0.0f);
        for (int c = 0; c < 3; ++c) {
          const float* __restrict fa = ps.features[c].data() + p0;
          const float* __restrict fn = ps.features[3 + c].data() + p0;
          for (int x = x_lo; x < x_hi; ++x) {
            albedo[x] += squared(fa[x] - fa[x + offset]);
            normal[x] += squared(fn[x] - fn[x + offset]);
          }
        }
        {
          const float* __restrict fd = ps.features[6].data() + p0;
          const float* __restrict fx = ps.features[7].data() + p0;
          const double* __restrict ca = column_a.data();
          const double* __restrict cb = column_b.data();
          float* __restrict to_a = wa.data();
          float* __restrict to_b = wb.data();
          for (int x = x_lo; x < x_hi; ++x) {
            const float feature = std::max(std::max(albedo[x], normal[x]),
                                           std::max(squared(fd[x] - fd[x + offset]), squared(fx[x] - fx[x + offset])));
            // The smaller of the colour and feature weights (Rousselle et al. 2013, eq. 8):
            // exp(-max) of the distances; A is weighed from guide B and B from guide A.
            to_a[x] = exp_nonpositive(-std::max(std::max(0.0f, static_cast<float>(cb[x]) * inv_patch_area), feature));
            to_b[x] = exp_nonpositive(-std::max(std::max(0.0f, static_cast<float>(ca[x]) * inv_patch_area), feature));
          }
        }
        const std::size_t i0 = static_cast<std::size_t>(y - y_begin) * w;
        for (int x = x_lo; x < x_hi; ++x) {
          weight_a[i0 + x] += wa[x];
          weight_b[i0 + x] += wb[x];
        }
        for (int c = 0; c < 3; ++c) {
          const float* a = ps.a.c[c].data() + p0 + offset;
          const float* b = ps.b.c[c].data() + p0 + offset;
          float* ta = sum_a[c].data() + i0;
          float* tb = sum_b[c].data() + i0;
          for (int x = x_lo; x < x_hi; ++x) {
            ta[x] += wa[x] * a[x];
            tb[x] += wb[x] * b[x];
          }
        }
      }
    }
  for (std::size_t i = 0; i < band_pixels; ++i) {
    out.weight_a[first + i] = weight_a[i];
    out.weight_b[first + i] = weight_b[i];
    for (int c = 0; c < 3; ++c) {
      out.a[3 * (first + i) + c] = sum_a[c][i] / weight_a[i];
      out.b[3 * (first + i) + c] = sum_b[c][i] / weight_b[i];
    }
  }
}

void check_size(const DenoiserInput& in) {
  const std::size_t n = static_cast<std::size_t>(std::max(in.width, 0)) * static_cast<std::size_t>(std::max(in.height, 0));
  if (n == 0 || in.albedo.size() != 3 * n || in.normal.size() != 3 * n || in.depth.size() != n || in.alpha.size() != n)
    throw std::invalid_argument("denoise: buffers do not match the image's size");
}

void check_settings(const DenoiserSettings& s) {
  if (s.search_radius < 0 || s.patch_radius < 0 || s.variance_radius < 0 || !(s.colour_k > 0.0f) ||
      !(s.feature_k > 0.0f) || !(s.albedo_tau > 0.0f) || !(s.normal_tau > 0.0f) || !(s.depth_tau > 0.0f) ||
      !(s.alpha_tau > 0.0f))
    throw std::invalid_argument("denoise: settings out of range");
}

}  // namespace

CrossFiltered cross_filter(const DenoiserInput& in, std::span<const float> a, std::span<const float> b,
                           std::span<const float> var_a, std::span<const float> var_b, const DenoiserSettings& s) {
  check_size(in);
  check_settings(s);
  const std::size_t n = static_cast<std::size_t>(in.width) * in.height;
  if (a.size() != 3 * n || b.size() != 3 * n || var_a.size() != 3 * n || var_b.size() != 3 * n)
    throw std::invalid_argument("denoise: buffers do not match the image's size");
  const Pass ps{in.width, in.height, planar(a), planar(b), planar(var_a), planar(var_b), scaled_features(in, s)};
  CrossFiltered out{std::vector<float>(3 * n), std::vector<float>(3 * n), std::vector<float>(n), std::vector<float>(n)};
  const int bands = (in.height + kBandRows - 1) / kBandRows;
  tbb::parallel_for(tbb::blocked_range<int>(0, bands, 1), [&](const tbb::blocked_range<int>& range) {
    for (int band = range.begin(); band < range.end(); ++band)
      filter_band(ps, s, band * kBandRows, std::min(in.height, (band + 1) * kBandRows), out);
  });
  return out;
}

DenoiserOutput denoise(const DenoiserInput& in, const DenoiserSettings& s) {
  check_size(in);
  check_settings(s);
  const std::size_t n = static_cast<std::size_t>(in.width) * in.height;
  if (in.half_a.size() != 3 * n || in.half_b.size() != 3 * n)
    throw std::invalid_argument("denoise: buffers do not match the image's size");
  if (!(in.a_share > 0.0f && in.a_share < 1.0f)) throw std::invalid_argument("denoise: settings out of range");

  // (A - B)^2 estimates sigma^2 (1 / n_A + 1 / n_B) for a sample variance sigma^2; with
  // n_A = a N: var(A) = sigma^2 / n_A = (1 - a) (A - B)^2, var(B) = a (A - B)^2, and the
  // mean of all N samples a A + (1 - a) B has a (1 - a) (A - B)^2.
  const float a = in.a_share;
  const std::vector<float> difference = smoothed_difference(in, s.variance_radius);
  std::vector<float> var_a(3 * n), var_b(3 * n);
  DenoiserOutput out{std::vector<float>(3 * n), std::vector<float>(3 * n)};
  for (std::size_t i = 0; i < 3 * n; ++i) {
    var_a[i] = (1.0f - a) * difference[i];
    var_b[i] = a * difference[i];
    out.variance[i] = a * (1.0f - a) * difference[i];
  }
  const CrossFiltered filtered = cross_filter(in, in.half_a, in.half_b, var_a, var_b, s);
  for (std::size_t i = 0; i < 3 * n; ++i) out.colour[i] = a * filtered.a[i] + (1.0f - a) * filtered.b[i];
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
