#pragma once
// A thin-lens camera described as a cinematographer would: focal length and film back in
// millimetres, f-stop and focus distance. Rays are generated in world space; the direction
// is unit length, so a hit's ray parameter t is its distance from the ray's lens point.
//
// Framing follows the focal length (the lens as focused at infinity, as in Cycles, RenderMan
// and PBRT: focusing does not change the field of view). Depth of field: a ray through film
// point p leaves a point of the aperture disk (diameter focal length / f-stop) towards the
// point where the pinhole ray through p meets the plane of focus, so a point at camera depth
// d spreads over a disk of angular diameter A |1/d - 1/s| (A the aperture diameter, s the
// focus distance): the thin-lens circle of confusion c = A f |d - s| / (d (s - f)) on a
// sensor at the image distance v = f s / (s - f), seen through the framing at f.
#include <Imath/ImathMatrix.h>
#include <Imath/ImathVec.h>

#include <cmath>

namespace mien::render {

// One millimetre in scene units: the characters are in metres (docs/character.md).
inline constexpr float kSceneMillimetre = 1e-3f;

// The reconstruction filter's width in pixels (render/integrator/pixel_filter.h, a
// Blackman-Harris window). Three pixels across is Cycles' default (its "1.5 px" Blackman-Harris
// spans twice that: intern/cycles/scene/film.cpp doubles the width), so the Cycles comparison
// of docs/BENCHMARKS.md compares like with like. Its standard deviation is 0.42 px (a box's
// 0.29, the default Gaussians of pbrt-v4 and RenderMan 0.5): a little softer than a box, whose
// spectrum's side lobes (-13 dB against the window's -92 dB) let detail past Nyquist alias.
inline constexpr float kDefaultPixelFilterWidth = 3.0f;

struct Ray {
  Imath::V3f origin;
  Imath::V3f direction;  // unit length
};

// How the image's rectangle sits on the film back when their aspects differ.
enum class FilmFit {
  inside,      // the largest rectangle of the image's aspect inside the film back, centred
  horizontal,  // the film back's width spans the image's width
  vertical,    // the film back's height spans the image's height
};

struct Lens {
  float focal_length_mm = 50.0f;
  // Full-frame 35 mm stills (36 x 24 mm), the back most focal lengths are quoted for.
  Imath::V2f film_back_mm{36.0f, 24.0f};
  FilmFit fit = FilmFit::inside;
  float f_stop = 0.0f;                       // 0: a pinhole, everything sharp
  float focus_distance = 1.0f;               // scene units, from the lens along the view axis
  float scene_units_per_mm = kSceneMillimetre;

