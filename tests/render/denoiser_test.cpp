// The film denoiser (render/film/denoiser.h): noise falls on images with known truth, edges
// that only the features show stay sharp, the output is the same for any thread count, and
// the EXR keeps the traced beauty beside the denoised one.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

#include "render/film/denoiser.h"
#include "render/film/exr_writer.h"
#include "test_util.h"

namespace mien::render {
namespace {

// A W x H image with known truth and its two noisy halves (independent Gaussian noise of
// standard deviation `sigma` in each half, the same in all channels' statistics), with the
// features that would come with it.
struct Synthetic {
  int width = 96, height = 96;
  std::vector<float> truth, a, b, albedo, normal, depth, alpha;

  std::size_t pixels() const { return static_cast<std::size_t>(width) * height; }
  DenoiserInput input() const {
    return {.width = width, .height = height, .half_a = a, .half_b = b, .albedo = albedo, .normal = normal, .depth = depth, .alpha = alpha};
  }
  std::vector<float> noisy() const {
    std::vector<float> m(a.size());
    for (std::size_t i = 0; i < m.size(); ++i) m[i] = 0.5f * (a[i] + b[i]);
    return m;
  }
};

// Box-Muller on mt19937's integers: the same numbers with any standard library.
float gaussian(std::mt19937& rng) {
  const double u1 = (static_cast<double>(rng()) + 1.0) / 4294967296.0, u2 = static_cast<double>(rng()) / 4294967296.0;
  return static_cast<float>(std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2));
}

// Left of x = edge one surface, right of it another: `left` and `right` give each side's
// albedo and normal; the truth is albedo times a smooth shading that varies over the image
// (so the filter must follow a gradient, not just average a constant).
struct Side {
  Imath::V3f albedo;
  Imath::V3f normal;
};
// `ripple`: the shading's sinusoidal part (0: a plane of light, which the filter's symmetric
// window averages without bias, so an edge test sees only what crosses the edge).
Synthetic make_synthetic(Side left, Side right, float sigma, unsigned seed, float ripple = 0.1f, int edge = 48,
                         int width = 96, int height = 96) {
  Synthetic s;
  s.width = width;
  s.height = height;
  const std::size_t n = s.pixels();
  for (auto* v : {&s.truth, &s.a, &s.b, &s.albedo, &s.normal}) v->resize(3 * n);
  s.depth.assign(n, 2.0f);
  s.alpha.assign(n, 1.0f);
  std::mt19937 rng(seed);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * s.width + x;
      const Side& side = x < edge ? left : right;
      // Light falling off across the image and a slow ripple: a shading the albedo multiplies.
      const float shading = 0.6f + 0.3f * static_cast<float>(y) / s.height + ripple * std::sin(0.15f * x);
      for (int c = 0; c < 3; ++c) {
        s.truth[3 * i + c] = side.albedo[c] * shading;
        s.a[3 * i + c] = s.truth[3 * i + c] + sigma * gaussian(rng);
        s.b[3 * i + c] = s.truth[3 * i + c] + sigma * gaussian(rng);
        s.albedo[3 * i + c] = side.albedo[c];
        s.normal[3 * i + c] = side.normal[c];
      }
    }
  return s;
}

double rmse(const std::vector<float>& image, const std::vector<float>& truth) {
  double sum = 0.0;
  for (std::size_t i = 0; i < image.size(); ++i) sum += (image[i] - truth[i]) * (image[i] - truth[i]);
  return std::sqrt(sum / static_cast<double>(image.size()));
}

// The mean error (image - truth) over the columns [x0, x1), all rows and channels.
double column_bias(const Synthetic& s, const std::vector<float>& image, int x0, int x1) {
  double sum = 0.0;
  for (int y = 0; y < s.height; ++y)
    for (int x = x0; x < x1; ++x)
      for (int c = 0; c < 3; ++c) {
        const std::size_t k = 3 * (static_cast<std::size_t>(y) * s.width + x) + c;
        sum += image[k] - s.truth[k];
      }
  return sum / (3.0 * s.height * (x1 - x0));
}

const Imath::V3f kUp(0.0f, 0.0f, 1.0f);

