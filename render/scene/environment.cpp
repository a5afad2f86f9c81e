#include "render/scene/environment.h"

#include <OpenImageIO/imagebuf.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "render/color/color.h"

namespace mien::render {

namespace {
using Imath::V3f;
constexpr float kPi = std::numbers::pi_v<float>;

// Luminance Y of ACEScg (AP1 primaries, ACES white): the middle row of its RGB-to-XYZ matrix
// (SMPTE ST 2065-1 / ACES TB-2014-004). All three weights are positive, so a texel with any
// light in it has a density.
float luminance(const V3f& c) { return 0.2722287f * c.x + 0.6740818f * c.y + 0.0536895f * c.z; }

// Index of the interval of a normalised CDF (n + 1 entries, cdf[0] = 0, cdf[n] = 1) that u falls
// in, and u's offset in it as a fraction of its width.
std::pair<int, float> invert_cdf(const float* cdf, int n, float u) {
  const float* upper = std::upper_bound(cdf, cdf + n + 1, u);
  const int i = std::clamp(static_cast<int>(upper - cdf) - 1, 0, n - 1);
  const float width = cdf[i + 1] - cdf[i];
  const float offset = width > 0.0f ? (u - cdf[i]) / width : 0.5f;
  return {i, std::clamp(offset, 0.0f, 1.0f)};
}

// Fills cdf[0..n] with the normalised running sum of f[0..n-1]; returns the sum.
float build_cdf(const float* f, int n, float* cdf) {
  double sum = 0.0;
  cdf[0] = 0.0f;
  for (int i = 0; i < n; ++i) {
    sum += f[i];
    cdf[i + 1] = static_cast<float>(sum);
  }
  if (sum > 0.0)
    for (int i = 1; i <= n; ++i) cdf[i] = static_cast<float>(cdf[i] / sum);
  cdf[n] = 1.0f;
  return static_cast<float>(sum);
}
}  // namespace

V3f lat_long_direction(float u, float v) {
  const float phi = 2.0f * kPi * (u - 0.5f), theta = kPi * v;
  const float st = std::sin(theta);
  return {st * std::sin(phi), std::cos(theta), -st * std::cos(phi)};
}

Imath::V2f lat_long_coordinates(const V3f& d) {
  const float phi = std::atan2(d.x, -d.z);  // (−π, π], 0 at −Z
  const float theta = std::acos(std::clamp(d.y, -1.0f, 1.0f));
  float u = phi / (2.0f * kPi) + 0.5f;
  if (u >= 1.0f) u -= 1.0f;
  return {std::clamp(u, 0.0f, 1.0f), theta / kPi};
}

EnvironmentMap::EnvironmentMap(int width, int height, std::vector<float> rgb, float rotation, float intensity)
    : width_(width),
      height_(height),
      rgb_(std::move(rgb)),
      cos_rot_(std::cos(rotation)),
      sin_rot_(std::sin(rotation)),
      intensity_(intensity) {
  if (width <= 0 || height <= 0 || rgb_.size() != 3 * static_cast<std::size_t>(width) * height)
    throw std::invalid_argument("EnvironmentMap: " + std::to_string(width) + "x" + std::to_string(height) +
                                " image with " + std::to_string(rgb_.size()) + " values");
  for (float& c : rgb_) c = std::isfinite(c) ? std::max(c, 0.0f) : 0.0f;
  std::vector<float> lum(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) lum[static_cast<std::size_t>(y) * width + x] = luminance(texel(x, y));
  weight_.resize(lum.size());
  for (int y = 0; y < height; ++y) {
    const float sin_theta = std::sin(kPi * (static_cast<float>(y) + 0.5f) / static_cast<float>(height));
    for (int x = 0; x < width; ++x) {
      float m = 0.0f;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int yy = std::clamp(y + dy, 0, height - 1), xx = (x + dx + width) % width;
          m = std::max(m, lum[static_cast<std::size_t>(yy) * width + xx]);
        }
      weight_[static_cast<std::size_t>(y) * width + x] = m * sin_theta;
    }
  }
  row_cdf_.resize(static_cast<std::size_t>(width + 1) * height);
  std::vector<float> row_sums(height);
  for (int y = 0; y < height; ++y)
    row_sums[y] = build_cdf(&weight_[static_cast<std::size_t>(y) * width], width,
                            &row_cdf_[static_cast<std::size_t>(y) * (width + 1)]);
  marginal_cdf_.resize(height + 1);
  const float total = build_cdf(row_sums.data(), height, marginal_cdf_.data());
  mean_weight_ = total / static_cast<float>(lum.size());
}

