// Light-transport checks against values computed in the test: the BSDF's sampling against its
// own pdf (chi-square over a histogram of directions), a hard shadow, and the interreflections
// inside a closed diffuse sphere.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "render/integrator/bsdf.h"
#include "render/integrator/sampler.h"
#include "test_util.h"

namespace mien::render {
namespace {

// Samples SurfaceBsdf::sample kDraws times and bins the valid directions by (cos theta, phi)
// around n; each bin's expected count is kDraws times the integral of pdf() over the bin
// (midpoint rule on a fine grid), so the test also checks that pdf() integrates to the share of
// valid samples. Bins expecting fewer than 5 samples are merged into one. Returns the
// chi-square statistic and its degrees of freedom.
std::pair<double, int> bsdf_chi_square(const Material& m, float cos_o) {
  constexpr int kThetaBins = 16, kPhiBins = 32, kSub = 12, kDraws = 400000;
  const Imath::V3f n(0.0f, 0.0f, 1.0f);
  const Imath::V3f wo(std::sqrt(1.0f - cos_o * cos_o), 0.0f, cos_o);
  const SurfaceBsdf bsdf(m, n, wo);
  const auto bin_of = [&](const Imath::V3f& w) {
    const int t = std::min(kThetaBins - 1, static_cast<int>(w.z * kThetaBins));
    float phi = std::atan2(w.y, w.x);
    if (phi < 0.0f) phi += 2.0f * kPi;
    const int p = std::min(kPhiBins - 1, static_cast<int>(phi / (2.0f * kPi) * kPhiBins));
    return t * kPhiBins + p;
  };
  std::vector<double> observed(kThetaBins * kPhiBins, 0.0), expected(kThetaBins * kPhiBins, 0.0);
  SampleStream rng(0, 1, 2, 3);
  for (int i = 0; i < kDraws; ++i) {
    const float u0 = rng.next(), u1 = rng.next(), u2 = rng.next();
    const BsdfSample s = bsdf.sample(u0, u1, u2);
    if (s.pdf > 0.0f && s.wi.z > 0.0f) observed[bin_of(s.wi)] += 1.0;
  }
  // Solid angle is dz dphi on the hemisphere (z = cos theta).
  const double dz = 1.0 / (kThetaBins * kSub), dphi = 2.0 * kPi / (kPhiBins * kSub);
  for (int t = 0; t < kThetaBins * kSub; ++t)
    for (int p = 0; p < kPhiBins * kSub; ++p) {
      const double z = (t + 0.5) * dz, phi = (p + 0.5) * dphi, r = std::sqrt(1.0 - z * z);
      const Imath::V3f wi(static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)),
                          static_cast<float>(z));
      expected[(t / kSub) * kPhiBins + p / kSub] += kDraws * bsdf.pdf(wi) * dz * dphi;
    }
  return testing::pooled_chi_square(observed, expected);
}


struct LobeCase {
  const char* what;
  float albedo, f0, roughness, cos_o;
  float lobe_2_weight = 0.0f, lobe_2_roughness = 0.3f;  // the second GGX lobe, none by default
  bool lambertian = false;
};

class BsdfSampling : public ::testing::TestWithParam<LobeCase> {};

