// Deformation motion blur: the shutter opens and closes on the lines to the neighbouring frames'
// poses, centred on the frame; a translating edge smears over shutter x velocity; a closed
// shutter is the still frame bit for bit; frames are identical whatever the thread count and
// whatever was rendered before.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "render/integrator/pixel_filter.h"
#include "test_util.h"

namespace mien::render {
namespace {

// A plane at depth 1 in front of a pinhole at the origin (looking down -z), covering x >= 0: a
// 2 x 4 grid of squares (1 m), triangulated, so its Loop limit surface keeps the edge x = 0
// straight where the camera sees it (four collinear boundary vertices around y = 0).
MeshTopology half_plane_topology() {
  MeshTopology t;
  t.vertex_count = 15;  // 3 columns (x = 0, 1, 2) x 5 rows (y = -2 .. 2)
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 2; ++c) {
      const int a = r * 3 + c, b = a + 1, d = a + 3, e = a + 4;
      t.triangles.push_back({a, b, e});
      t.triangles.push_back({a, e, d});
    }
  t.triangle_material.assign(t.triangles.size(), 0);
  t.material_names = {"skin"};
  return t;
}

std::vector<Imath::V3f> half_plane_at(float x0) {
  std::vector<Imath::V3f> p;
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 3; ++c) p.emplace_back(x0 + static_cast<float>(c), static_cast<float>(r - 2), -1.0f);
  return p;
}

constexpr int kWidth = 64, kHeight = 4, kSamples = 64;

SceneDescription facing_scene(float shutter_degrees) {
  SceneDescription s;
  s.camera_position = {0.0f, 0.0f, 0.0f};
  s.camera_look_at = {0.0f, 0.0f, -1.0f};
  s.lens = Lens{};  // 50 mm on 36 x 24, a pinhole
  s.lights[0].center = {0.0f, 0.0f, 1.0f};
  s.lights[0].look_at = {0.0f, 0.0f, -1.0f};
  s.environment.top = s.environment.bottom = Imath::V3f(0.0f);
  s.shutter_degrees = shutter_degrees;
  return s;
}

Renderer make_renderer(float shutter_degrees) {
  return Renderer(half_plane_topology(), testing::grey_library(), facing_scene(shutter_degrees),
                  testing::tiny_preset(kWidth, kHeight, kSamples, 1, 1));
}

// One pixel's width on the plane at depth 1.
float pixel_size() { return 2.0f * Lens{}.tan_half_fov(kWidth, kHeight).x / kWidth; }

// Mean and variance (px, px^2) of the edge's spread: the profile's column differences, less
// the columns' 1/12 px^2 and the pixel filter's variance.
struct Spread {
  double mean, variance;
};
Spread spread_of(const FrameImage& image) {
  std::vector<double> alpha(kWidth, 0.0);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) alpha[x] += image.alpha[static_cast<std::size_t>(y) * kWidth + x] / kHeight;
  double sum = 0.0, mean = 0.0, second = 0.0;
  for (int x = 0; x + 1 < kWidth; ++x) {
    const double d = alpha[x + 1] - alpha[x], at = x + 1.0;  // between the two pixels' centres
    sum += d;
    mean += d * at;
    second += d * at * at;
  }
  mean /= sum;
  return {mean, second / sum - mean * mean - 1.0 / 12.0 - PixelFilter(kDefaultPixelFilterWidth).variance()};
}

bool same_pixels(const FrameImage& a, const FrameImage& b) {
  return a.beauty == b.beauty && a.background == b.background && a.alpha == b.alpha && a.depth == b.depth &&
         a.normal == b.normal && a.albedo == b.albedo && a.part_coverage == b.part_coverage;
}

// The edge moves `velocity` px a frame; the shutter sees it for shutter / 360 of that, so its
// image is a ramp of that length (a uniform line spread: variance length^2 / 12) centred on the
// frame's edge (the image's centre line).
TEST(MotionBlur, TranslatingEdgeSpansShutterTimesVelocity) {
  const float velocity_px = 24.0f, v = velocity_px * pixel_size();
  const auto prev = half_plane_at(-v), cur = half_plane_at(0.0f), next = half_plane_at(v);
  for (const float shutter : {90.0f, 180.0f, 360.0f}) {
    Renderer renderer = make_renderer(shutter);
    const Spread s = spread_of(renderer.render(Renderer::FrameMotion{prev, cur, next}, 1));
    const double expected = shutter / 360.0 * velocity_px;
    const double measured = std::sqrt(12.0 * s.variance);
    std::printf("shutter %.0f: blur %.2f px (expected %.2f), centre %.2f px\n", shutter, measured, expected, s.mean);
    EXPECT_NEAR(measured, expected, 0.03 * expected + 0.2) << "shutter " << shutter;
    EXPECT_NEAR(s.mean, 0.5 * kWidth, 0.1) << "shutter " << shutter;
  }
}