TEST(Denoiser, CutsTheErrorOfKnownNoiseThreefold) {
  // Noise of 0.05 a half (0.035 in the mean) on values of 0.2 to 0.6: about a 16-sample
  // render's grain on skin; two surfaces meet at x = 48.
  const Synthetic s = make_synthetic({{0.3f, 0.25f, 0.2f}, kUp}, {{0.6f, 0.5f, 0.45f}, kUp}, 0.05f, 1);
  const double noisy = rmse(s.noisy(), s.truth);
  const double denoised = rmse(denoise(s.input()).colour, s.truth);
  EXPECT_NEAR(noisy, 0.05 / std::sqrt(2.0), 0.002);
  EXPECT_LT(denoised, noisy / 3.0) << "noisy " << noisy << ", denoised " << denoised;
}

TEST(Denoiser, VarianceEstimateMatchesTheNoise) {
  const Synthetic s = make_synthetic({{0.4f, 0.4f, 0.4f}, kUp}, {{0.4f, 0.4f, 0.4f}, kUp}, 0.05f, 2);
  const std::vector<float> variance = denoise(s.input()).variance;
  double mean = 0.0;
  for (float v : variance) mean += v;
  mean /= static_cast<double>(variance.size());
  // The mean of two halves of standard deviation 0.05: variance 0.05^2 / 2.
  EXPECT_NEAR(mean, 0.05 * 0.05 / 2.0, 0.05 * 0.05 / 2.0 * 0.05);
}

// An albedo step of 0.15 (a lid margin's or the lip line's contrast is larger) under noise of
// 0.07 in the mean: the colour alone cannot tell the sides apart over a patch, the albedo
// feature must.
TEST(Denoiser, KeepsAnAlbedoEdgeTheNoiseHides) {
  const Side left{{0.40f, 0.40f, 0.40f}, kUp}, right{{0.55f, 0.55f, 0.55f}, kUp};
  const Synthetic s = make_synthetic(left, right, 0.1f, 3, 0.0f);
  const std::vector<float> out = denoise(s.input()).colour;
  // The step in the truth at the edge is 0.15 * shading, about 0.11: the two columns either
  // side move less than a tenth of it towards each other.
  EXPECT_LT(std::abs(column_bias(s, out, 46, 48)), 0.011);
  EXPECT_LT(std::abs(column_bias(s, out, 48, 50)), 0.011);
  // Without the albedo (both sides the same features), the same denoiser does bleed: the test
  // sees the feature's work, not a filter too weak to blur.
  Synthetic blind = s;
  std::fill(blind.albedo.begin(), blind.albedo.end(), 0.47f);
  const std::vector<float> blurred = denoise(blind.input()).colour;
  EXPECT_GT(column_bias(s, blurred, 46, 48), 0.011);
  EXPECT_LT(column_bias(s, blurred, 48, 50), -0.011);
}

TEST(Denoiser, KeepsANormalEdge) {
  // A crease: the same albedo, normals 37 degrees apart, and a shading step the noise hides.
  const Side left{{0.40f, 0.40f, 0.40f}, kUp}, right{{0.55f, 0.55f, 0.55f}, {0.6f, 0.0f, 0.8f}};
  Synthetic s = make_synthetic(left, right, 0.1f, 4, 0.0f);
  std::fill(s.albedo.begin(), s.albedo.end(), 0.47f);
  const std::vector<float> out = denoise(s.input()).colour;
  EXPECT_LT(std::abs(column_bias(s, out, 46, 48)), 0.011);
  EXPECT_LT(std::abs(column_bias(s, out, 48, 50)), 0.011);
}

TEST(Denoiser, KeepsTheSubjectOffItsEmptySurroundings) {
  // Premultiplied beauty: 0 where alpha is 0; the subject must not leak out nor darken.
  Synthetic s = make_synthetic({{0.5f, 0.5f, 0.5f}, kUp}, {{0.5f, 0.5f, 0.5f}, kUp}, 0.05f, 5, 0.0f);
  for (int y = 0; y < s.height; ++y)
    for (int x = 48; x < s.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * s.width + x;
      s.alpha[i] = 0.0f;
      s.depth[i] = kEmptyDepth;
      for (auto* v : {&s.truth, &s.a, &s.b, &s.albedo, &s.normal})
        for (int c = 0; c < 3; ++c) (*v)[3 * i + c] = 0.0f;
    }
  const std::vector<float> out = denoise(s.input()).colour;
  EXPECT_EQ(column_bias(s, out, 48, 96), 0.0);
  // Averaging in empty pixels would darken the edge columns by tens of per cent; 0.01 is 2 %
  // of their values (0.3 to 0.45).
  EXPECT_LT(std::abs(column_bias(s, out, 46, 48)), 0.01);
}