V3f EnvironmentMap::texel(int x, int y) const {
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * width_ + x);
  return {rgb_[i], rgb_[i + 1], rgb_[i + 2]};
}

// The map's frame is the world turned by −rotation about +Y.
V3f EnvironmentMap::to_local(const V3f& d) const {
  return {cos_rot_ * d.x - sin_rot_ * d.z, d.y, sin_rot_ * d.x + cos_rot_ * d.z};
}
V3f EnvironmentMap::to_world(const V3f& d) const {  // the rotation about +Y, right-handed
  return {cos_rot_ * d.x + sin_rot_ * d.z, d.y, -sin_rot_ * d.x + cos_rot_ * d.z};
}

V3f EnvironmentMap::radiance(const V3f& d) const {
  const Imath::V2f uv = lat_long_coordinates(to_local(d));
  // Texel centres at (x + 1/2)/width; wrap in φ, clamp at the poles.
  const float fx = uv.x * static_cast<float>(width_) - 0.5f, fy = uv.y * static_cast<float>(height_) - 0.5f;
  const float x0f = std::floor(fx), y0f = std::floor(fy);
  const float tx = fx - x0f, ty = fy - y0f;
  const int x0 = (static_cast<int>(x0f) % width_ + width_) % width_, x1 = (x0 + 1) % width_;
  const int y0 = std::clamp(static_cast<int>(y0f), 0, height_ - 1), y1 = std::clamp(static_cast<int>(y0f) + 1, 0, height_ - 1);
  const V3f top = texel(x0, y0) * (1.0f - tx) + texel(x1, y0) * tx;
  const V3f bottom = texel(x0, y1) * (1.0f - tx) + texel(x1, y1) * tx;
  return (top * (1.0f - ty) + bottom * ty) * intensity_;
}

EnvironmentSample EnvironmentMap::sample(float u1, float u2) const {
  EnvironmentSample s;
  if (!(mean_weight_ > 0.0f)) return s;
  const auto [y, fy] = invert_cdf(marginal_cdf_.data(), height_, u1);
  const auto [x, fx] = invert_cdf(&row_cdf_[static_cast<std::size_t>(y) * (width_ + 1)], width_, u2);
  const float u = (static_cast<float>(x) + fx) / static_cast<float>(width_);
  const float v = (static_cast<float>(y) + fy) / static_cast<float>(height_);
  const V3f local = lat_long_direction(u, v);
  const float sin_theta = std::sin(kPi * v);
  if (!(sin_theta > 0.0f)) return s;
  s.pdf = weight_[static_cast<std::size_t>(y) * width_ + x] / mean_weight_ / (2.0f * kPi * kPi * sin_theta);
  s.direction = to_world(local);
  s.radiance = radiance(s.direction);
  return s;
}

float EnvironmentMap::pdf_local(const V3f& local) const {
  if (!(mean_weight_ > 0.0f)) return 0.0f;
  const Imath::V2f uv = lat_long_coordinates(local);
  const float sin_theta = std::sqrt(std::max(0.0f, 1.0f - local.y * local.y));
  if (!(sin_theta > 0.0f)) return 0.0f;
  const int x = std::min(static_cast<int>(uv.x * static_cast<float>(width_)), width_ - 1);
  const int y = std::min(static_cast<int>(uv.y * static_cast<float>(height_)), height_ - 1);
  return weight_[static_cast<std::size_t>(y) * width_ + x] / mean_weight_ / (2.0f * kPi * kPi * sin_theta);
}

float EnvironmentMap::pdf(const V3f& d) const { return pdf_local(to_local(d)); }

