#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "render/film/renderer.h"
#include "render/subdiv/procedural.h"

namespace mien::render::testing {

inline MaterialLibrary grey_library(float albedo = 0.5f, float f0 = 0.04f, float roughness = 0.4f) {
  MaterialLibrary lib;
  for (const char* n : {"skin", "m0", "m1", "m2"}) {
    Material m;
    m.name = n;
    m.base_color = Imath::V3f(albedo);
    m.roughness = roughness;
    m.specular_f0 = f0;
    lib.add(m);
  }
  return lib;
}

// Sphere of radius 1 at the origin, camera on +Z, light up-left-front.
inline SceneDescription sphere_scene() {
  SceneDescription s;
  s.camera_position = {0.0f, 0.0f, 4.0f};
  s.camera_look_at = {0.0f, 0.0f, 0.0f};
  s.lens = Lens::vertical_fov(35.0f);
  s.lights[0].center = {-2.0f, 2.5f, 3.0f};
  s.lights[0].look_at = {0.0f, 0.0f, 0.0f};
  s.lights[0].width = s.lights[0].height = 1.5f;
  s.lights[0].radiance = {6.0f, 6.0f, 6.0f};
  s.environment.top = Imath::V3f(0.05f);
  s.environment.bottom = Imath::V3f(0.01f);
  return s;
}

// A camera 5 units above the origin looking straight down at the XZ plane with a 2-degree
// field of view (it sees |x|, |z| < 0.09), in the dark (environment 0); the default light.
inline SceneDescription overhead_scene() {
  SceneDescription s;
  s.camera_position = {0.0f, 5.0f, 0.0f};
  s.camera_look_at = {0.0f, 0.0f, 0.0f};
  s.camera_up = {0.0f, 0.0f, -1.0f};
  s.lens = Lens::vertical_fov(2.0f);
  s.environment.top = s.environment.bottom = Imath::V3f(0.0f);
  return s;
}

inline RenderPreset tiny_preset(int w = 32, int h = 32, int spp = 4, int level = 1, int depth = 3) {
  RenderPreset p;
  p.name = "tiny";
  p.width = w;
  p.height = h;
  p.samples_per_pixel = spp;
  p.subdiv_level = level;
  p.max_depth = depth;
  p.russian_roulette_depth = 2;
  return p;
}

// Pearson's chi-square of sampled counts against their expected counts, bins expecting fewer
// than 5 pooled into one (dropped if the pool still expects fewer than 5, when it must hold few
// samples); {chi-square, degrees of freedom}.
inline std::pair<double, int> pooled_chi_square(const std::vector<double>& observed, const std::vector<double>& expected) {
  double chi2 = 0.0, pooled_o = 0.0, pooled_e = 0.0;
  int bins = 0;
  for (std::size_t b = 0; b < observed.size(); ++b) {
    if (expected[b] < 5.0) {
      pooled_o += observed[b];
      pooled_e += expected[b];
      continue;
    }
    chi2 += (observed[b] - expected[b]) * (observed[b] - expected[b]) / expected[b];
    ++bins;
  }
  if (pooled_e >= 5.0) {
    chi2 += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e;
    ++bins;
  } else {
    EXPECT_LT(pooled_o, 20.0) << "samples where the pdf says there are almost none";
  }
  return {chi2, bins - 1};
}

// Upper 0.1 % point of the chi-square distribution (Wilson-Hilferty approximation).
inline double chi_square_critical(int dof) {
  const double k = dof, z = 3.090;  // standard normal 99.9 % quantile
  const double c = 1.0 - 2.0 / (9.0 * k) + z * std::sqrt(2.0 / (9.0 * k));
  return k * c * c * c;
}

// Alpha across the vertical edge of a half-plane (x >= 0) facing a camera at the origin that
// looks down -z, at depth `depth`, averaged over the image's rows: the edge spread function of
// the lens's blur and the pixel filter.
inline std::vector<double> edge_profile(const Lens& lens, float depth, int w, int h, int spp,
                                        float pixel_filter_width = kDefaultPixelFilterWidth) {
  MeshTopology topology;
  topology.vertex_count = 4;
  topology.triangles = {{0, 1, 2}, {0, 2, 3}};
  topology.triangle_material = {0, 0};
  topology.material_names = {"card"};
  // Far wider than the view at any depth used: only the edge at x = 0 is seen.
  const std::vector<Imath::V3f> positions = {
      {0.0f, -50.0f, -depth}, {50.0f, -50.0f, -depth}, {50.0f, 50.0f, -depth}, {0.0f, 50.0f, -depth}};
  const std::vector<Imath::V3f> normals(4, Imath::V3f(0.0f, 0.0f, 1.0f));
  EmbreeScene embree(topology);
  embree.update(positions);
  Material card;
  card.name = "card";
  const std::vector<Material> materials = {card};
  const std::vector<RectLight> lights = {RectLight::facing({0, 0, 1}, {0, 0, 0}, 1.0f, 1.0f, Imath::V3f(1.0f))};
  SceneView v;
  v.embree = &embree;
  v.topology = &topology;
  v.positions = positions;
  v.normals = normals;
  v.materials = materials;
  v.lights = lights;
  v.camera = Camera({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, lens);
  IntegratorSettings settings;
  settings.width = w;
  settings.height = h;
  settings.samples_per_pixel = spp;
  settings.max_depth = 1;
  settings.pixel_filter_width = pixel_filter_width;
  FrameImage image;
  PathTracer(settings).render(v, 0, image);
  std::vector<double> profile(w, 0.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) profile[x] += image.alpha[static_cast<std::size_t>(y) * w + x] / h;
  return profile;
}

inline std::filesystem::path scratch_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("mien_render_test_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace mien::render::testing