TEST(Denoiser, SameOutputForAnyThreadCount) {
  const Synthetic s = make_synthetic({{0.3f, 0.25f, 0.2f}, kUp}, {{0.6f, 0.5f, 0.45f}, {0.6f, 0.0f, 0.8f}}, 0.05f, 6);
  DenoiserOutput one, four;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = denoise(s.input());
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 4);
    four = denoise(s.input());
  }
  ASSERT_EQ(one.colour.size(), four.colour.size());
  EXPECT_EQ(std::memcmp(one.colour.data(), four.colour.data(), one.colour.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(one.variance.data(), four.variance.data(), one.variance.size() * sizeof(float)), 0);
}

// cross_filter straight from the definitions, pixel pair by pixel pair in double: for each
// pixel p and offset o, the patch distance is the mean over the patch's pixels of the per-pixel
// colour distance (Rousselle et al. 2012, eq. 9), patches clamped to where p + o's patch lies
// in the image; the weight is exp(-max(0, patch distance, feature distance)).
CrossFiltered direct_cross_filter(const DenoiserInput& in, const std::vector<float>& var_a, const std::vector<float>& var_b,
                                  const DenoiserSettings& s) {
  const int w = in.width, h = in.height, f = s.patch_radius, r = s.search_radius;
  const double k2 = static_cast<double>(s.colour_k) * s.colour_k;
  const auto idx = [&](int x, int y) { return static_cast<std::size_t>(y) * w + x; };
  const auto colour = [&](std::span<const float> u, const std::vector<float>& v, std::size_t p, std::size_t q) {
    double sum = 0.0;
    for (int c = 0; c < 3; ++c) {
      const double vp = v[3 * p + c], vq = v[3 * q + c], d = static_cast<double>(u[3 * p + c]) - u[3 * q + c];
      sum += (d * d - (vp + std::min(vp, vq))) / (1e-10 + k2 * (vp + vq));
    }
    return sum / 3.0;
  };
  const auto feature = [&](std::size_t p, std::size_t q) {
    const auto group = [&](std::span<const float> g, int channels, float tau) {
      double sum = 0.0;
      for (int c = 0; c < channels; ++c) {
        const double d = static_cast<double>(g[channels * p + c]) - g[channels * q + c];
        sum += d * d;
      }
      return sum / (static_cast<double>(s.feature_k) * s.feature_k * tau);
    };
    const double dp = std::log(static_cast<double>(in.depth[p])), dq = std::log(static_cast<double>(in.depth[q]));
    return std::max({group(in.albedo, 3, s.albedo_tau), group(in.normal, 3, s.normal_tau),
                     (dp - dq) * (dp - dq) / (static_cast<double>(s.feature_k) * s.feature_k * s.depth_tau),
                     group(in.alpha, 1, s.alpha_tau)});
  };
  const std::size_t n = static_cast<std::size_t>(w) * h;
  CrossFiltered out{std::vector<float>(3 * n), std::vector<float>(3 * n), std::vector<float>(n), std::vector<float>(n)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double sa[3] = {}, sb[3] = {}, wa_sum = 0.0, wb_sum = 0.0;
      for (int oy = -r; oy <= r; ++oy)
        for (int ox = -r; ox <= r; ++ox) {
          if (x + ox < 0 || x + ox >= w || y + oy < 0 || y + oy >= h) continue;
          const int x_lo = std::max(0, -ox), x_hi = std::min(w, w - ox) - 1, y_lo = std::max(0, -oy), y_hi = std::min(h, h - oy) - 1;
          double da = 0.0, db = 0.0;
          for (int j = -f; j <= f; ++j)
            for (int i = -f; i <= f; ++i) {
              const int px = std::clamp(x + i, x_lo, x_hi), py = std::clamp(y + j, y_lo, y_hi);
              da += colour(in.half_a, var_a, idx(px, py), idx(px + ox, py + oy));
              db += colour(in.half_b, var_b, idx(px, py), idx(px + ox, py + oy));
            }
          const double area = (2.0 * f + 1) * (2.0 * f + 1);
          const std::size_t p = idx(x, y), q = idx(x + ox, y + oy);
          const double fd = (ox == 0 && oy == 0) ? 0.0 : feature(p, q);
          const double wa = (ox == 0 && oy == 0) ? 1.0 : std::exp(-std::max({0.0, db / area, fd}));
          const double wb = (ox == 0 && oy == 0) ? 1.0 : std::exp(-std::max({0.0, da / area, fd}));
          wa_sum += wa;
          wb_sum += wb;
          for (int c = 0; c < 3; ++c) {
            sa[c] += wa * in.half_a[3 * q + c];
            sb[c] += wb * in.half_b[3 * q + c];
          }
        }
      const std::size_t p = idx(x, y);
      out.weight_a[p] = static_cast<float>(wa_sum);
      out.weight_b[p] = static_cast<float>(wb_sum);
      for (int c = 0; c < 3; ++c) {
        out.a[3 * p + c] = static_cast<float>(sa[c] / wa_sum);
        out.b[3 * p + c] = static_cast<float>(sb[c] / wb_sum);
      }
    }
  return out;
}

