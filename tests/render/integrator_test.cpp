#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>

#include "render/integrator/bsdf.h"
#include "render/integrator/sampler.h"
#include "test_util.h"

namespace mien::render {
namespace {

using testing::grey_library;
using testing::sphere_scene;
using testing::tiny_preset;

bool same_bytes(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

bool identical(const FrameImage& a, const FrameImage& b) {
  return a.width == b.width && a.height == b.height && same_bytes(a.beauty, b.beauty) &&
         same_bytes(a.background, b.background) && same_bytes(a.diffuse, b.diffuse) &&
         same_bytes(a.specular, b.specular) && same_bytes(a.subsurface, b.subsurface) &&
         same_bytes(a.alpha, b.alpha) &&
         same_bytes(a.albedo, b.albedo) && same_bytes(a.normal, b.normal) &&
         same_bytes(a.depth, b.depth) && same_bytes(a.part_coverage, b.part_coverage);
}

FrameImage render_with_threads(int threads, int frame) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const auto mesh = icosphere(1);
  Renderer r(mesh.topology, grey_library(), sphere_scene(), tiny_preset());
  return r.render(wobble(mesh.positions, frame), frame);
}

TEST(Sampler, DependsOnlyOnFramePixelSample) {
  SampleStream a(5, 10, 20, 3), b(5, 10, 20, 3), c(6, 10, 20, 3), d(5, 10, 20, 4);
  const float va = a.next();
  EXPECT_EQ(va, b.next());
  EXPECT_NE(va, c.next());
  EXPECT_NE(va, d.next());
  double sum = 0.0;
  SampleStream s(0, 0, 0, 0);
  for (int i = 0; i < 10000; ++i) {
    const float v = s.next();
    ASSERT_GE(v, 0.0f);
    ASSERT_LT(v, 1.0f);
    sum += v;
  }
  EXPECT_NEAR(sum / 10000.0, 0.5, 0.01);
}

TEST(PathTracer, BitIdenticalAcrossThreadCounts) {
  const FrameImage one = render_with_threads(1, 2);
  const FrameImage two = render_with_threads(2, 2);
  EXPECT_TRUE(identical(one, two));
  // The image is not trivially empty.
  float sum = 0.0f, cover = 0.0f;
  for (float v : one.beauty) sum += v;
  for (float v : one.alpha) cover += v;
  EXPECT_GT(sum, 1.0f);
  EXPECT_GT(cover, 100.0f);
}

TEST(PathTracer, FrameRenderedAloneEqualsFrameOfSequence) {
  const auto mesh = icosphere(1);
  FrameImage in_sequence;
  {
    Renderer r(mesh.topology, grey_library(), sphere_scene(), tiny_preset());
    for (int f = 0; f <= 5; ++f) {
      FrameImage img = r.render(wobble(mesh.positions, f), f);
      if (f == 5) in_sequence = std::move(img);
    }
  }
  Renderer alone(mesh.topology, grey_library(), sphere_scene(), tiny_preset());
  const FrameImage five = alone.render(wobble(mesh.positions, 5), 5);
  EXPECT_TRUE(identical(in_sequence, five));
  // Noise depends on the frame number: same geometry, another frame -> other samples.
  const FrameImage other = alone.render(wobble(mesh.positions, 5), 6);
  EXPECT_FALSE(same_bytes(other.beauty, five.beauty));
}

// View factor from a point to a parallel rectangle a x b, the point below one corner, distance h.
double corner_view_factor(double a, double b, double h) {
  const double A = a / h, B = b / h;
  const double sa = std::sqrt(1 + A * A), sb = std::sqrt(1 + B * B);
  return (A / sa * std::atan(B / sa) + B / sb * std::atan(A / sb)) / (2.0 * 3.14159265358979);
}

double mean(const std::vector<float>& v, int channel, int stride) {
  double s = 0.0;
  for (std::size_t i = channel; i < v.size(); i += stride) s += v[i];
  return s / static_cast<double>(v.size() / stride);
}

class DiffusePlane : public ::testing::TestWithParam<int> {};

TEST_P(DiffusePlane, BrightnessUnderAreaLightMatchesAnalytic) {
  const int max_depth = GetParam();
  const auto plane = plane_xz(50.0f);
  SceneDescription s = testing::overhead_scene();
  const float h = 2.0f, size = 1.0f, Le = 3.0f;
  s.lights[0].center = {0.0f, h, 0.0f};
  s.lights[0].look_at = {0.0f, 0.0f, 0.0f};
  s.lights[0].width = s.lights[0].height = size;
  s.lights[0].radiance = Imath::V3f(Le);
  const float albedo = 0.5f;
  Renderer r(plane.topology, grey_library(albedo, 0.0f, 0.5f), s,
             tiny_preset(16, 16, 32, 0, max_depth));
  const FrameImage img = r.render(plane.positions, 0);
  // Radiance towards the camera (n·wo = 1, F0 = 0) at the plane's centre: the light's
  // irradiance weighted by the diffuse base's (21/20)(1 - (1 - cos_i)^5) factor (bsdf.h),
  // integrated over the light with the midpoint rule. The same quadrature without that factor
  // must reproduce the analytic view factor.
  double lambert = 0.0, shirley = 0.0;
  constexpr int kCells = 400;
  const double cell = size / kCells;
  for (int i = 0; i < kCells; ++i)
    for (int j = 0; j < kCells; ++j) {
      const double x = -0.5 * size + (i + 0.5) * cell, z = -0.5 * size + (j + 0.5) * cell;
      const double r2 = x * x + z * z + h * h;
      const double cos_i = h / std::sqrt(r2);  // = cos at the light (parallel planes)
      const double dE = cos_i * cos_i / r2 * cell * cell / 3.14159265358979;
      lambert += dE;
      shirley += dE * (21.0 / 20.0) * (1.0 - std::pow(1.0 - cos_i, 5.0));
    }
  ASSERT_NEAR(lambert, 4.0 * corner_view_factor(size / 2, size / 2, h), 1e-5);
  const double expected = albedo * Le * shirley;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean(img.beauty, c, 3), expected, 0.02 * expected);
  EXPECT_NEAR(mean(img.alpha, 0, 1), 1.0, 1e-6);
  EXPECT_NEAR(mean(img.depth, 0, 1), 5.0, 0.01);
}
INSTANTIATE_TEST_SUITE_P(Depths, DiffusePlane, ::testing::Values(1, 4));

// Furnace: a convex diffuse sphere under a uniform environment of radiance 1 reflects its albedo.
TEST(PathTracer, FurnaceSphereReflectsAlbedo) {
  const auto mesh = icosphere(2);
  SceneDescription s = sphere_scene();
  s.lens = Lens::vertical_fov(6.0f);  // pixels near the sphere's centre, where wo ~ n
  s.lights[0].center = {0.0f, 0.0f, 100.0f};
  s.lights[0].look_at = {0.0f, 0.0f, 200.0f};  // faces away: never seen from the sphere
  s.environment.top = s.environment.bottom = Imath::V3f(1.0f);
  Renderer r(mesh.topology, grey_library(0.5f, 0.0f, 0.5f), s, tiny_preset(16, 16, 64, 2, 5));
  const FrameImage img = r.render(mesh.positions, 0);
  EXPECT_NEAR(mean(img.beauty, 1, 3), 0.5, 0.015);
  // White furnace: albedo 1 + specular must not create energy.
  Renderer w(mesh.topology, grey_library(1.0f, 0.04f, 0.3f), s, tiny_preset(16, 16, 64, 2, 8));
  const FrameImage white = w.render(mesh.positions, 0);
  EXPECT_LT(mean(white.beauty, 1, 3), 1.03);
  EXPECT_GT(mean(white.beauty, 1, 3), 0.9);
}

// Directional albedo of the BSDF (estimated with its own sampling) never exceeds 1, at any view
// angle; at normal incidence a white diffuse base reflects (1 - F0) + the specular lobe ~ 1.
TEST(SurfaceBsdf, ConservesEnergyAtAllAngles) {
  for (float roughness : {0.15f, 0.3f, 0.5f}) {
    Material m;
    m.base_color = Imath::V3f(1.0f);
    m.roughness = roughness;
    m.specular_f0 = 0.04f;
    for (float cos_o : {1.0f, 0.7f, 0.4f, 0.2f, 0.1f, 0.03f}) {
      const Imath::V3f n(0.0f, 0.0f, 1.0f);
      const Imath::V3f wo(std::sqrt(1.0f - cos_o * cos_o), 0.0f, cos_o);
      const SurfaceBsdf bsdf(m, n, wo);
      SampleStream rng(0, 0, 0, 0);
      double albedo = 0.0;
      constexpr int kN = 200000;
      for (int i = 0; i < kN; ++i) {
        const float u0 = rng.next(), u1 = rng.next(), u2 = rng.next();
        const BsdfSample s = bsdf.sample(u0, u1, u2);
        if (s.pdf > 0.0f) albedo += s.f.x * s.wi.dot(n) / s.pdf;
      }
      albedo /= kN;
      EXPECT_LT(albedo, 1.01) << "roughness " << roughness << " cos " << cos_o;
      if (cos_o == 1.0f) {
        EXPECT_GT(albedo, 0.98) << "roughness " << roughness;
      }
    }
  }
}

TEST(SurfaceBsdf, ReciprocalAndPdfMatchesSampling) {
  Material m;
  m.base_color = Imath::V3f(0.6f, 0.4f, 0.3f);
  m.roughness = 0.35f;
  m.specular_f0 = 0.05f;
  const Imath::V3f n = Imath::V3f(0.2f, 0.3f, 0.9f).normalized();
  const Imath::V3f a = Imath::V3f(0.7f, -0.1f, 0.5f).normalized();
  const Imath::V3f b = Imath::V3f(-0.4f, 0.6f, 0.3f).normalized();
  const Imath::V3f fab = SurfaceBsdf(m, n, a).eval(b), fba = SurfaceBsdf(m, n, b).eval(a);
  EXPECT_NEAR(fab.x, fba.x, 1e-5f * fab.x);
  EXPECT_NEAR(fab.z, fba.z, 1e-5f * fab.z);
  // sample() reports the pdf of the combined strategy, the same value pdf() gives.
  const SurfaceBsdf bsdf(m, n, a);
  SampleStream rng(1, 2, 3, 4);
  for (int i = 0; i < 100; ++i) {
    const float u0 = rng.next(), u1 = rng.next(), u2 = rng.next();
    const BsdfSample s = bsdf.sample(u0, u1, u2);
    if (s.pdf <= 0.0f) continue;
    EXPECT_FLOAT_EQ(s.pdf, bsdf.pdf(s.wi));
    EXPECT_TRUE(std::isfinite(s.f.x) && std::isfinite(s.f.y) && std::isfinite(s.f.z));
  }
}

TEST(PathTracer, AovsOnBackgroundAndSubject) {
  const auto mesh = icosphere(1);
  Renderer r(mesh.topology, grey_library(), sphere_scene(), tiny_preset());
  const FrameImage img = r.render(mesh.positions, 0);
  // Corner pixel: background. The beauty is premultiplied (nothing where alpha is 0); what the
  // camera saw there is in the background layer; depth is finite.
  EXPECT_EQ(img.alpha[0], 0.0f);
  EXPECT_EQ(img.depth[0], kEmptyDepth);
  EXPECT_EQ(img.normal[0], 0.0f);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(img.beauty[c], 0.0f);
  EXPECT_GT(img.background[1], 0.0f);
  // Centre pixel: the sphere, seen head-on from +Z at distance ~3.
  const std::size_t c = 16 * 32 + 16;
  EXPECT_EQ(img.alpha[c], 1.0f);
  EXPECT_NEAR(img.depth[c], 3.0f, 0.1f);
  EXPECT_GT(img.normal[3 * c + 2], 0.95f);
  EXPECT_NEAR(img.albedo[3 * c], 0.5f, 1e-6f);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(img.background[3 * c + k], 0.0f);
  // Every pixel: the beauty is diffuse + specular + subsurface (none here: the grey
  // material has no subsurface scattering), the parts' mattes add up to alpha.
  const std::size_t parts = img.part_names.size();
  ASSERT_EQ(parts, mesh.topology.material_names.size());
  double specular = 0.0;
  for (std::size_t i = 0; i < img.pixel_count(); ++i) {
    for (int k = 0; k < 3; ++k)
      EXPECT_FLOAT_EQ(img.beauty[3 * i + k],
                      img.diffuse[3 * i + k] + img.specular[3 * i + k] + img.subsurface[3 * i + k]);
    float coverage = 0.0f;
    for (std::size_t p = 0; p < parts; ++p) coverage += img.part_coverage[i * parts + p];
    EXPECT_FLOAT_EQ(coverage, img.alpha[i]);
    specular += img.specular[3 * i + 1];
  }
  EXPECT_GT(specular, 0.0);
}

// The EXR camera attributes: worldToNDC maps the point a pixel's centre ray hits back onto that
// pixel's centre; worldToCamera puts it at its camera distance along +z.
TEST(Camera, ExrMatricesInvertRayGeneration) {
  const Camera cam({0.3f, 0.5f, 4.0f}, {0.0f, 0.1f, 0.0f}, {0.0f, 1.0f, 0.0f}, Lens::vertical_fov(35.0f));
  const int w = 64, h = 36;
  for (const auto& [px, py] : {std::pair{3.5f, 2.5f}, std::pair{40.5f, 30.5f}, std::pair{32.0f, 18.0f}}) {
    const Ray ray = cam.generate(px, py, w, h);
    const float distance = 2.7f;
    const Imath::V3f p = ray.origin + ray.direction * distance;
    Imath::V3f ndc;
    cam.world_to_ndc(w, h).multVecMatrix(p, ndc);  // divides by w
    EXPECT_NEAR(ndc.x, px / w, 1e-5f);
    EXPECT_NEAR(ndc.y, py / h, 1e-5f);
    Imath::V3f c;
    cam.world_to_camera().multVecMatrix(p, c);
    EXPECT_NEAR(c.length(), distance, 1e-5f);
    EXPECT_NEAR(c.z, distance * ray.direction.dot((cam.look_at() - cam.position()).normalized()), 1e-5f);
    EXPECT_EQ(c.x > 0.0f, px > w / 2);   // +x right
    EXPECT_EQ(c.y > 0.0f, py < h / 2);   // +y up
  }
}

TEST(Renderer, UnknownMaterialThrows) {
  auto mesh = icosphere(0);
  mesh.topology.material_names = {"velvet"};
  try {
    Renderer r(mesh.topology, MaterialLibrary::load(MaterialLibrary::default_path()),
               sphere_scene(), tiny_preset());
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("velvet"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("looks/materials.json"), std::string::npos);
  }
}

}  // namespace
}  // namespace mien::render
