#pragma once
// An environment light: radiance from every direction, as a latitude-longitude image in the
// working space (ACEScg linear), importance-sampled by a piecewise-constant 2D distribution over
// its texels (luminance times sin θ), for next-event estimation combined with BSDF sampling.
//
// Image coordinates: column u in [0, 1) is the azimuth φ = 2π(u − 1/2) around +Y, row v in
// [0, 1] the polar angle θ = πv from +Y (the top row looks straight up); the direction is
// (sin θ sin φ, cos θ, −sin θ cos φ), so the image's centre is −Z (the portrait camera's view
// past the head) and +X is to its right, as the camera sees it. `rotation` turns the whole
// environment about +Y (counter-clockwise seen from above: +π/2 brings the image's centre to
// −X); `intensity` scales its radiance (not its distribution).
#include <Imath/ImathVec.h>

#include <filesystem>
#include <string>
#include <vector>

namespace mien::render {

class ColorConfig;

struct EnvironmentSample {
  Imath::V3f direction{0.0f};  // unit, world space
  Imath::V3f radiance{0.0f};   // arriving from `direction`, intensity applied
  float pdf = 0.0f;            // solid-angle density; 0: no sample (a black environment)
};

class EnvironmentMap {
 public:
  // width × height RGB texels (row-major from the top row), working space; negative values are
  // clamped to 0. Throws std::invalid_argument for an empty image or a size mismatch.
  EnvironmentMap(int width, int height, std::vector<float> rgb, float rotation_radians = 0.0f,
                 float intensity = 1.0f);

  // Radiance arriving from unit direction d: the image bilinearly interpolated (wrapping in φ).
  Imath::V3f radiance(const Imath::V3f& d) const;
  // A direction drawn from the distribution with two uniform numbers in [0, 1).
  EnvironmentSample sample(float u1, float u2) const;
  // The solid-angle density sample() draws `d` with.
  float pdf(const Imath::V3f& d) const;

  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<float>& texels() const { return rgb_; }

 private:
  Imath::V3f texel(int x, int y) const;
  Imath::V3f to_local(const Imath::V3f& d) const;
  Imath::V3f to_world(const Imath::V3f& d) const;
  float pdf_local(const Imath::V3f& local) const;

  int width_, height_;
  std::vector<float> rgb_;
  float cos_rot_, sin_rot_, intensity_;
  // Piecewise-constant distribution: one weight per texel (the largest luminance of the texel and
  // its eight neighbours, so every direction the bilinear lookup gives light has a density, times
  // sin θ at the row's centre). Row CDFs (width + 1 each, normalised) and the rows' marginal CDF.
  std::vector<float> weight_;
  std::vector<float> row_cdf_;
  std::vector<float> marginal_cdf_;
  float mean_weight_ = 0.0f;  // 0: a black environment, never sampled
};

// A lat-long image file read through OpenImageIO, its texels converted to the working space
// through `colors` from `color_space`, or where that is empty from the file's own
// (oiio:ColorSpace: "sRGB" for PNG/JPEG; "Linear", ACEScg's alias, for every EXR, since
// OpenImageIO labels them all so: an EXR in linear Rec.709, as most published HDR panoramas are,
// needs "Linear sRGB"). Throws std::runtime_error naming the file when it cannot be read, is not
// twice as wide as high, or names a colour space the config does not know.
EnvironmentMap read_environment_map(const std::filesystem::path& file, const ColorConfig& colors,
                                    const std::string& color_space, float rotation_radians, float intensity);

// A procedural studio (scenes/*.scene.json "environment": {"studio": ...}): a dim room whose
// radiance goes from `floor` (straight down) through `horizon` to `ceiling` (straight up),
// smoothly in cos θ, with rectangular softboxes in it and soft round glows on its walls (a
// backdrop lit behind the head: radiance · exp(−(angle / radius)²) added to the room's).
struct StudioEnvironment {
  struct Glow {
    float azimuth_degrees = 0.0f, elevation_degrees = 0.0f;  // as a softbox's
    float radius_degrees = 30.0f;
    Imath::V3f radiance{0.1f};  // at its centre, ACEScg linear
  };
  struct Softbox {
    float azimuth_degrees = 180.0f;   // φ of its centre: 0 is −Z, 90 is +X, 180 is +Z
    float elevation_degrees = 30.0f;  // above the horizon
    float width_degrees = 30.0f, height_degrees = 30.0f;  // angular size (φ, elevation)
    Imath::V3f radiance{4.0f};  // ACEScg linear
  };
  int width = 512, height = 256;
  Imath::V3f ceiling{0.05f}, horizon{0.03f}, floor{0.01f};
  std::vector<Softbox> softboxes;
  std::vector<Glow> glows;
  // Each texel is the mean of 4 × 4 points inside it, so a softbox's edge is anti-aliased.
  EnvironmentMap rasterised(float rotation_radians, float intensity) const;
};

// Unit direction of image coordinates (u, v) in the map's own frame (no rotation), and back.
Imath::V3f lat_long_direction(float u, float v);
Imath::V2f lat_long_coordinates(const Imath::V3f& d);

}  // namespace mien::render