  float aperture_radius() const {
    return f_stop > 0.0f ? 0.5f * focal_length_mm / f_stop * scene_units_per_mm : 0.0f;
  }
  // The pinhole whose vertical field of view is fov_y_degrees whatever the image's aspect
  // (the scene files' earlier camera): the film back's height spans the image.
  static Lens vertical_fov(float fov_y_degrees) {
    Lens l;
    l.fit = FilmFit::vertical;
    l.focal_length_mm = 0.5f * l.film_back_mm.y / std::tan(fov_y_degrees * 3.14159265358979f / 360.0f);
    return l;
  }
  // tan of half the image's horizontal and vertical field of view.
  Imath::V2f tan_half_fov(int width, int height) const {
    const float aspect = static_cast<float>(width) / static_cast<float>(height);
    const float back_aspect = film_back_mm.x / film_back_mm.y;
    const bool by_width = fit == FilmFit::horizontal || (fit == FilmFit::inside && back_aspect < aspect);
    const float half_w = by_width ? 0.5f * film_back_mm.x : 0.5f * film_back_mm.y * aspect;
    return {half_w / focal_length_mm, half_w / aspect / focal_length_mm};
  }
};

// A point of the unit disk from a point of the unit square, keeping the square's
// stratification (Shirley & Chiu 1997, concentric mapping); (0.5, 0.5) is the centre.
inline Imath::V2f concentric_disk(float u, float v) {
  const float a = 2.0f * u - 1.0f, b = 2.0f * v - 1.0f;
  if (a == 0.0f && b == 0.0f) return {0.0f, 0.0f};
  constexpr float quarter_pi = 0.785398163397448f;
  if (std::abs(a) > std::abs(b)) return {a * std::cos(quarter_pi * b / a), a * std::sin(quarter_pi * b / a)};
  return {b * std::sin(quarter_pi * a / b), b * std::cos(quarter_pi * a / b)};
}

class Camera {
 public:
  Camera() = default;
  Camera(const Imath::V3f& position, const Imath::V3f& look_at, const Imath::V3f& up, const Lens& lens)
      : position_(position), look_at_(look_at), up_(up), lens_(lens) {
    forward_ = (look_at - position).normalized();
    right_ = forward_.cross(up).normalized();
    true_up_ = right_.cross(forward_);
  }
  // (sx, sy) in pixels from the top-left corner of a width x height image; (lens_u, lens_v)
  // in [0, 1)^2 picks the point of the aperture (the centre at (0.5, 0.5), where every lens
  // gives the pinhole's ray).
  Ray generate(float sx, float sy, int width, int height, float lens_u = 0.5f, float lens_v = 0.5f) const {
    const Imath::V2f t = lens_.tan_half_fov(width, height);
    const float ndc_x = (2.0f * sx / static_cast<float>(width) - 1.0f) * t.x;
    const float ndc_y = (1.0f - 2.0f * sy / static_cast<float>(height)) * t.y;
    const Imath::V3f pinhole = forward_ + right_ * ndc_x + true_up_ * ndc_y;  // unit depth
    const float radius = lens_.aperture_radius();
    if (radius <= 0.0f) return {position_, pinhole.normalized()};
    const Imath::V2f d = concentric_disk(lens_u, lens_v) * radius;
    const Imath::V3f lens_point = position_ + right_ * d.x + true_up_ * d.y;
    const Imath::V3f focus_point = position_ + pinhole * lens_.focus_distance;
    return {lens_point, (focus_point - lens_point).normalized()};
  }
  // Depth of `p` along the view axis (the plane of focus is at depth focus_distance).
  float depth_of(const Imath::V3f& p) const { return (p - position_).dot(forward_); }
  // OpenEXR's worldToCamera (row vectors, p' = p * M): camera at the origin, left-handed,
  // +x right, +y up, +z the view direction.
  Imath::M44f world_to_camera() const {
    const Imath::V3f* axes[3] = {&right_, &true_up_, &forward_};
    Imath::M44f m;  // identity
    for (int j = 0; j < 3; ++j) {
      for (int i = 0; i < 3; ++i) m[i][j] = (*axes[j])[i];
      m[3][j] = -position_.dot(*axes[j]);
    }
    return m;
  }
  // OpenEXR's worldToNDC for a width x height image: after p * M and the divide by w, (x, y)
  // is the point's place on the image, (0, 0) the top-left corner, (1, 1) the bottom right
  // (the same mapping generate() inverts for the lens centre); z / w = 1 / camera depth.
  Imath::M44f world_to_ndc(int width, int height) const {
    const Imath::V2f t = lens_.tan_half_fov(width, height);
    // Camera (x, y, z, 1) -> (x / (2 tx) + z / 2, -y / (2 ty) + z / 2, 1, z).
    const Imath::M44f projection(0.5f / t.x, 0.0f, 0.0f, 0.0f,   //
                                 0.0f, -0.5f / t.y, 0.0f, 0.0f,  //
                                 0.5f, 0.5f, 0.0f, 1.0f,         //
                                 0.0f, 0.0f, 1.0f, 0.0f);
    return world_to_camera() * projection;
  }
  const Imath::V3f& position() const { return position_; }
  const Imath::V3f& look_at() const { return look_at_; }
  const Imath::V3f& up() const { return up_; }
  const Lens& lens() const { return lens_; }

 private:
  Imath::V3f position_{0.0f, 0.0f, 3.0f}, look_at_{0.0f}, up_{0.0f, 1.0f, 0.0f};
  Lens lens_;
  Imath::V3f forward_{0, 0, -1}, right_{1, 0, 0}, true_up_{0, 1, 0};
};

}  // namespace mien::render