// At a clip's first frame the previous pose is the frame's own: the shutter's first half sees
// it still, the second half moves it a quarter of a frame's way.
TEST(MotionBlur, ClipsFirstFrameBlursForward) {
  const float velocity_px = 24.0f, v = velocity_px * pixel_size();
  const auto cur = half_plane_at(0.0f), next = half_plane_at(v);
  Renderer renderer = make_renderer(180.0f);
  const FrameImage image = renderer.render(Renderer::FrameMotion{cur, cur, next}, 1);
  const Spread s = spread_of(image);
  const double length = 0.25 * velocity_px;  // a ramp from the edge to a quarter frame on
  EXPECT_NEAR(std::sqrt(12.0 * s.variance), length, 0.05 * length + 0.2);
  EXPECT_NEAR(s.mean, 0.5 * kWidth + 0.5 * length, 0.15);
}

// A closed shutter renders the frame's own pose as a still frame does, whatever its
// neighbours: bit for bit the render without motion blur (no time drawn, one time step).
TEST(MotionBlur, ClosedShutterIsTheStillFrame) {
  const float v = 24.0f * pixel_size();
  const auto prev = half_plane_at(-v), cur = half_plane_at(0.0f), next = half_plane_at(v);
  Renderer closed = make_renderer(0.0f);
  Renderer open = make_renderer(180.0f);
  const FrameImage still = open.render(cur, 3);
  EXPECT_TRUE(same_pixels(closed.render(Renderer::FrameMotion{prev, cur, next}, 3), still));
  EXPECT_TRUE(same_pixels(open.render(Renderer::FrameMotion{cur, cur, cur}, 3), still));
  EXPECT_FALSE(same_pixels(open.render(Renderer::FrameMotion{prev, cur, next}, 3), still));
}

// A preset without motion blur (preview) renders a moving frame as the still at its own pose,
// whatever the scene's shutter; the presets differ so.
TEST(MotionBlur, PresetWithoutBlurRendersStills) {
  EXPECT_FALSE(preset_by_name("preview").motion_blur);
  EXPECT_TRUE(preset_by_name("film").motion_blur);
  const float v = 24.0f * pixel_size();
  const auto prev = half_plane_at(-v), cur = half_plane_at(0.0f), next = half_plane_at(v);
  RenderPreset stills = testing::tiny_preset(kWidth, kHeight, kSamples, 1, 1);
  stills.motion_blur = false;
  Renderer open = make_renderer(180.0f);
  Renderer no_blur(half_plane_topology(), testing::grey_library(), facing_scene(180.0f), stills);
  EXPECT_TRUE(open.motion_blur());
  EXPECT_FALSE(no_blur.motion_blur());
  EXPECT_TRUE(same_pixels(no_blur.render(Renderer::FrameMotion{prev, cur, next}, 3), open.render(cur, 3)));
}

// A farm renders one frame at a time: a frame is the same whether the renderer rendered others
// before it (moving or still, which changes the BVH's time steps) and on one or two threads.
TEST(MotionBlur, FramesIdenticalWhateverCameBeforeAndThreadCount) {
  const float v = 10.0f * pixel_size();
  const auto a = half_plane_at(-v), b = half_plane_at(0.0f), c = half_plane_at(0.5f * v);
  const auto fresh = [&](const Renderer::FrameMotion& m, int frame, int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    Renderer r = make_renderer(180.0f);
    return r.render(m, frame);
  };
  const Renderer::FrameMotion moving{a, b, c}, still{b, b, b};
  const FrameImage moving_alone = fresh(moving, 2, 2);
  const FrameImage still_alone = fresh(still, 3, 2);
  EXPECT_TRUE(same_pixels(fresh(moving, 2, 1), moving_alone));
  Renderer sequence = make_renderer(180.0f);
  sequence.render(still, 1);
  EXPECT_TRUE(same_pixels(sequence.render(moving, 2), moving_alone));
  EXPECT_TRUE(same_pixels(sequence.render(still, 3), still_alone));
  EXPECT_TRUE(same_pixels(sequence.render(moving, 2), moving_alone));
}

TEST(MotionBlur, RefusesNeighboursOfAnotherSize) {
  Renderer renderer = make_renderer(180.0f);
  const auto cur = half_plane_at(0.0f);
  const std::vector<Imath::V3f> fewer(cur.begin(), cur.end() - 1);
  EXPECT_THROW(renderer.render(Renderer::FrameMotion{fewer, cur, cur}, 1), std::invalid_argument);
}

}  // namespace
}  // namespace mien::render