// Each case weights the lobes differently: mostly diffuse, mostly specular (black base, so
// the GGX lobe takes 90 % of the samples), rough and smooth, head-on and grazing views.
TEST_P(BsdfSampling, HistogramMatchesPdf) {
  const LobeCase c = GetParam();
  Material m;
  m.base_color = Imath::V3f(c.albedo);
  m.specular_f0 = c.f0;
  m.roughness = c.roughness;
  m.specular_lobe_2_weight = c.lobe_2_weight;
  m.specular_lobe_2_roughness = c.lobe_2_roughness;
  m.lambertian = c.lambertian;
  const auto [chi2, dof] = bsdf_chi_square(m, c.cos_o);
  ASSERT_GT(dof, 20) << c.what;
  EXPECT_LT(chi2, testing::chi_square_critical(dof)) << c.what << ": chi-square " << chi2 << " with " << dof << " dof";
}
INSTANTIATE_TEST_SUITE_P(
    Lobes, BsdfSampling,
    ::testing::Values(LobeCase{"diffuse", 0.8f, 0.02f, 0.5f, 0.9f}, LobeCase{"diffuse_grazing", 0.8f, 0.02f, 0.5f, 0.25f},
                      LobeCase{"ggx_rough", 0.0f, 0.5f, 0.6f, 0.8f}, LobeCase{"ggx_smooth", 0.0f, 0.5f, 0.3f, 0.6f},
                      LobeCase{"skin", 0.5f, 0.028f, 0.45f, 0.5f},
                      LobeCase{"dual_lobe_ggx", 0.0f, 0.5f, 0.2f, 0.7f, 0.3f, 0.7f},
                      LobeCase{"lambert_grazing", 0.8f, 0.0f, 0.5f, 0.2f, 0.0f, 0.3f, true}),
    [](const auto& info) { return std::string(info.param.what); });

// A Lambertian material is albedo / pi at every pair of directions, with no specular part, and
// its directional albedo is its base colour at any view angle (the Fresnel-coupled base's
// falls to albedo (1 - F(n.wo)) at grazing views).
TEST(SurfaceBsdf, LambertianReflectsItsAlbedoAtEveryAngle) {
  Material m;
  m.base_color = Imath::V3f(0.8f, 0.5f, 0.2f);
  m.lambertian = true;
  const Imath::V3f n(0.0f, 0.0f, 1.0f);
  for (float cos_o : {1.0f, 0.5f, 0.05f}) {
    const Imath::V3f wo(std::sqrt(1.0f - cos_o * cos_o), 0.0f, cos_o);
    const SurfaceBsdf bsdf(m, n, wo);
    for (const Imath::V3f& wi : {Imath::V3f(0.0f, 0.0f, 1.0f), Imath::V3f(-0.6f, 0.0f, 0.8f),
                                 Imath::V3f(0.0f, 0.999f, 0.0447f)}) {
      const BsdfValue f = bsdf.eval_lobes(wi.normalized());
      EXPECT_FLOAT_EQ(f.diffuse.x, 0.8f / kPi);
      EXPECT_FLOAT_EQ(f.diffuse.z, 0.2f / kPi);
      EXPECT_EQ(f.specular, Imath::V3f(0.0f));
      EXPECT_FLOAT_EQ(bsdf.pdf(wi.normalized()), wi.normalized().z / kPi);
    }
    // Cosine-weighted sampling: f cos / pdf is the albedo itself for every sample.
    SampleStream rng(0, 0, 0, 1);
    for (int i = 0; i < 1000; ++i) {
      const BsdfSample s = bsdf.sample(rng.next(), rng.next(), rng.next());
      ASSERT_GT(s.pdf, 0.0f);
      ASSERT_NEAR(s.f.x * s.wi.z / s.pdf, 0.8f, 1e-5f) << "cos " << cos_o;
    }
  }
}