TEST(Denoiser, CrossFilterMatchesTheDirectSumsToRounding) {
  // A 40x36 crop of noisy edges, an empty region and a variance of 0 in one row: the running
  // sums' clamped borders, the cap on large distances and the exponential against the
  // definitions. Radii 5 and 2 so that the borders' clamping covers several rows.
  Synthetic s = make_synthetic({{0.3f, 0.25f, 0.2f}, kUp}, {{0.6f, 0.5f, 0.45f}, {0.6f, 0.0f, 0.8f}}, 0.05f, 8, 0.1f, 20, 40, 36);
  const std::size_t n = s.pixels();
  for (std::size_t i = 0; i < n; ++i) {
    if (i % 40 >= 34) {  // empty pixels on the right
      s.alpha[i] = 0.0f;
      s.depth[i] = kEmptyDepth;
      for (auto* v : {&s.a, &s.b, &s.albedo, &s.normal})
        for (int c = 0; c < 3; ++c) (*v)[3 * i + c] = 0.0f;
    }
  }
  DenoiserSettings settings;
  settings.search_radius = 5;
  settings.patch_radius = 2;
  std::vector<float> var_a(3 * n), var_b(3 * n);
  std::mt19937 rng(9);
  for (std::size_t i = 0; i < 3 * n; ++i) {
    const bool noiseless = i / (3 * 40) == 10 || s.alpha[i / 3] == 0.0f;
    var_a[i] = noiseless ? 0.0f : 0.0025f * (0.5f + static_cast<float>(rng() % 1000) / 1000.0f);
    var_b[i] = noiseless ? 0.0f : 0.0025f * (0.5f + static_cast<float>(rng() % 1000) / 1000.0f);
  }
  const DenoiserInput in = s.input();
  const CrossFiltered fast = cross_filter(in, in.half_a, in.half_b, var_a, var_b, settings);
  const CrossFiltered direct = direct_cross_filter(in, var_a, var_b, settings);
  double worst = 0.0, worst_weight = 0.0;
  for (std::size_t i = 0; i < 3 * n; ++i) {
    worst = std::max({worst, std::abs(static_cast<double>(fast.a[i]) - direct.a[i]), std::abs(static_cast<double>(fast.b[i]) - direct.b[i])});
  }
  for (std::size_t i = 0; i < n; ++i)
    worst_weight = std::max({worst_weight, std::abs(fast.weight_a[i] / direct.weight_a[i] - 1.0),
                             std::abs(fast.weight_b[i] / direct.weight_b[i] - 1.0)});
  // Values up to 0.7: 1e-6 is a few float roundings of them; the weights' sums to 1e-5 of
  // themselves (float sums of up to 121 terms).
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst_weight, 1e-5);
  // Not a filter that does nothing: the halves moved by more than the tolerance.
  EXPECT_GT(rmse(fast.a, s.a), 0.01);
}

