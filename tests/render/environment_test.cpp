// The environment light (render/scene/environment.h): its importance sampling, the white
// furnace under it, and multiple importance sampling against each strategy alone.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

#include "base/input_error.h"
#include "render/integrator/bsdf.h"
#include "render/scene/environment.h"
#include "test_util.h"

namespace mien::render {
namespace {

using Imath::V3f;
using testing::scratch_dir;
using testing::tiny_preset;
constexpr float kPi = std::numbers::pi_v<float>;

// A small studio of high dynamic range: a dim room and two softboxes 100 and 300 times brighter,
// turned by 30 degrees (so the rotation is part of what is checked).
EnvironmentMap small_studio(float rotation = kPi / 6.0f, float intensity = 1.0f) {
  StudioEnvironment st;
  st.width = 64;
  st.height = 32;
  st.ceiling = V3f(0.05f);
  st.horizon = V3f(0.03f, 0.03f, 0.04f);
  st.floor = V3f(0.01f);
  st.softboxes = {{-40.0f, 35.0f, 40.0f, 40.0f, V3f(5.0f, 4.8f, 4.5f)},
                  {120.0f, 10.0f, 20.0f, 50.0f, V3f(9.0f, 9.0f, 10.0f)}};
  return st.rasterised(rotation, intensity);
}

// The solid angle of image cell (u, v) of size (du, dv): 2π² sin θ du dv.
double cell_solid_angle(double v, double du, double dv) {
  return 2.0 * kPi * kPi * std::sin(kPi * v) * du * dv;
}

TEST(EnvironmentMap, PdfIntegratesToOneAndIsWhatSampleReports) {
  const EnvironmentMap env = small_studio();
  // Midpoint rule over a grid four times finer than the texels (the pdf is constant on cells of
  // the map's own frame; the rotation shifts them by a non-integer number of grid cells).
  constexpr int kU = 1024, kV = 512;
  double integral = 0.0;
  for (int y = 0; y < kV; ++y)
    for (int x = 0; x < kU; ++x) {
      const double u = (x + 0.5) / kU, v = (y + 0.5) / kV;
      integral += env.pdf(lat_long_direction(static_cast<float>(u), static_cast<float>(v))) *
                  cell_solid_angle(v, 1.0 / kU, 1.0 / kV);
    }
  EXPECT_NEAR(integral, 1.0, 2e-3);
  std::mt19937 gen(7);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  for (int i = 0; i < 2000; ++i) {
    const EnvironmentSample s = env.sample(uniform(gen), uniform(gen));
    ASSERT_GT(s.pdf, 0.0f);
    EXPECT_NEAR(s.direction.length(), 1.0f, 1e-5f);
    EXPECT_NEAR(s.pdf, env.pdf(s.direction), 1e-3f * s.pdf) << i;
    const V3f l = env.radiance(s.direction);
    EXPECT_EQ(s.radiance, l);
  }
}

// Sampled directions binned over the world's lat-long coordinates (2 × 2 texels a bin, the
// environment turned by 45°, eight texels, so that each bin covers whole texels and its
// probability is exact) against the pdf integrated over each bin: chi-square below its 0.1 %
// point. A sampler that ignored the rotation, sin θ or the softboxes fails by orders of magnitude.
TEST(EnvironmentMap, SampledDirectionsFollowThePdf) {
  const EnvironmentMap env = small_studio(kPi / 4.0f);
  constexpr int kW = 64, kH = 32, kBinsU = kW / 2, kBinsV = kH / 2, kN = 200000;
  std::vector<double> expected(kBinsU * kBinsV, 0.0);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      // The pdf is constant over a texel in (u, v): its probability is pdf · 2π² sin θ · du dv.
      const double u = (x + 0.5) / kW, v = (y + 0.5) / kH;
      const float p = env.pdf(lat_long_direction(static_cast<float>(u), static_cast<float>(v)));
      expected[(y / 2) * kBinsU + x / 2] += p * cell_solid_angle(v, 1.0 / kW, 1.0 / kH) * kN;
    }
  std::vector<double> observed(expected.size(), 0.0);
  std::mt19937 gen(11);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  for (int i = 0; i < kN; ++i) {
    const Imath::V2f uv = lat_long_coordinates(env.sample(uniform(gen), uniform(gen)).direction);
    const int bu = std::min(static_cast<int>(uv.x * kBinsU), kBinsU - 1);
    const int bv = std::min(static_cast<int>(uv.y * kBinsV), kBinsV - 1);
    observed[bv * kBinsU + bu] += 1.0;
  }
  const auto [chi2, dof] = testing::pooled_chi_square(observed, expected);
  EXPECT_LT(chi2, testing::chi_square_critical(dof)) << dof << " degrees of freedom";
  const int bins = dof + 1;
  EXPECT_GT(bins, 300);  // of 512: only the poles' smallest are pooled
}

// White furnace: a white Lambertian sphere inside a constant environment of radiance 1 reflects
// exactly 1 (a convex sphere sees only the environment), whichever strategy found the light.
TEST(EnvironmentMap, WhiteFurnaceSphereReflectsOne) {
  const auto mesh = icosphere(2);
  SceneDescription s = testing::sphere_scene();
  s.lens = Lens::vertical_fov(6.0f);  // pixels near the sphere's centre
  s.lights.clear();
  s.environment.map = std::make_shared<const EnvironmentMap>(16, 8, std::vector<float>(16 * 8 * 3, 1.0f));
  MaterialLibrary looks;
  Material white;
  white.name = "skin";
  white.base_color = V3f(1.0f);
  white.lambertian = true;
  looks.add(white);
  Renderer r(mesh.topology, looks, s, tiny_preset(12, 12, 32, 2, 2));
  const FrameImage image = r.render(mesh.positions, 0);
  double sum = 0.0;
  for (float c : image.beauty) sum += c;
  EXPECT_NEAR(sum / static_cast<double>(image.beauty.size()), 1.0, 0.01);
  // The intensity scales the light, not only what the camera sees.
  s.environment.map = std::make_shared<const EnvironmentMap>(16, 8, std::vector<float>(16 * 8 * 3, 1.0f), 0.0f, 0.5f);
  Renderer half(mesh.topology, looks, s, tiny_preset(12, 12, 32, 2, 2));
  const FrameImage dim = half.render(mesh.positions, 0);
  sum = 0.0;
  for (float c : dim.beauty) sum += c;
  EXPECT_NEAR(sum / static_cast<double>(dim.beauty.size()), 0.5, 0.005);
}

// A glossy plane under the studio, seen from straight above, direct light only: the renderer's
// MIS estimate, the light-sampling estimate alone and the BSDF-sampling estimate alone (both
// computed here with 400,000 samples each) agree.
TEST(EnvironmentMap, MisAgreesWithLightAndBsdfSamplingAlone) {
  const EnvironmentMap env = small_studio(kPi / 6.0f);
  Material m;
  m.name = "skin";
  m.base_color = V3f(0.7f);
  m.roughness = 0.3f;
  m.specular_f0 = 0.04f;
  const V3f n(0.0f, 1.0f, 0.0f), wo(0.0f, 1.0f, 0.0f);
  const SurfaceBsdf bsdf(m, n, wo);
  constexpr int kN = 400000;
  std::mt19937 gen(3);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  double light_only = 0.0, bsdf_only = 0.0;
  for (int i = 0; i < kN; ++i) {
    const EnvironmentSample e = env.sample(uniform(gen), uniform(gen));
    if (e.pdf > 0.0f && e.direction.dot(n) > 0.0f)
      light_only += bsdf.eval(e.direction).y * env.radiance(e.direction).y * e.direction.dot(n) / e.pdf;
    const float u0 = uniform(gen), u1 = uniform(gen), u2 = uniform(gen);
    const BsdfSample b = bsdf.sample(u0, u1, u2);
    if (b.pdf > 0.0f && b.wi.dot(n) > 0.0f) bsdf_only += b.f.y * env.radiance(b.wi).y * b.wi.dot(n) / b.pdf;
  }
  light_only /= kN;
  bsdf_only /= kN;
  EXPECT_NEAR(light_only, bsdf_only, 0.01 * bsdf_only);

  const auto plane = plane_xz(1.0f);
  SceneDescription s = testing::overhead_scene();
  s.lights.clear();
  s.environment.map = std::make_shared<const EnvironmentMap>(env);
  MaterialLibrary looks;
  looks.add(m);
  Renderer r(plane.topology, looks, s, tiny_preset(8, 8, 256, 0, 1));
  const FrameImage image = r.render(plane.positions, 0);
  double mis = 0.0;
  for (std::size_t i = 1; i < image.beauty.size(); i += 3) mis += image.beauty[i];
  mis /= static_cast<double>(image.pixel_count());
  EXPECT_NEAR(mis, 0.5 * (light_only + bsdf_only), 0.015 * bsdf_only);
}

// A map file is read through OpenImageIO and converted to ACEScg from its colour space: a
// PNG's (sRGB: the curve decoded, then Rec.709 to AP1), or the one the scene names: a
// "Linear sRGB" EXR's pure red is AP1's (0.6131, 0.0701, 0.0206) (Bradford, the config's).
TEST(EnvironmentMap, AFileIsConvertedToTheWorkingSpace) {
  const auto dir = scratch_dir("environment_file");
  const ColorConfig colors(ColorConfig::default_path());
  OIIO::ImageBuf image(OIIO::ImageSpec(8, 4, 3, OIIO::TypeDesc::FLOAT));
  const float red[3] = {1.0f, 0.0f, 0.0f};
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) image.setpixel(x, y, red);
  const auto exr = dir / "red.exr";
  ASSERT_TRUE(image.write(exr.string()));
  const V3f l = read_environment_map(exr, colors, "Linear sRGB", 0.0f, 2.0f).radiance(V3f(0.0f, 0.0f, -1.0f));
  EXPECT_NEAR(l.x, 2.0f * 0.6131f, 2e-3f);
  EXPECT_NEAR(l.y, 2.0f * 0.0701f, 2e-3f);
  EXPECT_NEAR(l.z, 2.0f * 0.0206f, 2e-3f);
  // As the file says (OpenImageIO's "Linear" for an EXR: ACEScg), the texels are as they are.
  EXPECT_NEAR(read_environment_map(exr, colors, "", 0.0f, 1.0f).radiance(V3f(1, 0, 0)).x, 1.0f, 1e-5f);
  // An 8-bit PNG of code 128 grey: sRGB-decoded to 0.2158 (IEC 61966-2-1), grey in any primaries.
  OIIO::ImageBuf grey(OIIO::ImageSpec(8, 4, 3, OIIO::TypeDesc::UINT8));
  const float code[3] = {128.0f / 255.0f, 128.0f / 255.0f, 128.0f / 255.0f};
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) grey.setpixel(x, y, code);
  const auto png = dir / "grey.png";
  ASSERT_TRUE(grey.write(png.string()));
  const V3f g = read_environment_map(png, colors, "", 0.0f, 1.0f).radiance(V3f(0, 1, 0));
  for (float c : {g.x, g.y, g.z}) EXPECT_NEAR(c, 0.2158f, 2e-3f);
  // Not a lat-long image: refused, naming the file.
  OIIO::ImageBuf square(OIIO::ImageSpec(4, 4, 3, OIIO::TypeDesc::FLOAT));
  const auto bad = dir / "square.exr";
  ASSERT_TRUE(square.write(bad.string()));
  try {
    read_environment_map(bad, colors, "", 0.0f, 1.0f);
    ADD_FAILURE() << "a square map was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("square.exr"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// A scene picks its environment, rotation and intensity; a studio scene may have no area light.
TEST(EnvironmentMap, SceneFilesChooseTheEnvironment) {
  const auto dir = scratch_dir("environment_scene");
  const auto write = [&](const std::string& body) {
    const auto file = dir / "shot.scene.json";
    std::ofstream(file) << R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0]}, "area_lights": [], )" << body << "}";
    return file;
  };
  const SceneDescription studio = SceneDescription::load(write(R"("environment": {"studio": {"resolution": [64, 32],
      "ceiling": [0.2, 0.2, 0.2], "horizon": [0.1, 0.1, 0.1], "floor": [0.0, 0.0, 0.0],
      "softboxes": [{"azimuth_degrees": 0, "elevation_degrees": 0, "size_degrees": [40, 40], "radiance": [6, 6, 6]}]},
      "rotation_degrees": 90, "intensity": 0.5})"));
  ASSERT_TRUE(studio.environment.sampled());
  EXPECT_TRUE(studio.lights.empty());
  // The softbox at azimuth 0 (−Z) turned by 90° counter-clockwise seen from above: at −X.
  EXPECT_NEAR(studio.environment.radiance(V3f(-1, 0, 0)).x, 3.0f, 1e-4f);
  EXPECT_NEAR(studio.environment.radiance(V3f(0, 1, 0)).x, 0.1f, 1e-3f);
  EXPECT_NEAR(studio.environment.radiance(V3f(0, 0, -1)).x, 0.05f, 1e-3f);
  EXPECT_THROW(SceneDescription::load(write(R"("environment": {"top": [0, 0, 0], "bottom": [0, 0, 0]})")), InputError);
  EXPECT_THROW(SceneDescription::load(write(R"("environment": {"studio": {"resolution": [64, 64]}})")), InputError);
  EXPECT_THROW(SceneDescription::load(write(R"("environment": {"studio": {}, "intensity": -1})")), InputError);
  EXPECT_THROW(SceneDescription::load(write(R"("environment": {"map": "missing.exr"})")), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mien::render