// A hard shadow: a plate between a small light and the floor. With direct light only, the
// floor under the plate's umbra gets exactly nothing (both strategies, light sampling and BSDF
// rays that would reach the light, are blocked); without the plate it is lit.
TEST(PathTracer, OccluderCastsAHardShadow) {
  const auto floor = plane_xz(50.0f);
  const auto plate = plane_xz(0.4f, 1.0f);
  ProceduralMesh both = floor;
  for (const auto& p : plate.positions) both.positions.push_back(p + Imath::V3f(-0.75f, 0.0f, 0.0f));
  for (const auto& t : plate.topology.triangles) both.topology.triangles.push_back({t[0] + 4, t[1] + 4, t[2] + 4});
  both.topology.triangle_material.assign(both.topology.triangles.size(), 0);
  both.topology.vertex_count = 8;
  SceneDescription s = testing::overhead_scene();  // looks down at the origin, past the plate
  s.lights[0].center = {-1.5f, 2.0f, 0.0f};      // the plate (x in [-1.15, -0.35] at y = 1) lies between
  s.lights[0].look_at = {0.0f, 0.0f, 0.0f};
  s.lights[0].width = s.lights[0].height = 0.2f;
  s.lights[0].radiance = Imath::V3f(50.0f);
  const auto preset = testing::tiny_preset(8, 8, 16, 0, 1);
  const FrameImage shadowed = Renderer(both.topology, testing::grey_library(0.5f, 0.04f, 0.5f), s, preset).render(both.positions, 0);
  const FrameImage lit = Renderer(floor.topology, testing::grey_library(0.5f, 0.04f, 0.5f), s, preset).render(floor.positions, 0);
  double lit_sum = 0.0;
  for (std::size_t i = 0; i < shadowed.pixel_count(); ++i) {
    EXPECT_EQ(shadowed.alpha[i], 1.0f);  // the camera sees the floor, not the plate
    for (int c = 0; c < 3; ++c) EXPECT_EQ(shadowed.beauty[3 * i + c], 0.0f) << i;
    lit_sum += lit.beauty[3 * i + 1];
  }
  // Unshadowed: the small light as a point, radiance albedo * L * A * cos_floor * cos_light /
  // (pi r^2) times the diffuse base's (21/20)(1 - (1 - cos)^5) (bsdf.h); the GGX lobe adds a
  // little, so 10 % above is allowed.
  const double r2 = 1.5 * 1.5 + 2.0 * 2.0, cos_floor = 2.0 / std::sqrt(r2);
  const double expected = 0.5 * 50.0 * 0.04 * cos_floor / (kPi * r2) * (21.0 / 20.0) * (1.0 - std::pow(1.0 - cos_floor, 5.0));
  const double mean = lit_sum / static_cast<double>(lit.pixel_count());
  EXPECT_GT(mean, 0.98 * expected);
  EXPECT_LT(mean, 1.10 * expected);
}

// Several lights: each is sampled at every vertex and MIS-weighted against the BSDF rays that
// reach it, so a floor under two lights is lit by the sum of each alone.
TEST(PathTracer, TwoLightsAddUp) {
  const auto floor = plane_xz(50.0f);
  SceneDescription s = testing::overhead_scene();
  SceneDescription::AreaLight key, fill;
  key.center = {-1.0f, 2.0f, 0.0f};
  key.radiance = Imath::V3f(8.0f);
  fill.center = {1.5f, 1.0f, 0.5f};
  fill.width = 2.0f;
  fill.radiance = {0.5f, 1.0f, 2.0f};  // dimmer and bluer
  const auto preset = testing::tiny_preset(8, 8, 256, 0, 2);
  const auto render = [&](std::vector<SceneDescription::AreaLight> lights) {
    s.lights = std::move(lights);
    const FrameImage img = Renderer(floor.topology, testing::grey_library(0.5f, 0.04f, 0.3f), s, preset).render(floor.positions, 0);
    Imath::V3d sum(0.0);
    for (std::size_t i = 0; i < img.pixel_count(); ++i)
      sum += Imath::V3d(img.beauty[3 * i], img.beauty[3 * i + 1], img.beauty[3 * i + 2]);
    return sum / static_cast<double>(img.pixel_count());
  };
  const Imath::V3d a = render({key}), b = render({fill}), both = render({key, fill});
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(both[c], a[c] + b[c], 0.03 * (a[c] + b[c])) << c;
  EXPECT_GT(b[2], b[0]);
}