TEST(Denoiser, RefusesMismatchedBuffers) {
  Synthetic s = make_synthetic({{0.3f, 0.3f, 0.3f}, kUp}, {{0.3f, 0.3f, 0.3f}, kUp}, 0.05f, 7);
  s.depth.pop_back();
  EXPECT_THROW(denoise(s.input()), std::invalid_argument);
  FrameImage image;
  image.resize(4, 4, 1);
  EXPECT_THROW(denoise_frame(image, 4), std::invalid_argument);  // no half buffer
}

// The sphere of the regression test, traced through the Renderer at `spp` samples.
FrameImage render_sphere(int spp, bool denoise) {
  const auto mesh = icosphere(1, 1.0f, 3);
  RenderPreset preset = testing::tiny_preset(48, 48, spp, 2, 3);
  preset.denoise = denoise;
  return Renderer(mesh.topology, testing::grey_library(0.6f), testing::sphere_scene(), preset).render(mesh.positions, 4);
}

TEST(Denoiser, RendererDenoisesAndKeepsTheTracedBeauty) {
  const FrameImage traced = render_sphere(16, false), denoised = render_sphere(16, true);
  const FrameImage reference = render_sphere(512, false);
  // The traced beauty is untouched by asking for the halves.
  ASSERT_EQ(denoised.noisy_beauty.size(), traced.beauty.size());
  EXPECT_EQ(std::memcmp(denoised.noisy_beauty.data(), traced.beauty.data(), traced.beauty.size() * sizeof(float)), 0);
  EXPECT_TRUE(denoised.beauty_even.empty());
  EXPECT_TRUE(traced.noisy_beauty.empty());
  const double noisy = rmse(traced.beauty, reference.beauty), clean = rmse(denoised.beauty, reference.beauty);
  // A lit grey sphere at 16 samples is almost converged (its error is mostly the edge's
  // antialiasing): the variance-normalised weights must leave it as good, not blur it.
  EXPECT_LT(clean, 1.02 * noisy) << "noisy " << noisy << ", denoised " << clean;
}

TEST(Denoiser, OneSampleLeavesTheFrameAsTraced) {
  const FrameImage traced = render_sphere(1, false), frame = render_sphere(1, true);
  EXPECT_TRUE(frame.noisy_beauty.empty());
  EXPECT_EQ(frame.beauty, traced.beauty);
}

TEST(Denoiser, ExrHasTheDenoisedAndTheNoisyBeauty) {
  const FrameImage frame = render_sphere(8, true);
  const auto dir = std::filesystem::temp_directory_path() / "mien_denoiser_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "denoised.exr";
  write_exr(frame, file);
  OIIO::ImageBuf in(file.string());
  ASSERT_TRUE(in.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << in.geterror();
  const OIIO::ImageSpec& spec = in.spec();
  const std::pair<const char*, const std::vector<float>*> layers[] = {
      {"", &frame.beauty}, {"Noisy Image.", &frame.noisy_beauty}, {"Denoising Variance.", &frame.beauty_variance}};
  for (const auto& [prefix, data] : layers) {
    for (int c = 0; c < 3; ++c) {
      const std::string name = std::string(prefix) + "RGB"[c];
      const int channel = spec.channelindex(name);
      ASSERT_GE(channel, 0) << name;
      double worst = 0.0;
      for (int y = 0; y < frame.height; ++y)
        for (int x = 0; x < frame.width; ++x) {
          const float v = (*data)[3 * (static_cast<std::size_t>(y) * frame.width + x) + c];
          worst = std::max(worst, static_cast<double>(std::abs(in.getchannel(x, y, 0, channel) - v) / std::max(std::abs(v), 1e-3f)));
        }
      EXPECT_LT(worst, 1e-3) << name << ": half float's precision";
    }
  }
  EXPECT_GE(spec.channelindex("albedo.R"), 0);
  EXPECT_GE(spec.channelindex("diffuse.R"), 0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mien::render
