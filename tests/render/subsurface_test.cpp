// Random-walk subsurface scattering (render/integrator/subsurface.h): the walk against
// radiative-transfer theory computed here, the white furnace, the AOV and determinism.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "render/integrator/sampler.h"
#include "render/integrator/subsurface.h"
#include "test_util.h"

namespace mien::render {
namespace {

using Imath::V3f;

// Chandrasekhar's H-function for isotropic scattering at mu = 1, solved here from its nonlinear
// integral equation 1/H(mu) = sqrt(1 - w) + (w/2) \int_0^1 mu' H(mu') / (mu + mu') dmu' by
// fixed-point iteration on midpoint nodes (a different route from the renderer's closed form).
double h_function_at_one(double w) {
  constexpr int kNodes = 400;
  std::vector<double> mu(kNodes), h(kNodes, 1.0), next(kNodes);
  for (int i = 0; i < kNodes; ++i) mu[i] = (i + 0.5) / kNodes;
  const auto inverse_h = [&](double m) {
    double integral = 0.0;
    for (int j = 0; j < kNodes; ++j) integral += mu[j] * h[j] / (m + mu[j]);
    return std::sqrt(1.0 - w) + 0.5 * w * integral / kNodes;
  };
  for (int iteration = 0; iteration < 5000; ++iteration) {
    double change = 0.0;
    for (int i = 0; i < kNodes; ++i) {
      next[i] = 1.0 / inverse_h(mu[i]);
      change = std::max(change, std::abs(next[i] - h[i]));
    }
    h.swap(next);
    if (change < 1e-12) break;
  }
  return 1.0 / inverse_h(1.0);
}

// Total reflectance of a semi-infinite index-matched medium under a normally incident beam.
double plane_albedo(double w) { return 1.0 - h_function_at_one(w) * std::sqrt(1.0 - w); }

// A closed box, 2*half_width wide in x and z, from y = -depth up to its top face at y = 0.
ProceduralMesh slab(float half_width, float depth) {
  ProceduralMesh m = cube_quads();
  for (V3f& p : m.positions) p = V3f(p.x * half_width, (p.y - 1.0f) * 0.5f * depth, p.z * half_width);
  return m;
}

// Mean exit weight per channel (and its standard error) of walks entering the slab's top at
// its centre, straight down: the slab's reflectance of a normally incident beam.
struct Estimate {
  V3f mean, standard_error;
};
Estimate slab_reflectance(const SubsurfaceMedium& medium, int walks) {
  // 400 mean free paths of the thinnest channel on each side: semi-infinite for the walk.
  const float extent = 400.0f / std::min({medium.extinction.x, medium.extinction.y, medium.extinction.z});
  const ProceduralMesh box = slab(extent, extent);
  EmbreeScene scene(box.topology);
  scene.update(box.positions);
  Imath::V3d sum(0.0), sum2(0.0);
  for (int i = 0; i < walks; ++i) {
    SampleStream rng(0, i, 0, 0);
    const auto exit = random_walk(scene, V3f(0.0f, -1e-4f, 0.0f), V3f(0.0f, -1.0f, 0.0f), medium, rng);
    if (!exit) continue;
    EXPECT_GT(exit->direction.y, 0.0f);  // it leaves through the top
    for (int c = 0; c < 3; ++c) {
      sum[c] += exit->weight[c];
      sum2[c] += static_cast<double>(exit->weight[c]) * exit->weight[c];
    }
  }
  Estimate e;
  for (int c = 0; c < 3; ++c) {
    const double mean = sum[c] / walks;
    e.mean[c] = static_cast<float>(mean);
    e.standard_error[c] = static_cast<float>(std::sqrt((sum2[c] / walks - mean * mean) / walks));
  }
  return e;
}

TEST(Subsurface, ReflectanceAndItsInverseAgreeWithTheIntegralEquation) {
  for (double w : {0.3, 0.7, 0.9, 0.99, 0.9999}) {
    const double expected = plane_albedo(w);
    EXPECT_NEAR(semi_infinite_reflectance(w), expected, 1e-5) << w;
    EXPECT_NEAR(single_scattering_albedo_for(static_cast<float>(expected)), w, 2e-4 * (1.0 - w) + 1e-6) << w;
  }
  // Known values (Chandrasekhar's table of H for isotropic scattering): H(1) = 1.2513 at w = 0.5.
  EXPECT_NEAR(h_function_at_one(0.5), 1.2513, 1e-4);
  EXPECT_EQ(single_scattering_albedo_for(1.0f), 1.0f);  // a white medium absorbs nothing
  EXPECT_EQ(single_scattering_albedo_for(0.0f), 0.0f);
}

// The chromatic walk in a slab: each channel has its own extinction and single-scattering
// albedo; each must reflect what the semi-infinite theory says for its albedo alone.
TEST(Subsurface, SlabReflectanceMatchesRadiativeTransfer) {
  SubsurfaceMedium medium;
  medium.extinction = V3f(1.0f, 2.5f, 6.0f);
  medium.single_scattering_albedo = V3f(0.8f, 0.95f, 0.99f);
  const Estimate e = slab_reflectance(medium, 250000);
  for (int c = 0; c < 3; ++c) {
    const double expected = plane_albedo(medium.single_scattering_albedo[c]);
    // The tolerance below is three standard errors or more.
    EXPECT_LT(e.standard_error[c], 0.005 * expected) << c;
    std::printf("channel %d: walk %.5f +- %.5f, theory %.5f\n", c, e.mean[c], e.standard_error[c], expected);
    EXPECT_NEAR(e.mean[c], expected, 0.015 * expected) << "channel " << c;
  }
}

// A material's base colour is the multiple-scattering albedo: the medium made from it reflects
// that colour from a slab, whatever its mean free paths.
TEST(Subsurface, MediumFromBaseColourReflectsIt) {
  const V3f albedo(0.75f, 0.45f, 0.3f);
  const SubsurfaceMedium medium = subsurface_medium(albedo, V3f(3.0f, 1.5f, 0.7f));
  EXPECT_NEAR(medium.extinction.x, 1.0f / 3.0f, 1e-6f);
  const Estimate e = slab_reflectance(medium, 60000);
  for (int c = 0; c < 3; ++c) {
    std::printf("channel %d: walk %.5f +- %.5f, base colour %.5f\n", c, e.mean[c], e.standard_error[c], albedo[c]);
    EXPECT_NEAR(e.mean[c], albedo[c], 0.02 * albedo[c]) << "channel " << c;
  }
}

// The look's teeth: their medium (base colour and dentin's mean free paths, looks/materials.json)
// reflects from a slab what radiative transfer computed here says for its single-scattering
// albedo, and that is the off-white base colour.
TEST(Subsurface, TeethSlabReflectsTheirOffWhite) {
  const Material& teeth = MaterialLibrary::load(MaterialLibrary::default_path()).find("teeth");
  ASSERT_TRUE(teeth.has_subsurface());
  const SubsurfaceMedium medium = subsurface_medium(teeth.base_color, teeth.mean_free_path_mm);
  const Estimate e = slab_reflectance(medium, 40000);
  for (int c = 0; c < 3; ++c) {
    const double expected = plane_albedo(medium.single_scattering_albedo[c]);
    std::printf("channel %d: walk %.5f +- %.5f, theory %.5f, base colour %.5f\n", c, e.mean[c], e.standard_error[c],
                expected, teeth.base_color[c]);
    EXPECT_NEAR(e.mean[c], expected, 0.02 * expected) << "channel " << c;
    EXPECT_NEAR(expected, teeth.base_color[c], 1e-3) << "channel " << c;
  }
}

// A sheet of another material across a slab (the gums through the teeth's roots): a walk that
// leaves only through its own surface (WalkBoundary) passes it and reflects what the slab alone
// does; a walk that ends at any surface stops at the sheet, and the slab reflects less.
TEST(Subsurface, OwnSurfaceWalksPassAnotherPartsSurface) {
  SubsurfaceMedium medium;
  medium.extinction = V3f(1.0f);
  medium.single_scattering_albedo = V3f(0.99f);
  const float extent = 400.0f;
  ProceduralMesh mesh = slab(extent, extent);
  const ProceduralMesh sheet = plane_xz(0.5f * extent, -2.0f);  // two mean free paths down
  const int first = mesh.topology.vertex_count;
  mesh.positions.insert(mesh.positions.end(), sheet.positions.begin(), sheet.positions.end());
  for (const auto& t : sheet.topology.triangles) {
    mesh.topology.triangles.push_back({t[0] + first, t[1] + first, t[2] + first});
    mesh.topology.triangle_material.push_back(1);
    mesh.topology.polygon_sizes.push_back(3);
  }
  mesh.topology.vertex_count += sheet.topology.vertex_count;
  mesh.topology.material_names = {"teeth", "gums"};
  EmbreeScene scene(mesh.topology);
  scene.update(mesh.positions);
  const WalkBoundary own{mesh.topology.triangle_material, 0};
  // Mean weight of the walks that leave through the slab's top.
  const auto reflectance = [&](const WalkBoundary* boundary) {
    double sum = 0.0;
    constexpr int kWalks = 20000;
    for (int i = 0; i < kWalks; ++i) {
      SampleStream rng(0, i, 0, 0);
      const auto exit = random_walk(scene, V3f(0.0f, -1e-4f, 0.0f), V3f(0.0f, -1.0f, 0.0f), medium, rng, 0.0f, boundary);
      if (exit && mesh.topology.triangle_material[exit->hit.prim_id] == 0 && exit->direction.y > 0.0f) sum += exit->weight.x;
    }
    return sum / kWalks;
  };
  const double expected = plane_albedo(0.99), passing = reflectance(&own), stopping = reflectance(nullptr);
  std::printf("own surface %.4f, any surface %.4f, theory %.4f\n", passing, stopping, expected);
  EXPECT_NEAR(passing, expected, 0.03 * expected);
  EXPECT_LT(stopping, 0.8 * expected);
}

TEST(Subsurface, RefractionFollowsSnell) {
  EXPECT_NEAR(ior_from_f0(0.028f), 1.40f, 0.005f);
  EXPECT_FLOAT_EQ(ior_from_f0(0.0f), 1.0f);
  const V3f n(0.0f, 0.0f, 1.0f);
  const float sin_i = std::sin(0.8f);
  const V3f wo(sin_i, 0.0f, std::cos(0.8f));
  const V3f t = refract_into(wo, n, 1.4f);
  EXPECT_NEAR(t.length(), 1.0f, 1e-6f);
  EXPECT_LT(t.z, 0.0f);
  EXPECT_NEAR(-t.x, sin_i / 1.4f, 1e-5f);  // on the far side of the normal, bent towards it
  const V3f straight = refract_into(wo, n, 1.0f);
  EXPECT_NEAR((straight + wo).length(), 0.0f, 1e-6f);
}

// Skin-like material on a sphere of radius 1 m; its mean free paths are long enough that the
// walks cross the sphere well within kMaxWalkSteps.
MaterialLibrary subsurface_library(float albedo) {
  MaterialLibrary lib;
  Material m;
  m.name = "skin";
  m.base_color = V3f(albedo);
  m.roughness = 0.45f;
  m.specular_f0 = 0.028f;
  m.specular_lobe_2_weight = 0.15f;
  m.specular_lobe_2_roughness = 0.25f;
  m.mean_free_path_mm = V3f(500.0f, 250.0f, 125.0f);
  lib.add(m);
  return lib;
}

SceneDescription furnace_scene() {
  SceneDescription s = testing::sphere_scene();
  s.lens = Lens::vertical_fov(6.0f);  // pixels near the sphere's centre, where wo ~ n
  s.lights[0].center = {0.0f, 0.0f, 100.0f};
  s.lights[0].look_at = {0.0f, 0.0f, 200.0f};  // faces away: never seen from the sphere
  s.environment.top = s.environment.bottom = V3f(1.0f);
  return s;
}

double channel_mean(const std::vector<float>& rgb, int c) {
  double s = 0.0;
  for (std::size_t i = c; i < rgb.size(); i += 3) s += rgb[i];
  return s / static_cast<double>(rgb.size() / 3);
}

// White furnace: a white skin (albedo 1 under both specular lobes) in a uniform environment of
// radiance 1 neither loses nor makes light: what the specular does not reflect enters, walks
// without absorption and leaves through the exit lobe into the same environment. The only loss
// is the GGX lobes' single-scattering deficit, ~0.1 % head-on.
TEST(Subsurface, WhiteFurnaceWithinOnePercent) {
  const auto mesh = icosphere(3);
  Renderer r(mesh.topology, subsurface_library(1.0f), furnace_scene(), testing::tiny_preset(16, 16, 256, 1, 8));
  const FrameImage img = r.render(mesh.positions, 0);
  for (int c = 0; c < 3; ++c) {
    std::printf("channel %d: beauty %.5f, subsurface %.5f\n", c, channel_mean(img.beauty, c), channel_mean(img.subsurface, c));
    EXPECT_NEAR(channel_mean(img.beauty, c), 1.0, 0.01) << c;
    EXPECT_GT(channel_mean(img.subsurface, c), 0.9) << c;  // almost all of it went through the skin
    EXPECT_EQ(channel_mean(img.diffuse, c), 0.0) << c;     // the walk replaces the diffuse base
  }
  // A grey skin reflects less, but light still comes out.
  Renderer grey(mesh.topology, subsurface_library(0.5f), furnace_scene(), testing::tiny_preset(16, 16, 64, 1, 8));
  const double g = channel_mean(grey.render(mesh.positions, 0).beauty, 1);
  EXPECT_GT(g, 0.3);
  EXPECT_LT(g, 0.8);
}

// The subsurface layer is the third part of the beauty; without the walk (a preset that turns
// it off) the diffuse base of the same albedo takes its place.
TEST(Subsurface, AovSumsToBeautyAndPresetCanTurnItOff) {
  const auto mesh = icosphere(2);
  const auto preset = testing::tiny_preset(24, 24, 8, 1, 4);
  const FrameImage img = Renderer(mesh.topology, subsurface_library(0.6f), testing::sphere_scene(), preset).render(mesh.positions, 0);
  double subsurface = 0.0;
  for (std::size_t i = 0; i < img.beauty.size(); ++i) {
    ASSERT_FLOAT_EQ(img.beauty[i], img.diffuse[i] + img.specular[i] + img.subsurface[i]) << i;
    subsurface += img.subsurface[i];
  }
  EXPECT_GT(subsurface, 1.0);
  RenderPreset without = preset;
  without.subsurface = false;
  const FrameImage flat = Renderer(mesh.topology, subsurface_library(0.6f), testing::sphere_scene(), without).render(mesh.positions, 0);
  double diffuse = 0.0;
  for (std::size_t i = 0; i < flat.beauty.size(); ++i) {
    ASSERT_EQ(flat.subsurface[i], 0.0f);
    diffuse += flat.diffuse[i];
  }
  EXPECT_GT(diffuse, 0.5 * subsurface);
  EXPECT_LT(diffuse, 2.0 * subsurface);
}

FrameImage subsurface_frame(int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const auto mesh = icosphere(2);
  Renderer r(mesh.topology, subsurface_library(0.6f), testing::sphere_scene(), testing::tiny_preset(24, 24, 4, 1, 4));
  return r.render(wobble(mesh.positions, 3), 3);
}

// Walks draw from the camera sample's own stream: bit-identical whatever the thread count.
TEST(Subsurface, BitIdenticalAcrossThreadCounts) {
  const FrameImage one = subsurface_frame(1), two = subsurface_frame(2);
  ASSERT_EQ(one.subsurface.size(), two.subsurface.size());
  EXPECT_EQ(std::memcmp(one.beauty.data(), two.beauty.data(), one.beauty.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(one.subsurface.data(), two.subsurface.data(), one.subsurface.size() * sizeof(float)), 0);
}

}  // namespace
}  // namespace mien::render
