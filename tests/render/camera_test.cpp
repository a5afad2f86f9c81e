// The thin-lens camera: framing from focal length and film back, the pinhole it reduces to, and
// depth of field measured in a render against the thin-lens circle of confusion.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "render/integrator/path_tracer.h"
#include "render/scene/camera.h"
#include "render/scene/embree_scene.h"
#include "test_util.h"

namespace mien::render {
namespace {

constexpr float kPi = 3.14159265358979f;

// The pinhole ray of the scene files' earlier camera, written out from its definition: the
// vertical field of view fov_y, the horizontal one from the image's aspect.
Imath::V3f fov_ray(const Imath::V3f& forward, const Imath::V3f& right, const Imath::V3f& up, float fov_y,
                   float sx, float sy, int w, int h) {
  const float t = std::tan(fov_y * kPi / 360.0f), aspect = static_cast<float>(w) / static_cast<float>(h);
  return (forward + right * ((2.0f * sx / w - 1.0f) * t * aspect) + up * ((1.0f - 2.0f * sy / h) * t)).normalized();
}

TEST(Camera, PinholeMatchesTheFieldOfViewProjection) {
  const Imath::V3f pos(0.3f, 0.5f, 4.0f), target(0.0f, 0.1f, 0.0f), up(0.0f, 1.0f, 0.0f);
  const Imath::V3f forward = (target - pos).normalized(), right = forward.cross(up).normalized();
  const Imath::V3f true_up = right.cross(forward);
  for (const float fov : {6.0f, 35.0f, 90.0f}) {
    const Camera cam(pos, target, up, Lens::vertical_fov(fov));
    for (const auto& [w, h] : {std::pair{64, 36}, std::pair{36, 64}})
      for (const auto& [sx, sy] : {std::pair{0.0f, 0.0f}, std::pair{20.5f, 7.25f}, std::pair{36.0f, 36.0f}}) {
        const Ray r = cam.generate(sx, sy, w, h);
        EXPECT_EQ(r.origin, pos);
        EXPECT_LT((r.direction - fov_ray(forward, right, true_up, fov, sx, sy, w, h)).length(), 1e-6f);
      }
  }
  // A 50 mm lens on a 36 x 24 mm back: a 3:2 or taller image is framed by the back's height, a
  // 16:9 one (wider than the back) by its width; "horizontal" and "vertical" force one.
  Lens lens;
  const float fov_24 = 2.0f * std::atan(12.0f / 50.0f) * 180.0f / kPi;
  const float fov_x_36 = 2.0f * std::atan(18.0f / 50.0f);
  EXPECT_NEAR(lens.tan_half_fov(48, 32).y, std::tan(fov_24 * kPi / 360.0f), 1e-6f);
  EXPECT_NEAR(lens.tan_half_fov(32, 48).y, 12.0f / 50.0f, 1e-6f);
  EXPECT_NEAR(lens.tan_half_fov(64, 36).x, std::tan(fov_x_36 / 2.0f), 1e-6f);
  EXPECT_NEAR(lens.tan_half_fov(64, 36).y, std::tan(fov_x_36 / 2.0f) * 36.0f / 64.0f, 1e-6f);
  lens.fit = FilmFit::vertical;
  EXPECT_NEAR(lens.tan_half_fov(64, 36).y, 12.0f / 50.0f, 1e-6f);
  lens.fit = FilmFit::horizontal;
  EXPECT_NEAR(lens.tan_half_fov(32, 48).x, 18.0f / 50.0f, 1e-6f);
  // An open aperture's centre gives the pinhole's ray; every lens point's ray through a film
  // point meets the others on the plane of focus.
  Lens open;
  open.f_stop = 2.0f;
  open.focus_distance = 1.7f;
  const Camera pinhole(pos, target, up, Lens{}), thin(pos, target, up, open);
  const Ray centre = thin.generate(10.5f, 20.5f, 64, 36);
  EXPECT_EQ(centre.origin, pos);
  EXPECT_LT((centre.direction - pinhole.generate(10.5f, 20.5f, 64, 36).direction).length(), 1e-6f);
  const Imath::V3f on_focus = centre.origin + centre.direction * (1.7f / centre.direction.dot(forward));
  for (const auto& [u, v] : {std::pair{0.0f, 0.0f}, std::pair{0.9f, 0.2f}, std::pair{0.3f, 0.99f}}) {
    const Ray r = thin.generate(10.5f, 20.5f, 64, 36, u, v);
    EXPECT_GT((r.origin - pos).length(), 1e-4f);
    EXPECT_LE((r.origin - pos).length(), open.aperture_radius() * 1.0001f);
    const float t = (1.7f - thin.depth_of(r.origin)) / r.direction.dot(forward);
    EXPECT_LT((r.origin + r.direction * t - on_focus).length(), 1e-5f);
  }
}

TEST(Camera, ConcentricDiskCoversTheDiskUniformly) {
  // Over a fine grid of the square: the uniform disk's radial moments E[r^2] = 1/2 and
  // E[r^4] = 1/3, and each eighth of the disk an eighth of the points.
  const int n = 400;
  double r2 = 0.0, r4 = 0.0;
  std::vector<int> sector(8);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Imath::V2f d = concentric_disk((i + 0.5f) / n, (j + 0.5f) / n);
      ASSERT_LE(d.length(), 1.0f + 1e-6f);
      r2 += d.length2();
      r4 += d.length2() * d.length2();
      ++sector[static_cast<int>((std::atan2(d.y, d.x) + kPi) / (2.0f * kPi) * 8.0f) % 8];
    }
  EXPECT_NEAR(r2 / (n * n), 0.5, 1e-4);
  EXPECT_NEAR(r4 / (n * n), 1.0 / 3.0, 1e-4);
  for (int c : sector) EXPECT_NEAR(c, n * n / 8, n);  // the grid points on the diagonals fall to one side
}

// The blur's diameter in pixels from an edge profile: the edge spread of a uniform disk of
// radius R has the line spread sqrt(R^2 - x^2), whose variance is R^2 / 4; the pixel filter adds
// its variance and the column difference 1/12 px^2.
double blur_diameter_px(const std::vector<double>& profile) {
  double sum = 0.0, mean = 0.0, second = 0.0;
  for (std::size_t x = 0; x + 1 < profile.size(); ++x) {
    const double d = profile[x + 1] - profile[x], at = x + 0.5;
    sum += d;
    mean += d * at;
    second += d * at * at;
  }
  mean /= sum;
  const double variance = second / sum - mean * mean - PixelFilter(kDefaultPixelFilterWidth).variance() - 1.0 / 12.0;
  return 4.0 * std::sqrt(std::max(variance, 0.0));
}

TEST(Camera, DepthOfFieldBlursByTheThinLensCircleOfConfusion) {
  // 50 mm at f/1.4 focused at 1 m; 96 x 64 px on the 36 x 24 mm back.
  Lens lens;
  lens.f_stop = 1.4f;
  lens.focus_distance = 1.0f;
  const int w = 96, h = 64, spp = 64;
  const double f = lens.focal_length_mm, s = 1000.0, aperture = f / lens.f_stop;
  // At the focus distance the edge stays the pixel filter's width.
  EXPECT_LT(blur_diameter_px(testing::edge_profile(lens, 1.0f, w, h, spp)), 0.5);
  for (const double d : {250.0, 400.0, 4000.0}) {  // mm, in front of and behind the plane of focus
    // The thin-lens circle of confusion on the sensor, which sits at the image distance v;
    // seen at the framing's scale (the back's height over the focal length spans h pixels).
    const double coc_mm = aperture * f * std::abs(d - s) / (d * (s - f));
    const double v = f * s / (s - f);
    const double expected_px = coc_mm / v * f / lens.film_back_mm.y * h;
    const double measured = blur_diameter_px(testing::edge_profile(lens, static_cast<float>(d / 1000.0), w, h, spp));
    EXPECT_NEAR(measured, expected_px, 0.03 * expected_px + 0.1) << "depth " << d << " mm";
    // The edge itself stays at x = 0 (the centre column): the blur is symmetric.
  }
}

}  // namespace
}  // namespace mien::render