EnvironmentMap read_environment_map(const std::filesystem::path& file, const ColorConfig& colors,
                                    const std::string& color_space, float rotation, float intensity) {
  const std::string name = file.string();
  OIIO::ImageBuf in(name);
  if (!in.read(0, 0, true, OIIO::TypeFloat))
    throw std::runtime_error("environment " + name + ": cannot be read (" + in.geterror() + ")");
  const OIIO::ImageSpec& spec = in.spec();
  if (spec.width != 2 * spec.height)
    throw std::runtime_error("environment " + name + ": a latitude-longitude image is twice as wide as high, not " +
                             std::to_string(spec.width) + "x" + std::to_string(spec.height));
  const int w = spec.width, h = spec.height;
  std::vector<float> rgb(3 * static_cast<std::size_t>(w) * h);
  // A one-channel file is grey; channels beyond the third (alpha) are not light.
  const int channels = std::min(spec.nchannels, 3);
  std::vector<float> pixels(static_cast<std::size_t>(w) * h * channels);
  in.get_pixels(OIIO::ROI(0, w, 0, h, 0, 1, 0, channels), OIIO::TypeFloat, pixels.data());
  for (std::size_t i = 0; i < static_cast<std::size_t>(w) * h; ++i)
    for (int c = 0; c < 3; ++c) rgb[3 * i + c] = pixels[i * channels + std::min(c, channels - 1)];
  const std::string space = color_space.empty() ? std::string(spec.get_string_attribute("oiio:ColorSpace")) : color_space;
  try {
    colors.to_working_processor(space.empty() ? colors.working_space() : space).apply(rgb.data(), rgb.size() / 3);
  } catch (const std::exception& e) {
    throw std::runtime_error("environment " + name + ": " + e.what());
  }
  return EnvironmentMap(w, h, std::move(rgb), rotation, intensity);
}

EnvironmentMap StudioEnvironment::rasterised(float rotation, float intensity) const {
  constexpr int kSub = 4;
  std::vector<float> rgb(3 * static_cast<std::size_t>(width) * height, 0.0f);
  const float deg = kPi / 180.0f;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      V3f sum(0.0f);
      for (int sy = 0; sy < kSub; ++sy)
        for (int sx = 0; sx < kSub; ++sx) {
          const float u = (static_cast<float>(x) + (static_cast<float>(sx) + 0.5f) / kSub) / static_cast<float>(width);
          const float v = (static_cast<float>(y) + (static_cast<float>(sy) + 0.5f) / kSub) / static_cast<float>(height);
          const float c = std::cos(kPi * v);  // the direction's y
          // Smoothstep from the horizon to either pole, so the room has no seam at the horizon.
          const float t = std::abs(c), s = t * t * (3.0f - 2.0f * t);
          V3f l = horizon * (1.0f - s) + (c > 0.0f ? ceiling : floor) * s;
          const float azimuth = 360.0f * (u - 0.5f), elevation = 90.0f - 180.0f * v;
          const V3f d = lat_long_direction(u, v);
          for (const Glow& g : glows) {
            const V3f centre = lat_long_direction(0.5f + g.azimuth_degrees / 360.0f, 0.5f - g.elevation_degrees / 180.0f);
            const float angle = std::acos(std::clamp(d.dot(centre), -1.0f, 1.0f)) / deg;
            l += g.radiance * std::exp(-(angle / g.radius_degrees) * (angle / g.radius_degrees));
          }
          for (const Softbox& b : softboxes) {
            float da = std::remainder(azimuth - b.azimuth_degrees, 360.0f);
            // Its width is measured on the sphere at its elevation (an angular rectangle).
            da *= std::cos(b.elevation_degrees * deg);
            if (std::abs(da) <= 0.5f * b.width_degrees && std::abs(elevation - b.elevation_degrees) <= 0.5f * b.height_degrees)
              l = b.radiance;
          }
          sum += l;
        }
      const V3f mean = sum / static_cast<float>(kSub * kSub);
      const std::size_t i = 3 * (static_cast<std::size_t>(y) * width + x);
      rgb[i] = mean.x, rgb[i + 1] = mean.y, rgb[i + 2] = mean.z;
    }
  return EnvironmentMap(width, height, std::move(rgb), rotation, intensity);
}

}  // namespace mien::render