// Interreflection furnace: the inside of a closed Lambertian sphere (radius R, albedo rho) lit
// by a small light at its centre. Seen from any point of a sphere's inside, a wall element dA
// subtends the form factor dA / (4 pi R^2) whatever the two points (cos_x = cos_y = d / 2R),
// so everything reflected once or more spreads uniformly: after the direct light's flux Phi
// has been reflected once, the wall's irradiance from all further light is
//   E_ind = rho Phi / (4 pi R^2) (1 + rho + rho^2 + ...) = rho Phi / (4 pi R^2 (1 - rho)),
// and every wall point sends L_ind = rho E_ind / pi towards the camera on top of its direct
// light. A render with many bounces minus the direct-only render of the same samples (the
// first vertex draws the same numbers in both) is that indirect radiance alone. At rho = 0.8
// the series needs five bounces on average and a path lives on past the roulette for many, so
// the estimate is only right when a surviving path is divided by its survival probability.
class InterreflectionFurnace : public ::testing::TestWithParam<float> {};

TEST_P(InterreflectionFurnace, IndirectLightMatchesTheClosedForm) {
  const float rho = GetParam();
  // 20480 flat triangles with their vertices on the sphere: 0.03 % less area than the sphere.
  // At 4096 samples (standard error 0.1 %) this sphere and one of 81920 triangles both came
  // out within 0.2 % of the closed form, at either albedo.
  const auto sphere = icosphere(5);
  MaterialLibrary looks;
  Material wall;
  wall.name = "skin";
  wall.base_color = Imath::V3f(rho);
  wall.lambertian = true;
  looks.add(wall);
  SceneDescription s;
  // Two back-to-back squares at the centre, one lighting each hemisphere, small enough that
  // their emitting faces swallow a negligible share of the reflected light (2 A / 4 pi R^2 =
  // 6e-5 of it per bounce).
  const float side = 0.02f, Le = 5000.0f;
  for (const float up : {1.0f, -1.0f}) {
    SceneDescription::AreaLight l;
    l.center = Imath::V3f(0.0f);
    l.look_at = {0.0f, up, 0.0f};
    l.width = l.height = side;
    l.radiance = Imath::V3f(Le);
    s.lights.push_back(l);
  }
  s.lights.erase(s.lights.begin());  // the default light
  // The camera looks at the wall from above the lights' plane; no camera ray meets a light.
  s.camera_position = {0.0f, 0.3f, 0.2f};
  s.camera_look_at = {0.0f, 0.3f, 1.0f};
  s.lens = Lens::vertical_fov(30.0f);
  // Roulette after the production presets' 3 bounces; at most 200 bounces, which leaves out
  // rho^200 of the series. 1024 samples of 16 x 16 pixels: a standard error near 0.2 %.
  auto preset = testing::tiny_preset(16, 16, 1024, 0, 200);
  preset.russian_roulette_depth = 3;
  const FrameImage full = Renderer(sphere.topology, looks, s, preset).render(sphere.positions, 0);
  preset.max_depth = 1;
  const FrameImage direct = Renderer(sphere.topology, looks, s, preset).render(sphere.positions, 0);

  const double pi = 3.14159265358979, area = side * side;
  const double flux = 2.0 * pi * Le * area;  // a one-sided Lambertian emitter sends pi L A
  const double e_indirect = rho * flux / (4.0 * pi * (1.0 - rho));
  const double expected = rho * e_indirect / pi;
  // The mean over pixels, and its standard error from the pixels' spread (each pixel an
  // independent estimate of the same uniform value).
  double sum = 0.0, sum2 = 0.0;
  const double n = static_cast<double>(full.pixel_count());
  for (std::size_t i = 0; i < full.pixel_count(); ++i) {
    ASSERT_EQ(full.alpha[i], 1.0f);
    const double d = full.beauty[3 * i + 1] - direct.beauty[3 * i + 1];
    sum += d;
    sum2 += d * d;
  }
  const double indirect = sum / n, standard_error = std::sqrt((sum2 / n - indirect * indirect) / (n - 1.0));
  EXPECT_LT(standard_error, 0.0025 * expected) << "too few samples for a 1 % test";
  EXPECT_NEAR(indirect, expected, 0.01 * expected) << "rho " << rho;
}
INSTANTIATE_TEST_SUITE_P(Albedos, InterreflectionFurnace, ::testing::Values(0.5f, 0.8f));

}  // namespace
}  // namespace mien::render
